// Vehicle heave and pitch transfer functions (vehicle.h, physics.md section 4.4).
#include "guideway/vehicle.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace guideway {

void VehicleParams::validate() const {
  auto bad = [](const char* field, const char* rule, double v) {
    throw std::invalid_argument(std::string(field) + " must be " + rule + ", got " +
                                std::to_string(v));
  };
  if (!(K > 0) || !std::isfinite(K)) bad("K", "> 0", K);
  if (!(Mu >= 0) || !std::isfinite(Mu)) bad("Mu", ">= 0", Mu);
  if (!(Iv > 0) || !std::isfinite(Iv)) bad("Iv", "> 0", Iv);
  if (!(xi_v >= 0) || !std::isfinite(xi_v)) bad("xi_v", ">= 0", xi_v);
}

Transfer transfer(const VehicleParams& v, Mode2D mode, double w_hat) {
  using C = std::complex<double>;
  const C s(0.0, w_hat);
  const C s2 = s * s;
  const C c = 1.0 + 2.0 * v.xi_v * s;
  const double mass = mode == Mode2D::Heave ? 1.0 : v.Iv / 3.0;
  C y2, y1;  // responses per unit input deflection
  if (v.Mu == 0.0) {
    // Massless unsprung node: secondary and primary springs in series, k_e = cK / (c + K).
    const C ke = c * v.K / (c + v.K);
    y2 = ke / (mass * s2 + ke);
    y1 = (v.K + c * y2) / (c + v.K);
  } else {
    const C a = mass * s2 + c;
    const C d = v.Mu * s2 + c + v.K;
    const C det = a * d - c * c;
    y2 = c * v.K / det;
    y1 = a * v.K / det;
  }
  return {s2 * y2, s2 * y1};
}

}  // namespace guideway
