// Beam modes of k-span continuous beams: eigenvalues against physics.md section 2 (which lists the
// report's Table A.1 values to 4 decimals), orthonormality, and derivative / integral consistency
// by finite differences and quadrature.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "guideway/beam_modes.h"

namespace guideway {
namespace {

constexpr double kPi = std::numbers::pi;

void expect_lambdas(int k, int modes, const std::vector<double>& expected) {
  BeamModes b(k, modes);
  ASSERT_EQ(b.size(), static_cast<int>(expected.size()));
  for (int m = 0; m < b.size(); ++m)
    EXPECT_NEAR(b.mode(m).lambda, expected[m], 1e-4) << "k=" << k << " mode " << m;
}

// physics.md section 2 "Checks" (tabulated to 4 decimals, so the tolerance is 1e-4).
TEST(BeamModes, EigenvaluesMatchTable) {
  expect_lambdas(1, 3, {kPi, 2 * kPi, 3 * kPi});
  expect_lambdas(2, 2, {kPi, 3.9266});
  expect_lambdas(3, 3, {kPi, 3.5564, 4.2975});
  expect_lambdas(4, 4, {kPi, 3.3932, 3.9266, 4.4633});
  expect_lambdas(5, 5, {kPi, 3.3091, 3.7004, 4.1529, 4.5504});
  expect_lambdas(3, 6, {kPi, 3.5564, 4.2975, 2 * kPi, 6.7076, 7.4295});
}

TEST(BeamModes, ClampedClampedRootsCloseTheBands) {
  EXPECT_NEAR(clamped_clamped_root(1), 4.7300, 1e-4);
  EXPECT_NEAR(clamped_clamped_root(2), 7.8532, 1e-4);
  for (int k = 1; k <= 9; ++k) {
    BeamModes b(k, 2 * k);
    for (int m = 0; m < b.size(); ++m) {
      const int band = b.mode(m).band;
      EXPECT_GE(b.mode(m).lambda, band * kPi - 1e-12);
      EXPECT_LT(b.mode(m).lambda, clamped_clamped_root(band));
    }
  }
}

// Orthonormality to 1e-10 with a composite Gauss rule fine enough to be exact to that level.
TEST(BeamModes, OrthonormalForOneToNineSpans) {
  for (int k = 1; k <= 9; ++k) {
    BeamModes b(k, 3 * k);
    const int n = 400 * k;  // Simpson panels over the unit
    const double h = static_cast<double>(k) / n;
    for (int p = 0; p < b.size(); ++p) {
      for (int q = p; q < b.size(); ++q) {
        double sum = 0;
        for (int j = 0; j <= n; ++j) {
          const double w = (j == 0 || j == n) ? 1 : (j % 2 ? 4 : 2);
          sum += w * b.shape(p, j * h) * b.shape(q, j * h);
        }
        sum *= h / 3;
        EXPECT_NEAR(sum, p == q ? 1.0 : 0.0, 1e-10) << "k=" << k << " p=" << p << " q=" << q;
      }
    }
  }
}

// Zero deflection at every support, continuity of slope and moment across interior supports.
TEST(BeamModes, SupportConditions) {
  for (int k = 1; k <= 9; ++k) {
    BeamModes b(k, 2 * k);
    for (int m = 0; m < b.size(); ++m) {
      const double scale = b.mode(m).lambda * b.mode(m).lambda;
      for (int s = 0; s <= k; ++s) EXPECT_NEAR(b.shape(m, s), 0.0, 1e-12) << k << " " << m;
      EXPECT_NEAR(b.curvature(m, 0), 0.0, 1e-10 * scale);
      EXPECT_NEAR(b.curvature(m, k), 0.0, 1e-10 * scale);
      for (int s = 1; s < k; ++s) {
        EXPECT_NEAR(b.slope(m, s - 1e-12), b.slope(m, s + 1e-12), 1e-9 * b.mode(m).lambda);
        EXPECT_NEAR(b.curvature(m, s - 1e-12), b.curvature(m, s + 1e-12), 1e-9 * scale);
      }
    }
  }
}

// Moments (curvatures) consistent with a central finite difference of the shape; slopes too.
TEST(BeamModes, DerivativesMatchFiniteDifferences) {
  BeamModes b(3, 9);
  const double d = 1e-4;
  for (int m = 0; m < b.size(); ++m) {
    const double l2 = b.mode(m).lambda * b.mode(m).lambda;
    for (double X : {0.13, 0.5, 0.77, 1.31, 1.5, 2.2, 2.5, 2.93}) {
      const double fd2 = (b.shape(m, X + d) - 2 * b.shape(m, X) + b.shape(m, X - d)) / (d * d);
      EXPECT_NEAR(b.curvature(m, X), fd2, 1e-5 * l2) << m << " " << X;
      const double fd1 = (b.shape(m, X + d) - b.shape(m, X - d)) / (2 * d);
      EXPECT_NEAR(b.slope(m, X), fd1, 1e-6 * l2) << m << " " << X;
    }
  }
}

TEST(BeamModes, IntegralAndPadAverage) {
  BeamModes b(3, 6);
  for (int m = 0; m < b.size(); ++m) {
    // integral(X) by Simpson against the closed form.
    const double X = 2.37;
    const int n = 4000;
    double sum = 0;
    for (int j = 0; j <= n; ++j) {
      const double w = (j == 0 || j == n) ? 1 : (j % 2 ? 4 : 2);
      sum += w * b.shape(m, X * j / n);
    }
    EXPECT_NEAR(b.integral(m, X), sum * X / n / 3, 1e-12);
    // A pad hanging off the unit carries only its part, divided by the whole pad length.
    EXPECT_NEAR(b.pad_average(m, 0.1, 0.4), b.integral(m, 0.3) / 0.4, 1e-14);
    EXPECT_NEAR(b.pad_average(m, 1.2, 1e-7), b.shape(m, 1.2), 1e-7);
    EXPECT_DOUBLE_EQ(b.pad_average(m, 1.2, 0.0), b.shape(m, 1.2));
  }
}

// The recurrence sampler reproduces the closed forms along a path that crosses every support and
// leaves the unit at both ends.
TEST(ShapeSampler, MatchesClosedForm) {
  for (int k : {1, 3, 9}) {
    BeamModes b(k, 2 * k);
    const double x0 = -0.37, dx = 1.0 / 256;
    ShapeSampler s(b, x0, dx);
    for (long n = 0; n < static_cast<long>((k + 1) / dx); ++n) {
      s.next();
      const double X = x0 + static_cast<double>(n) * dx;
      for (int m = 0; m < b.size(); ++m) {
        ASSERT_NEAR(s.shape()[m], b.shape(m, X), 1e-11) << k << " " << n;
        ASSERT_NEAR(s.integral()[m], b.integral(m, X), 1e-11) << k << " " << n;
      }
    }
  }
}

TEST(BeamModes, RejectsBadArguments) {
  EXPECT_THROW(BeamModes(0, 1), std::invalid_argument);
  EXPECT_THROW(BeamModes(2, 0), std::invalid_argument);
}

}  // namespace
}  // namespace guideway
