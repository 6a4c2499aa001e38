#!/usr/bin/env bash
# Installs every Debian package guideway needs to build, test and plot (run as root, or with sudo).
# Packages already present are left alone; apt-get update runs first so look-ups are current.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build git pkg-config
  libeigen3-dev libyaml-cpp-dev libtbb-dev libhdf5-dev libcli11-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  hdf5-tools netcdf-bin
  python3 python3-h5py python3-xarray python3-h5netcdf python3-numpy python3-scipy
  python3-matplotlib python3-jsonschema python3-pytest python3-yaml
  slurm-wlm munge parallel
  clang libclang-rt-14-dev libfuzzer-14-dev valgrind
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
echo "install-deps: all ${#PACKAGES[@]} packages present"
