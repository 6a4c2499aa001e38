// Pier support dynamics (pier.h; seed Appendix B summary) and the pier motions the coupled
// solver reports: closed forms.
#include "guideway/pier.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <numbers>
#include <stdexcept>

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
  CoupledProblem c;
  c.k = 3;
  c.Vc = 1.0;
  c.La = 0.5;
  c.Lp = 0.3;
  c.Omega = 2.2;
  c.M = 0.15;
  c.vehicle = {10.0, 0.0, 1.0, 0.25};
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
