// Exact one-step map of a damped oscillator under forcing linear over the step (first-order
// hold):  a'' + 2 zeta w a' + w^2 a = F(t),  x = (a, a'),  x1 = Phi x0 + G0 F0 + G1 F1.
// The step of the partially coupled solver (constant_force.cpp), also used by the partial-error
// estimate (partial_error.h) and the pier model (pier.h). Header-only; any consistent time unit.
#pragma once

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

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

}  // namespace guideway
