// Pier support dynamics: pier.h.
#include "guideway/pier.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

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

SettlementShapes::SettlementShapes(int k) : k_(k) {
  if (k < 1) throw std::invalid_argument("SettlementShapes: k must be >= 1");
  // Natural spline through u: z_{c-1} + 4 z_c + z_{c+1} = 6 (u_{c-1} - 2 u_c + u_{c+1}), z_0 = z_k = 0.
  Z_ = Eigen::MatrixXd::Zero(k + 1, k + 1);
  if (k > 1) {
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(k - 1, k - 1);
    for (int q = 0; q < k - 1; ++q) {
      A(q, q) = 4.0;
      if (q > 0) A(q, q - 1) = 1.0;
      if (q + 1 < k - 1) A(q, q + 1) = 1.0;
    }
    inv_ = A.inverse();
    const Eigen::MatrixXd& inv = inv_;
    for (int j = 0; j <= k; ++j)
      for (int c = 1; c < k; ++c)
        for (int d = 1; d < k; ++d) {
          const double second =
              (d - 1 == j ? 1.0 : 0.0) - 2.0 * (d == j ? 1.0 : 0.0) + (d + 1 == j ? 1.0 : 0.0);
          Z_(c, j) += inv(c - 1, d - 1) * 6.0 * second;
        }
  }
  // On span q the third derivative of chi_i is Z(q+1, i) - Z(q, i).
  S_ = Eigen::MatrixXd::Zero(k + 1, k + 1);
  const double c = 2.0 / std::pow(std::numbers::pi, 4);
  for (int j = 0; j <= k; ++j)
    for (int i = 0; i <= k; ++i) {
      const double right = j < k ? Z_(j + 1, i) - Z_(j, i) : 0.0;
      const double left = j > 0 ? Z_(j, i) - Z_(j - 1, i) : 0.0;
      S_(j, i) = c * (right - left);
    }
}

double SettlementShapes::shape(int j, double x) const {
  const int q = std::clamp(static_cast<int>(std::floor(x)), 0, k_ - 1);
  const double t = x - q, s1 = 1.0 - t;
  const double hat = (j == q ? s1 : 0.0) + (j == q + 1 ? t : 0.0);
  return hat + ((s1 * s1 * s1 - s1) * Z_(q, j) + (t * t * t - t) * Z_(q + 1, j)) / 6.0;
}

double SettlementShapes::spline(const std::vector<double>& u, double x) const {
  const int q = std::clamp(static_cast<int>(std::floor(x)), 0, k_ - 1);
  // z_{c-1} + 4 z_c + z_{c+1} = 6 (u_{c-1} - 2 u_c + u_{c+1}), z_0 = z_k = 0.
  auto z = [&](int at) {
    if (at <= 0 || at >= k_) return 0.0;
    double v = 0;
    for (int c = 1; c < k_; ++c) v += inv_(at - 1, c - 1) * 6.0 * (u[c - 1] - 2.0 * u[c] + u[c + 1]);
    return v;
  };
  const double t = x - q, s1 = 1.0 - t;
  return s1 * u[q] + t * u[q + 1] + ((s1 * s1 * s1 - s1) * z(q) + (t * t * t - t) * z(q + 1)) / 6.0;
}

namespace {

// One unit's reaction at support j, sample n of its own time (zero outside the history).
double reaction_at(const std::vector<std::vector<double>>& R, int j, long n, long first) {
  const long i = n - first;
  const auto& h = R[static_cast<std::size_t>(j)];
  return (i >= 0 && i < static_cast<long>(h.size())) ? h[static_cast<std::size_t>(i)] : 0.0;
}

}  // namespace

std::vector<std::vector<double>> pier_chain_response(const PierGroups& pier,
                                                     const SettlementShapes& shapes,
                                                     const std::vector<std::vector<double>>& reaction,
                                                     long first, long period, double dtau,
                                                     bool feedback) {
  const int k = shapes.spans();
  if (static_cast<int>(reaction.size()) != k + 1)
    throw std::invalid_argument("pier_chain_response: one reaction history per support 0..k");
  const long L = static_cast<long>(reaction[0].size());
  const long n0 = first - period, len = L + period;  // output samples n0 .. n0 + len - 1
  std::vector<std::vector<double>> U(static_cast<std::size_t>(k + 1), std::vector<double>(static_cast<std::size_t>(len), 0.0));
  if (!feedback) {
    // Pier j < k: support j of the unit, and for the joint pier (j = 0) support k of the unit
    // before, which runs `period` samples ahead.
    for (int j = 0; j < k; ++j) {
      std::vector<double> h(static_cast<std::size_t>(len));
      for (long i = 0; i < len; ++i) {
        const long n = n0 + i;
        h[static_cast<std::size_t>(i)] =
            reaction_at(reaction, j, n, first) + (j == 0 ? reaction_at(reaction, k, n + period, first) : 0.0);
      }
      U[static_cast<std::size_t>(j)] = pier_response(pier, h, dtau);
    }
    for (long i = period; i < len; ++i)  // support k: the next unit's joint pier, a period later
      U[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)] = U[0][static_cast<std::size_t>(i - period)];
    return U;
  }
  // Units -2..2 around the reference unit (unit 0 here), piers g = 0..5k (unit u's support j is
  // pier (u + 2) k + j), on samples n0 - 2 period .. n0 + len + 2 period - 1 of the reference time.
  constexpr int kSide = 2;
  const int units = 2 * kSide + 1, P = units * k + 1;
  Eigen::MatrixXd K = Eigen::MatrixXd::Identity(P, P) * pier.kappa;
  for (int u = 0; u < units; ++u)
    for (int j = 0; j <= k; ++j)
      for (int i = 0; i <= k; ++i) K(u * k + j, u * k + i) += shapes.reaction(j, i);
  const long t0 = n0 - kSide * period, T = len + 2 * kSide * period;
  auto load = [&](long t, Eigen::VectorXd& R) {  // rigid-support reactions on every pier
    R.setZero();
    const long n = t0 + t;
    for (int u = 0; u < units; ++u)
      for (int j = 0; j <= k; ++j)
        R(u * k + j) += reaction_at(reaction, j, n - static_cast<long>(u - kSide) * period, first);
  };
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(K);
  const Eigen::MatrixXd& V = eig.eigenvectors();
  const Eigen::VectorXd& lam = eig.eigenvalues();
  Eigen::VectorXd R(P), Rn(P), u(P);
  const int ref = kSide * k;
  auto store = [&](long t, const Eigen::VectorXd& x) {
    const long i = t - kSide * period;
    if (i < 0 || i >= len) return;
    for (int q = 0; q <= k; ++q) U[static_cast<std::size_t>(q)][static_cast<std::size_t>(i)] = x(ref + q);
  };
  if (!(pier.mu > 0)) {  // quasi-static: (kappa I + S) U = -R
    for (long t = 0; t < T; ++t) {
      load(t, R);
      Eigen::VectorXd q = V.transpose() * R;
      for (int m = 0; m < P; ++m) q(m) /= -lam(m);
      store(t, V * q);
    }
    return U;
  }
  // 2 mu (U'' + 2 zeta w U') + (kappa I + S) U = -R: per eigenmode of K, w_m^2 = lam_m / (2 mu),
  // the damping 2 zeta w of every pier (w = sqrt(kappa / 2 mu)).
  const double w = pier.frequency_ratio();
  std::vector<HoldStep> hold(static_cast<std::size_t>(P));
  for (int m = 0; m < P; ++m) {
    const double wm = std::sqrt(lam(m) / (2.0 * pier.mu));
    hold[static_cast<std::size_t>(m)] = first_order_hold(wm, pier.zeta * w / wm, dtau);
  }
  std::vector<Eigen::Vector2d> x(static_cast<std::size_t>(P), Eigen::Vector2d::Zero());
  const double gain = -1.0 / (2.0 * pier.mu);
  load(0, R);
  Eigen::VectorXd f = gain * (V.transpose() * R), fn(P);
  store(0, Eigen::VectorXd::Zero(P));
  for (long t = 1; t < T; ++t) {
    load(t, Rn);
    fn = gain * (V.transpose() * Rn);
    for (int m = 0; m < P; ++m) {
      const HoldStep& hs = hold[static_cast<std::size_t>(m)];
      auto& xm = x[static_cast<std::size_t>(m)];
      xm = hs.Phi * xm + hs.G0 * f(m) + hs.G1 * fn(m);
      u(m) = xm(0);
    }
    store(t, V * u);
    f.swap(fn);
  }
  return U;
}

}  // namespace guideway
