// Pier support dynamics (pier.h; seed Appendix B summary) and the pier motions the coupled
// solver reports: closed forms.
#include "guideway/pier.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "reference_problems.h"
#include "guideway/coupled.h"

namespace guideway {
namespace {

// kappa = k_p y*/W = 2 k_p l_s^3 / (pi^4 EI) and mu = m_p / (rho a l_s) (pier.h); defaults: a
// 20 ft, 5 ft diameter column, E 27.79 GPa: k_p = E A / H = 8.316e9 N/m, m_p = rho A H / 3.
TEST(Pier, GroupsFollowFromTheColumn) {
  const PierParams pier;
  EXPECT_NEAR(pier.stiffness(), 27.79e9 * 1.8241 / 6.096, 1.0);
  EXPECT_NEAR(pier.modal_mass(), 2402.8 * 1.8241 * 6.096 / 3.0, 1e-6);
  const double EI = 1e10, rho_a = 5000, ls = 30.48;
  const PierGroups g = pier_groups(pier, EI, rho_a, ls);
  EXPECT_NEAR(g.kappa, 2.0 * pier.stiffness() * ls * ls * ls / (std::pow(std::numbers::pi, 4) * EI),
              1e-9 * g.kappa);
  EXPECT_NEAR(g.mu, pier.modal_mass() / (rho_a * ls), 1e-12);
  PierParams soft = pier;
  soft.foundation_stiffness = pier.stiffness();  // springs in series: half the stiffness
  EXPECT_NEAR(soft.stiffness(), 0.5 * pier.stiffness(), 1e-6 * pier.stiffness());
  PierParams bad = pier;
  bad.height = 0;
  try {
    bad.validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pier_height"), std::string::npos) << e.what();
  }
}

// Quasi-static limit: a reaction that rises slowly over many pier periods compresses the pier
// by R / k_p, i.e. U = -(R/W) / kappa (pier.h), to 1e-4.
TEST(Pier, SlowReactionCompressesByReactionOverStiffness) {
  const PierGroups g{200.0, 0.5, 0.02};  // w_p = sqrt(kappa / 2 mu) = 14.1
  const double dtau = 0.01;
  std::vector<double> R(20001);
  for (std::size_t n = 0; n < R.size(); ++n) R[n] = 0.5 * (1.0 - std::cos(std::numbers::pi * static_cast<double>(n) / 20000.0));
  const std::vector<double> U = pier_response(g, R, dtau);
  EXPECT_NEAR(U.back(), -1.0 / g.kappa, 1e-4 / g.kappa);
  const PierGroups massless{200.0, 0.0, 0.02};
  EXPECT_DOUBLE_EQ(pier_response(massless, R, dtau)[10000], -R[10000] / 200.0);
}

// A suddenly applied reaction on an undamped pier: U(t) = -(R/kappa)(1 - cos w_p t), peak twice
// the static compression (closed form), to 1e-6.
TEST(Pier, SuddenReactionDoublesTheStaticCompressionWithoutDamping) {
  const PierGroups g{50.0, 1.0, 0.0};
  const double w = g.frequency_ratio(), dtau = 0.01;
  std::vector<double> R(2000, 1.0);
  R[0] = 1.0;  // applied at t = 0 and held: U starts from rest under a constant load
  const std::vector<double> U = pier_response(g, R, dtau);
  for (std::size_t n = 0; n < U.size(); n += 97)
    EXPECT_NEAR(U[n], -(1.0 / g.kappa) * (1.0 - std::cos(w * dtau * static_cast<double>(n))), 1e-9) << n;
  EXPECT_NEAR(*std::min_element(U.begin(), U.end()), -2.0 / g.kappa, 1e-6);
}

// The coupled solver's piers in the quasi-static limit (Vc = 0.05, point loads together, light
// vehicle, massless pier): every pier in turn carries the whole weight (the influence line of a
// reaction is 1 at its support) and compresses by 1 / kappa; the joint pier of a single span
// collects the end reactions of both units.
TEST(Pier, CoupledPierMotionIsReactionOverStiffnessQuasiStatically) {
  for (int k : {1, 2}) {
    CoupledProblem c;
    c.k = k;
    c.modes = 3 * k;
    c.Vc = 0.05;
    c.Omega = 2.2;
    c.M = 1e-5;
    c.xi_m = 0.05;
    c.steps_per_span = 64;
    c.piers = PierGroups{400.0, 0.0, 0.0};
    const CoupledResult r = solve_coupled(c);
    ASSERT_EQ(r.pier_motion_max.size(), static_cast<std::size_t>(k + 1));
    for (int j = 0; j <= k; ++j) {
      EXPECT_NEAR(r.reaction_max[j], 1.0, 0.01) << "k " << k << " support " << j;
      EXPECT_NEAR(r.pier_motion_max[j], 1.0 / 400.0, 0.01 / 400.0) << "k " << k << " support " << j;
    }
  }
}

}  // namespace
}  // namespace guideway

namespace guideway {
namespace {

// Pier feedback, closed form (rigid-support limit of a flexible support): one span, the weight W
// as one point load (La = Lp = 0) crawling across (Vc = 0.02), light vehicle, piers with kappa =
// 20 (their own frequency 14 omega*, far above the span's; damping 0.2). Quasi-statically the end piers
// compress by (1 - s)/kappa and s/kappa, so the vehicle rides lower by the chord between them:
// dY(s) = -[(1 - s)^2 + s^2] / kappa (between 0.5 and 1 times 1/kappa), within 1 % of 1/kappa.
// (The rest is the span's own dynamic response reaching the piers through the reactions: 0.5 %
// of 1/kappa at Vc = 0.02, 1.9 % at Vc = 0.05, vanishing with Vc.)
TEST(Pier, FeedbackAddsTheChordOfThePierCompressionsUnderTheLoad) {
  CoupledProblem c;
  c.k = 1;
  c.modes = 3;
  c.Vc = 0.02;
  c.Omega = 2.2;
  c.M = 1e-5;
  c.xi_m = 0.05;
  c.steps_per_span = 16384;  // fine enough for the pier: both runs on the same grid
  c.histories = true;
  const CoupledResult rigid = solve_coupled(c);
  c.piers = PierGroups{20.0, 0.05, 0.2};  // damped: the kink of the reaction at the joints
  c.pier_feedback = true;                  // excites no lasting pier oscillation
  const CoupledResult fb = solve_coupled(c);
  // The pier's frequency refines the feedback run's grid by an integer factor.
  ASSERT_EQ(fb.steps_per_span % rigid.steps_per_span, 0);
  const std::size_t factor = static_cast<std::size_t>(fb.steps_per_span / rigid.steps_per_span);
  ASSERT_EQ(fb.Yof.size(), rigid.Yof.size() * factor);
  double worst = 0;
  for (std::size_t j = 0; j < rigid.Yof.size(); ++j) {
    const double s = rigid.s[j];
    const double expected = -((1 - s) * (1 - s) + s * s) / 20.0;
    worst = std::max(worst, std::abs(fb.Yof[j * factor] - rigid.Yof[j] - expected));
  }
  EXPECT_LT(worst, 0.01 / 20.0);
  EXPECT_NEAR(fb.pier_motion_max[0], 1.0 / 20.0, 0.01 / 20.0);  // the whole weight over a pier
}

// Stiff piers (kappa = 400) on the Table 2.2 system, k = 3, Vc = 1: with feedback the pier
// motions equal the one-way ones (driven by the rigid-support reactions) to within 2 % (the
// difference is second order in the pier-motion ratio, ~1 % here), and the body rms changes by
// about the one-way first-order estimate.
TEST(Pier, FeedbackOfStiffPiersMatchesTheOneWayEstimate) {
  CoupledProblem c = testing::table_2_2(3, 1.0);
  c.xi_m = 0.02;
  c.piers = PierGroups{400.0, 0.05, 0.015};
  const CoupledResult rigid = solve_coupled(c);
  const CoupledResult one_way = [&] { return solve_coupled(c); }();
  c.pier_feedback = true;
  const CoupledResult fb = solve_coupled(c);
  for (int j = 0; j <= 3; ++j)
    EXPECT_NEAR(fb.pier_motion_max[j], one_way.pier_motion_max[j], 0.02 * one_way.pier_motion_max[j]) << j;
  double change = 0, scale = 0;
  for (std::size_t i = 0; i < rigid.rms_rear.size(); ++i) {
    change = std::max({change, std::abs(fb.rms_front[i] - rigid.rms_front[i]),
                       std::abs(fb.rms_rear[i] - rigid.rms_rear[i])});
    scale = std::max({scale, rigid.rms_front[i], rigid.rms_rear[i]});
  }
  std::printf("kappa 400, k = 3: pier ratio %.4f, rms change with feedback %.5f, one-way estimate %.5f\n",
              one_way.pier_motion_ratio[1], change / scale, one_way.pier_rms_change);
  EXPECT_NEAR(change / scale, one_way.pier_rms_change, 0.3 * one_way.pier_rms_change + 1e-4);
}

}  // namespace
}  // namespace guideway

#include "guideway/constant_force.h"
#include "guideway/modal_field.h"

namespace guideway {
namespace {

// Support settlements of a continuous unit (pier.h SettlementShapes): chi_j is 1 at support j and
// 0 at the others; by Mueller-Breslau it is the influence line of reaction j, so it equals the
// exact three-moment reactions of StaticBeam for a unit load anywhere (to 1e-12); S is
// symmetric (Maxwell-Betti), zero for a single span, and rigid-body motions cause no reaction.
TEST(Pier, SettlementShapesAreTheReactionInfluenceLines) {
  for (int k : {1, 2, 3, 5}) {
    const SettlementShapes sh(k);
    const StaticBeam beam(k);
    std::vector<double> R;
    for (double X = 0; X <= k; X += 0.0625) {
      beam.reactions(X, R);
      for (int j = 0; j <= k; ++j) EXPECT_NEAR(sh.shape(j, X), R[static_cast<std::size_t>(j)], 1e-12) << k << " " << j << " " << X;
    }
    for (int j = 0; j <= k; ++j) {
      double row = 0, tilt = 0;
      for (int i = 0; i <= k; ++i) {
        EXPECT_NEAR(sh.reaction(j, i), sh.reaction(i, j), 1e-14) << k;
        if (k == 1) { EXPECT_EQ(sh.reaction(j, i), 0.0); }
        row += sh.reaction(j, i);
        tilt += sh.reaction(j, i) * i;
      }
      EXPECT_NEAR(row, 0.0, 1e-13) << k;
      EXPECT_NEAR(tilt, 0.0, 1e-12) << k;
    }
  }
}

// The spline through support motions u (pier.h SettlementShapes::spline) is the unit's
// quasi-static shape for them, sum_j u_j chi_j (linearity; to 1e-12 against the shapes, which the
// test above checks against StaticBeam), passes through u_q at support q, and a rigid-body motion
// (u_q = a + b q) is carried as the straight line (no curvature).
TEST(Pier, SplineIsTheSumOfTheSettlementShapes) {
  for (int k : {1, 2, 3, 5}) {
    const SettlementShapes sh(k);
    std::vector<double> u(static_cast<std::size_t>(k + 1)), line(u.size());
    for (int q = 0; q <= k; ++q) {
      u[static_cast<std::size_t>(q)] = std::sin(1.3 * q + 0.4) - 0.2 * q * q;
      line[static_cast<std::size_t>(q)] = 0.7 - 0.3 * q;
    }
    for (double X = 0; X <= k; X += 0.0625) {
      double sum = 0;
      for (int j = 0; j <= k; ++j) sum += u[static_cast<std::size_t>(j)] * sh.shape(j, X);
      EXPECT_NEAR(sh.spline(u, X), sum, 1e-12) << k << " " << X;
      EXPECT_NEAR(sh.spline(line, X), 0.7 - 0.3 * X, 1e-12) << k << " " << X;
    }
    for (int q = 0; q <= k; ++q)
      EXPECT_NEAR(sh.spline(u, q), u[static_cast<std::size_t>(q)], 1e-13) << k << " " << q;
  }
}

PartialProblem partial_case(int k, double Vc) {
  PartialProblem p;
  p.k = k;
  p.modes = 3 * k;
  p.Vc = Vc;
  p.Omega = 2.2;
  p.M = 1e-5;
  p.xi_m = 0.05;
  p.steps_per_span = 64;
  return p;
}

// The partially coupled solver's piers in the quasi-static limit (Vc = 0.05, both pads at one
// point, massless pier kappa = 400): every pier in turn carries the whole weight W (the
// influence line of a reaction is 1 at its support), so its largest motion is the static
// compression R / k_p = 1 / kappa (pier.h), within 1 % (the span's dynamic part at Vc = 0.05).
// With feedback the unit's resistance to the settlements changes this by S / kappa ~ 1e-4.
TEST(Pier, PartialPierMotionIsReactionOverStiffnessQuasiStatically) {
  for (int k : {1, 2, 3})
    for (bool feedback : {false, true}) {
      PartialProblem p = partial_case(k, 0.05);
      p.piers = PierGroups{400.0, 0.0, 0.0};
      p.pier_feedback = feedback;
      const PartialResult r = solve_partial(p);
      ASSERT_TRUE(r.has_piers);
      ASSERT_EQ(r.pier_motion_max.size(), static_cast<std::size_t>(k + 1));
      for (int j = 0; j <= k; ++j)
        EXPECT_NEAR(r.pier_motion_max[j], 1.0 / 400.0, 0.01 / 400.0) << "k " << k << " support " << j << " feedback " << feedback;
    }
}

// Pier feedback, closed form (as the coupled test above): one span, a point load crawling across
// (Vc = 0.02), stiff fast piers: quasi-statically the end piers compress by (1 - s)/kappa and
// s/kappa, so the vehicle rides lower by the chord dY(s) = -[(1 - s)^2 + s^2] / kappa, within 1 %
// of 1/kappa (the span's own dynamics at Vc = 0.02 reaches the piers through the reactions).
TEST(Pier, PartialFeedbackAddsTheChordOfThePierCompressions) {
  PartialProblem p = partial_case(1, 0.02);
  p.steps_per_span = 1024;
  p.histories = true;
  const PartialResult rigid = solve_partial(p);
  p.piers = PierGroups{20.0, 0.05, 0.2};
  p.pier_feedback = true;
  const PartialResult fb = solve_partial(p);
  ASSERT_EQ(fb.Yof.size(), rigid.Yof.size());
  double worst = 0;
  for (std::size_t j = 0; j < rigid.Yof.size(); ++j) {
    const double s = rigid.s[j];
    worst = std::max(worst, std::abs(fb.Yof[j] - rigid.Yof[j] + ((1 - s) * (1 - s) + s * s) / 20.0));
  }
  EXPECT_LT(worst, 0.01 / 20.0);
  EXPECT_EQ(fb.Ym, rigid.Ym);  // the span relative to its supports is the rigid-support one
}

// Very stiff piers (kappa = 1e6, 2500 times the default column's on the Table 4.4 span) are rigid
// supports: pier motions ~ 1/kappa, and the body rms with feedback equals the rigid-support rms
// to 1e-5 of the largest harmonic (the change is first order in the pier motion ratio, here
// ~ 2e-5 of the deflection); the guideway outputs are those of rigid supports exactly.
TEST(Pier, StiffPiersGiveTheRigidSupportResults) {
  PartialProblem p = partial_case(3, 1.0);
  p.La = 0.5;
  p.Lp = 0.3;
  p.M = 0.15;
  p.vehicle = {10.0, 0.0, 1.0, 0.25};
  p.steps_per_span = 256;
  const PartialResult rigid = solve_partial(p);
  p.piers = PierGroups{1e6, 0.05, 0.015};
  for (bool feedback : {false, true}) {
    p.pier_feedback = feedback;
    const PartialResult r = solve_partial(p);
    EXPECT_EQ(r.Ym, rigid.Ym);
    EXPECT_EQ(r.Mtm, rigid.Mtm);
    double scale = 0;
    for (double v : rigid.rms_front) scale = std::max(scale, v);
    for (std::size_t i = 0; i < rigid.rms_front.size(); ++i) {
      EXPECT_NEAR(r.rms_front[i], rigid.rms_front[i], 1e-5 * scale) << i;
      EXPECT_NEAR(r.rms_rear[i], rigid.rms_rear[i], 1e-5 * scale) << i;
    }
    EXPECT_LT(r.pier_rms_change, 1e-5);
    for (double u : r.pier_motion_max) EXPECT_LT(u, 2e-6);
  }
}

// Partial and coupled solvers on the same pier model agree in the light-vehicle limit (M = 1e-4:
// suspension forces vary by ~1e-4, the partial model's assumption): k = 3 Table 2.2 system, Vc 1,
// kappa 400, mu 0.05 (pier at 63 omega*). Pier motions one way and with feedback within 0.1 %
// (measured 6e-5: what remains is the O(M) force variation, the coupled RK4 grid and its
// steady-state tolerance 1e-4; both take the reactions by mode acceleration).
TEST(Pier, PartialAndCoupledAgreeOnPierMotionForALightVehicle) {
  PartialProblem p = partial_case(3, 1.0);
  p.La = 0.5;
  p.Lp = 0.3;
  p.M = 1e-4;
  p.vehicle = {10.0, 0.0, 1.0, 0.25};
  p.xi_m = 0.02;
  p.steps_per_span = 256;
  p.piers = PierGroups{400.0, 0.05, 0.015};
  CoupledProblem c;
  c.k = 3;
  c.modes = 9;
  c.Vc = 1.0;
  c.La = 0.5;
  c.Lp = 0.3;
  c.Omega = 2.2;
  c.M = 1e-4;
  c.vehicle = p.vehicle;
  c.xi_m = 0.02;
  c.piers = p.piers;
  for (bool feedback : {false, true}) {
    p.pier_feedback = c.pier_feedback = feedback;
    const PartialResult a = solve_partial(p);
    const CoupledResult b = solve_coupled(c);
    for (int j = 0; j <= 3; ++j) {
      std::printf("feedback %d support %d: partial %.6g coupled %.6g\n", feedback, j, a.pier_motion_max[j], b.pier_motion_max[j]);
      EXPECT_NEAR(a.pier_motion_max[j], b.pier_motion_max[j], 1e-3 * b.pier_motion_max[j]) << feedback << " " << j;
    }
    std::printf("feedback %d rms change: partial %.5g coupled %.5g\n", feedback, a.pier_rms_change, b.pier_rms_change);
  }
}

}  // namespace
}  // namespace guideway
