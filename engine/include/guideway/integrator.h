// One time integrator, written once against a small second-order-system interface (in the style
// of Chrono's ChIntegrable): the classical fourth-order Runge-Kutta scheme the seed report uses for
// its fully coupled simulation (seed section 2.5, Appendix C).
//
// A system has n generalised coordinates q with velocities v = dq/dt, whose accelerations it
// supplies, and optionally m first-order states z with dz/dt supplied (massless elements such as a
// suspension with no unsprung mass, whose secondary damper makes its stroke a first-order state).
// The integrator stores the state as one vector y = [q (n), v (n), z (m)] and knows nothing else
// about the physics; units are whatever the system uses (the coupled solver: tau = omega* t).
#pragma once

#include <vector>

namespace guideway {

class SecondOrderSystem {
 public:
  virtual ~SecondOrderSystem() = default;
  virtual int coordinates() const = 0;                 // n
  virtual int first_order_states() const { return 0; }  // m
  // Given time t and the state, writes a = d2q/dt2 (n values) and zdot = dz/dt (m values).
  virtual void evaluate(double t, const double* q, const double* v, const double* z, double* a,
                        double* zdot) = 0;
};

// Classical RK4 (four evaluations per step, stages at t, t + h/2, t + h/2, t + h).
class RungeKutta4 {
 public:
  explicit RungeKutta4(const SecondOrderSystem& system);
  // Advances y (layout [q, v, z]) from t to t + h.
  void step(SecondOrderSystem& system, double t, double h, std::vector<double>& y);
  // d/dt of the state at the start of the last step (first stage): [v, a, zdot]. Lets callers
  // record accelerations at the grid points without another evaluation.
  const std::vector<double>& start_derivative() const { return k1_; }
  int size() const { return size_; }

 private:
  void derivative(SecondOrderSystem& system, double t, const std::vector<double>& y,
                  std::vector<double>& dydt);
  int n_, m_, size_;
  std::vector<double> k1_, k2_, k3_, k4_, tmp_;
};

}  // namespace guideway
