// Exact one-step map of a damped oscillator under forcing linear over the step (first-order
// hold):  a'' + 2 zeta w a' + w^2 a = F(t),  x = (a, a'),  x1 = Phi x0 + G0 F0 + G1 F1.
// The step of the partially coupled solver (constant_force.cpp), also used by the partial-error
// estimate (partial_error.h) and the pier model (pier.h), and hold_histories below for both
// partially coupled solvers. Header-only; any consistent time unit.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

namespace guideway {

struct HoldStep {
  Eigen::Matrix2d Phi;
  Eigen::Vector2d G0, G1;
};

inline HoldStep first_order_hold(double w, double zeta, double dt) {
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();  // augmented state (a, a', F, F'), F' constant
  A(0, 1) = 1.0;
  A(1, 0) = -w * w;
  A(1, 1) = -2.0 * zeta * w;
  A(1, 2) = 1.0;
  A(2, 3) = 1.0;
  const Eigen::Matrix4d E = (A * dt).exp();
  HoldStep h;
  h.Phi = E.block<2, 2>(0, 0);
  h.G1 = E.block<2, 1>(0, 3) / dt;
  h.G0 = E.block<2, 1>(0, 2) - h.G1;
  return h;
}


// The modal histories of nm such oscillators (natural frequencies w[m], one damping ratio) from
// rest, stepped exactly for forcing linear between grid points n = 0, 1, ..., points - 1: steps
// of dt up to n = uniform - 1, then, when points > uniform, one step of last_fraction dt to a last
// point where every load has left (F = 0). forcing(n, f) writes the modal forces at point n
// (called for n = 0 .. uniform - 1, in order). Point-major outputs [n * nm + m]: a_m, a_m' and F_m;
// exit_a, exit_v: the state at the last point. The stepping of both partially coupled solvers
// (constant_force.cpp for one vehicle, train_passage.cpp for any set of loads).
template <class Forcing>
void hold_histories(const std::vector<double>& w, double zeta, double dt, long uniform, long points,
                    double last_fraction, Forcing&& forcing, std::vector<double>& alpha,
                    std::vector<double>& velocity, std::vector<double>& force,
                    std::vector<double>& exit_a, std::vector<double>& exit_v) {
  const std::size_t nm = w.size();
  std::vector<HoldStep> hold(nm), hold_last(nm);
  for (std::size_t m = 0; m < nm; ++m) {
    hold[m] = first_order_hold(w[m], zeta, dt);
    if (last_fraction > 0) hold_last[m] = first_order_hold(w[m], zeta, dt * last_fraction);
  }
  std::vector<double> f(nm), f_next(nm);
  forcing(0L, f);
  const std::size_t size = static_cast<std::size_t>(points) * nm;
  alpha.assign(size, 0.0);
  velocity.assign(size, 0.0);
  force.assign(size, 0.0);
  std::copy(f.begin(), f.end(), force.begin());
  std::vector<Eigen::Vector2d> state(nm, Eigen::Vector2d::Zero());
  for (long n = 1; n < points; ++n) {
    const bool last = n >= uniform;  // the shorter step to the exit
    if (last) std::fill(f_next.begin(), f_next.end(), 0.0);
    else forcing(n, f_next);
    const std::size_t o = static_cast<std::size_t>(n) * nm;
    for (std::size_t m = 0; m < nm; ++m) {
      const HoldStep& hs = last ? hold_last[m] : hold[m];
      state[m] = hs.Phi * state[m] + hs.G0 * f[m] + hs.G1 * f_next[m];
      alpha[o + m] = state[m](0);
      velocity[o + m] = state[m](1);
      force[o + m] = f_next[m];
    }
    f.swap(f_next);
  }
  exit_a.resize(nm);
  exit_v.resize(nm);
  for (std::size_t m = 0; m < nm; ++m) exit_a[m] = state[m](0), exit_v[m] = state[m](1);
}

}  // namespace guideway
