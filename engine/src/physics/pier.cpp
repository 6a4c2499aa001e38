// Pier support dynamics: pier.h.
#include "guideway/pier.h"

#include <cmath>
#include <limits>
#include <numbers>

#include "guideway/hold_step.h"
#include "guideway/validate.h"

namespace guideway {

double PierParams::stiffness() const {
  const double column = E * area / height;
  return foundation_stiffness > 0 ? 1.0 / (1.0 / column + 1.0 / foundation_stiffness) : column;
}

double PierParams::modal_mass() const { return cap_mass + density * area * height / 3.0; }

void PierParams::validate() const {
  check::gt("pier_height", height, 0.0);
  check::gt("pier_area", area, 0.0);
  check::gt("pier_E", E, 0.0);
  check::ge("pier_density", density, 0.0);
  check::ge("pier_cap_mass", cap_mass, 0.0);
  check::ge("pier_damping", damping, 0.0);
  check::ge("pier_foundation_stiffness", foundation_stiffness, 0.0);
}

double PierGroups::frequency_ratio() const {
  return mu > 0 ? std::sqrt(kappa / (2.0 * mu)) : std::numeric_limits<double>::infinity();
}

PierGroups pier_groups(const PierParams& pier, double EI, double rho_a, double span_length) {
  pier.validate();
  const double pi4 = std::pow(std::numbers::pi, 4);
  PierGroups g;
  g.kappa = 2.0 * pier.stiffness() * span_length * span_length * span_length / (pi4 * EI);
  g.mu = pier.modal_mass() / (rho_a * span_length);
  g.zeta = pier.damping;
  return g;
}

std::vector<double> pier_response(const PierGroups& pier, const std::vector<double>& reaction,
                                  double dtau) {
  std::vector<double> u(reaction.size(), 0.0);
  if (!(pier.mu > 0)) {
    for (std::size_t i = 0; i < u.size(); ++i) u[i] = -reaction[i] / pier.kappa;
    return u;
  }
  const HoldStep hs = first_order_hold(pier.frequency_ratio(), pier.zeta, dtau);
  const double gain = -1.0 / (2.0 * pier.mu);
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  for (std::size_t i = 1; i < u.size(); ++i) {
    x = hs.Phi * x + hs.G0 * (gain * reaction[i - 1]) + hs.G1 * (gain * reaction[i]);
    u[i] = x(0);
  }
  return u;
}

}  // namespace guideway
