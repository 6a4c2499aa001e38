// The envelopes along the unit (modal_field.h FieldEnvelope) are the
// exact extremes of the sampled series: the scan that skips stretches by its bounds must give
// what evaluating every sample of every station gives (the first largest / smallest sample, then
// the parabola through its neighbours), bit for bit, whatever the series (issue 10, speed: "the
// scan's bounds are proofs"). The reference below evaluates every sample in the same order of
// summation, so equality (not a tolerance) is the contract.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "guideway/beam_modes.h"
#include "guideway/modal_field.h"

namespace guideway {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Every sample of row r of C X (X point-major, nm per sample), the first extremes, refined.
void full_scan(const Eigen::MatrixXd& C, const std::vector<double>& X, long n, bool refined,
               std::vector<double>& vmax, std::vector<double>& vmin) {
  const long nm = C.cols();
  for (long r = 0; r < C.rows(); ++r) {
    std::vector<double> y(static_cast<std::size_t>(n));
    for (long i = 0; i < n; ++i) {
      double v = C(r, 0) * X[static_cast<std::size_t>(i * nm)];
      for (long m = 1; m < nm; ++m) v += C(r, m) * X[static_cast<std::size_t>(i * nm + m)];
      y[static_cast<std::size_t>(i)] = v;
    }
    long ih = 0, il = 0;
    for (long i = 1; i < n; ++i) {
      if (y[i] > y[ih]) ih = i;
      if (y[i] < y[il]) il = i;
    }
    auto refine = [&](long i) {
      if (!refined || i <= 0 || i >= n - 1) return y[i];
      const double curv = y[i - 1] - 2.0 * y[i] + y[i + 1];
      return curv != 0 ? y[i] - (y[i - 1] - y[i + 1]) * (y[i - 1] - y[i + 1]) / (8.0 * curv) : y[i];
    };
    vmax[r] = std::max(vmax[r], refine(ih));
    vmin[r] = std::min(vmin[r], refine(il));
  }
}

// Modal series of several characters: slow loads, fast oscillation, jumps, flat stretches.
std::vector<double> series(int kind, long n, int nm, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> x(static_cast<std::size_t>(n) * nm);
  for (int m = 0; m < nm; ++m) {
    const double a = u(rng), w = 0.01 + 0.3 * std::abs(u(rng)), ph = 3 * u(rng), b = 0.3 * u(rng);
    for (long i = 0; i < n; ++i) {
      const double t = static_cast<double>(i);
      double v = 0;
      switch (kind) {
        case 0: v = a * std::sin(0.004 * t + ph) + 0.05 * b * std::sin(w * t); break;  // a passage
        case 1: v = a * std::sin(w * t + ph) * std::exp(-0.001 * t); break;             // vibration
        case 2: v = (i < n / 3 ? a : b) + 0.01 * std::sin(w * t); break;               // a jump
        case 3: v = i % 97 < 40 ? 0.0 : a * std::sin(0.05 * t); break;                  // flat, kinks
        default: v = u(rng);                                                            // noise
      }
      x[static_cast<std::size_t>(i * nm + m)] = v;
    }
  }
  return x;
}

TEST(FieldScan, EnvelopesAreTheExtremesOfEverySample) {
  std::mt19937 rng(20261215);
  for (int k : {1, 3}) {
    for (int nm : {1, 3, 7}) {
      const BeamModes modes(k, nm);
      for (int per_span : {2, 20}) {
        const ModalField field(modes, unit_stations(k, per_span));
        Eigen::MatrixXd P(2 * field.deflection().rows(), nm);
        P << field.deflection(), field.moment();
        Eigen::MatrixXd A(field.deflection().rows() + k, nm);
        A << field.deflection(), field.midspan();
        for (int kind = 0; kind < 5; ++kind) {
          for (long n : {1L, 2L, 9L, 16L, 17L, 18L, 200L, 1001L}) {
            // Two runs into one envelope: the second merges with the first's extremes.
            FieldEnvelope env(field, 0.0);
            std::vector<double> pmax(P.rows(), -kInf), pmin(P.rows(), kInf);
            std::vector<double> amax(A.rows(), -kInf), amin(A.rows(), kInf);
            for (int run = 0; run < 2; ++run) {
              const std::vector<double> x = series(kind, n, nm, rng), acc = series(4 - kind, n, nm, rng);
              const std::vector<double> f(x.size(), 0.0);
              FieldSamples s;
              s.alpha = x.data();
              s.force = f.data();
              s.accel = acc.data();
              s.n = n;
              env.add(s);
              full_scan(P, x, n, true, pmax, pmin);
              full_scan(A, acc, n, false, amax, amin);
            }
            const FieldResult r = env.result();
            const std::size_t S = r.x_station.size();
            for (std::size_t i = 0; i < S; ++i) {
              SCOPED_TRACE(testing::Message() << "k " << k << " modes " << nm << " stations " << per_span
                                              << " kind " << kind << " n " << n << " station " << i);
              EXPECT_EQ(r.deflection_max[i], pmax[i]);
              EXPECT_EQ(r.deflection_min[i], pmin[i]);
              EXPECT_EQ(r.moment_max[i], pmax[S + i]);
              EXPECT_EQ(r.moment_min[i], pmin[S + i]);
              EXPECT_EQ(r.accel_max[i], std::max(amax[i], -amin[i]));
            }
            for (int j = 0; j < k; ++j)
              EXPECT_EQ(r.accel_midspan[j], std::max(amax[S + j], -amin[S + j])) << "span " << j;
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace guideway
