// Pier support dynamics (seed Appendix B; its text is lost, only the summary survives: pier
// motions "typically less than 10 % of the motion of the guideway beam", not strongly
// influencing the vehicle; seed p. 2 and section 2.1). docs/piers.md.
//
// A pier is a column under one support, moving vertically as one degree of freedom: axial
// stiffness k_p = E A / H (in series with a foundation stiffness when given), modal mass
// m_p = cap mass + rho A H / 3 (the column's mass in the linear quasi-static shape of a fixed-free
// rod, Rayleigh), damping ratio zeta_p. Driven by the support reaction R(t) (downward on the pier):
//     m_p u'' + 2 zeta_p omega_p m_p u' + k_p u = -R(t),   u upward.
// Nondimensional (physics.md section 1): u in y* = 2 W l_s^3 / (pi^4 EI), t in tau = omega* t,
// R in W. Since rho a l_s omega*^2 y* = 2 W:
//     2 mu_p (U'' + 2 zeta_p w_p U' + w_p^2 U) = -R/W,   mu_p = m_p / (rho a l_s),
//     kappa = k_p y* / W = 2 k_p l_s^3 / (pi^4 EI) = 2 mu_p w_p^2,   w_p = omega_p / omega*;
// quasi-static compression U = -(R/W) / kappa.
// Defaults: a reinforced-concrete column 20 ft (6.10 m) high, 5 ft (1.524 m) in diameter,
// E = 57,000 sqrt(f'c) psi with f'c = 5,000 psi (ACI 318-19 section 19.2.2.1: 4.03e6 psi,
// 27.8 GPa), 150 lb/ft^3 (2,403 kg/m^3), zeta_p = 1.5 % (EN 1991-2 Table 6.6, reinforced
// concrete, lower bound), rigid foundation, no cap mass.
#pragma once

#include <vector>

#include <Eigen/Dense>

namespace guideway {

struct PierParams {                  // SI
  double height = 6.096;             // m (20 ft)
  double area = 1.8241;              // m^2 (5 ft diameter circle)
  double E = 27.79e9;                // Pa (ACI 318: 57,000 sqrt(5,000) psi)
  double density = 2402.8;           // kg/m^3 (150 lb/ft^3)
  double cap_mass = 0;               // kg, carried at the top (cap, bearings)
  double damping = 0.015;            // ratio (EN 1991-2 Table 6.6, reinforced concrete)
  double foundation_stiffness = 0;   // N/m in series with the column; 0 = rigid foundation
  double stiffness() const;          // N/m
  double modal_mass() const;         // kg
  void validate() const;             // throws std::invalid_argument naming the field
};

// The pier in the report's units, for a span of flexural rigidity EI [N m^2], mass per length
// rho_a [kg/m] and length l_s [m].
struct PierGroups {
  double kappa = 0;  // k_p y* / W
  double mu = 0;     // m_p / (rho a l_s)
  double zeta = 0;
  double frequency_ratio() const;  // omega_p / omega* = sqrt(kappa / (2 mu)) (inf if mu = 0)
};
PierGroups pier_groups(const PierParams& pier, double EI, double rho_a, double span_length);

// Pier motion U(tau) (y*, upward) from rest under the reaction history R/W sampled every dtau
// (first-order hold, exact for a reaction linear between samples). mu = 0: quasi-static.
std::vector<double> pier_response(const PierGroups& pier, const std::vector<double>& reaction,
                                  double dtau);

// Quasi-static shapes of support motions of a k-span continuous unit with pinned ends (the span's
// inertia in them neglected): a unit settlement of support j deflects the unit in the natural
// cubic spline chi_j through (i, delta_ij) (moments linear on each span, zero at both ends); by
// Mueller-Breslau chi_j is also the influence line of reaction j. The unit resists settlements
// with reactions R_j = sum_i S(j, i) U_i (in W for U in y*): S(j, i) = (2 / pi^4) [jump of
// chi_i''' at support j] (EI w''' is the shear). S is symmetric (Maxwell-Betti), zero for k = 1,
// and rigid-body motions (U_i = a + b i) cause no reaction.
class SettlementShapes {
 public:
  explicit SettlementShapes(int k);
  int spans() const { return k_; }
  double shape(int j, double x) const;                     // chi_j(x), x in [0, k] spans
  double reaction(int j, int i) const { return S_(j, i); }  // S(j, i)
  // The natural cubic spline through (q, u[q]), q = 0..k (the unit's shape for support motions
  // u, sum_j u_j chi_j), at x in [0, k]: its second derivatives at the supports solved from u.
  double spline(const std::vector<double>& u, double x) const;

 private:
  int k_;
  Eigen::MatrixXd inv_;  // of the spline's (k-1) x (k-1) tridiagonal system (empty for k = 1)
  Eigen::MatrixXd Z_;  // Z(c, j): chi_j'' at support c
  Eigen::MatrixXd S_;
};

// Support motions of the reference unit of an endless chain of identical units under the same
// passage, unit u running `period` samples after unit u - 1 (the partially coupled chain,
// constant_force.h). `reaction[j][n]` (j = 0..k) is the rigid-support reaction history of one
// unit's support j, in W, at samples n = first .. first + L - 1 of that unit's own time (zero
// outside); a joint pier carries support k of one unit and support 0 of the next.
// Returns U[q][n - (first - period)] for the reference unit's supports q = 0..k (q = k: the next
// unit's joint pier), n = first - period .. first + L - 1, in y*.
// feedback = false: each pier driven by its reactions alone (pier_response). feedback = true:
// the units' resistance to the settlements acts back (R_j + sum_i S(j, i) U_i), every pier of
// the reference unit and of two units on each side integrated together (exactly, first-order
// hold per eigenmode of the pier system; mu = 0: quasi-static).
std::vector<std::vector<double>> pier_chain_response(const PierGroups& pier,
                                                     const SettlementShapes& shapes,
                                                     const std::vector<std::vector<double>>& reaction,
                                                     long first, long period, double dtau,
                                                     bool feedback);

}  // namespace guideway
