// Problems several unit tests and benchmarks start from, written once: the Table 2.2 system of
// the coupled tests, the point force of the Fryba checks, and a coupled problem's partially
// coupled twin.
#pragma once

#include "guideway/constant_force.h"
#include "guideway/coupled.h"
#include "guideway/params.h"

namespace guideway::testing {

// A dimensional two-span guideway (SI): 30 m spans, EI 1e10 N m^2, 1e4 kg/m (f* = 1.745 Hz),
// 60 m/s (Vc = 1.15), 5e5 N on two 5 m pads 15 m apart, fv 1 Hz, 1 % damping, 6 modes: its deck
// acceleration is finite (test_case_outputs.cpp, test_field_parts.cpp).
inline ParamSet two_span_guideway() {
  return {{"k", 2.0},          {"span_length", 30.0}, {"EI", 1e10}, {"mass_per_length", 1e4},
          {"speed", 60.0},     {"weight", 5e5},       {"fv", 1.0},  {"xi_m", 0.01},
          {"pad_length", 5.0}, {"attachment_length", 15.0}, {"modes", 6.0}};
}

// The Table 2.2 system (seed Table 2.2 caption): M = 0.15, Omega = 2.2, La = 0.5, Lp = 0.3,
// K = 10, Mu = 0, Iv = 1, xi_v = 0.25, xi_m = 0.
inline CoupledProblem table_2_2(int k, double Vc) {
  CoupledProblem p;
  p.k = k;
  p.Vc = Vc;
  p.La = 0.5;
  p.Lp = 0.3;
  p.Omega = 2.2;
  p.M = 0.15;
  p.vehicle = {10.0, 0.0, 1.0, 0.25};
  return p;
}

// One constant force crossing the unit (La = Lp = 0, the Fryba problem), `modes` modes.
inline PartialProblem point_force(int k, int modes, double Vc, double xi = 0.0) {
  PartialProblem p;
  p.k = k;
  p.modes = modes;
  p.Vc = Vc;
  p.xi_m = xi;
  return p;
}

// The same guideway and vehicle for the partially coupled solver.
inline PartialProblem partial_of(const CoupledProblem& c) {
  PartialProblem p;
  p.k = c.k;
  p.modes = c.modes;
  p.Vc = c.Vc;
  p.La = c.La;
  p.Lp = c.Lp;
  p.xi_m = c.xi_m;
  p.camber = c.camber;
  p.vehicle = c.vehicle;
  p.Omega = c.Omega;
  p.M = c.M;
  return p;
}

}  // namespace guideway::testing
