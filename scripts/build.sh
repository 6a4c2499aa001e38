#!/usr/bin/env bash
# Configures and builds guideway (Release, Ninja) into build/release. Usage: scripts/build.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset release >/dev/null
cmake --build --preset release
