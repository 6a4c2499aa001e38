#include "guideway/integrator.h"

#include <stdexcept>

namespace guideway {

RungeKutta4::RungeKutta4(const SecondOrderSystem& system)
    : n_(system.coordinates()), m_(system.first_order_states()), size_(2 * n_ + m_) {
  if (n_ < 0 || m_ < 0) throw std::invalid_argument("RungeKutta4: negative system size");
  const auto s = static_cast<std::size_t>(size_);
  k1_.assign(s, 0.0);
  k2_.assign(s, 0.0);
  k3_.assign(s, 0.0);
  k4_.assign(s, 0.0);
  tmp_.assign(s, 0.0);
}

void RungeKutta4::derivative(SecondOrderSystem& system, double t, const std::vector<double>& y,
                             std::vector<double>& dydt) {
  const double* q = y.data();
  const double* v = q + n_;
  const double* z = v + n_;
  for (int i = 0; i < n_; ++i) dydt[i] = v[i];  // dq/dt = v
  system.evaluate(t, q, v, z, dydt.data() + n_, dydt.data() + 2 * n_);
}

void RungeKutta4::step(SecondOrderSystem& system, double t, double h, std::vector<double>& y) {
  if (static_cast<int>(y.size()) != size_) throw std::invalid_argument("RungeKutta4: state size");
  const double half = 0.5 * h;
  derivative(system, t, y, k1_);
  for (int i = 0; i < size_; ++i) tmp_[i] = y[i] + half * k1_[i];
  derivative(system, t + half, tmp_, k2_);
  for (int i = 0; i < size_; ++i) tmp_[i] = y[i] + half * k2_[i];
  derivative(system, t + half, tmp_, k3_);
  for (int i = 0; i < size_; ++i) tmp_[i] = y[i] + h * k3_[i];
  derivative(system, t + h, tmp_, k4_);
  const double sixth = h / 6.0;
  for (int i = 0; i < size_; ++i) y[i] += sixth * (k1_[i] + 2.0 * (k2_[i] + k3_[i]) + k4_[i]);
}

}  // namespace guideway
