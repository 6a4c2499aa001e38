// Small numerical tools shared by the physics kernels, each written once: pi, peaks of sampled
// series, the cosine camber, Fourier analysis and synthesis of periodic samples, and Brent's
// bracketing root finder. Header-only, no I/O.
#pragma once

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

namespace guideway {

inline constexpr double kPi = std::numbers::pi;

// Largest |v| of a sampled series v[i * stride], i = 0..n-1, refined by a parabola through the three
// samples around it (the true peak of a smooth series lies between samples). A peak on the first
// or last sample is not refined (the series is not known to continue): see peak_magnitude_periodic.
// The first index of the largest key(v[i]) over i = 0..n-1 (stride 1), where `above(a, b)` says a
// beats b and NaN never beats anything (the loop `if (above(k_i, best)) best = i` from a start
// value `init` that every element must beat; -1 if none does): the value in four independent
// lanes, then its first occurrence, so no comparison waits for the last one (a chain of dependent
// max and index updates costs about 5 cycles an element). Exact: the same index and value.
template <class Key, class Above>
long first_best_index(const double* v, long n, double init, Key key, Above above) {
  double m[4] = {init, init, init, init};
  long i = 0;
  for (; i + 4 <= n; i += 4)
    for (int l = 0; l < 4; ++l) {
      const double a = key(v[i + l]);
      m[l] = above(a, m[l]) ? a : m[l];
    }
  for (; i < n; ++i) {
    const double a = key(v[i]);
    m[0] = above(a, m[0]) ? a : m[0];
  }
  double best = init;
  for (int l = 0; l < 4; ++l) best = above(m[l], best) ? m[l] : best;
  if (!above(best, init)) return -1;
  for (long j = 0; j < n; ++j)
    if (key(v[j]) == best) return j;  // an element equal to the best, not beaten by an earlier one
  return -1;
}

inline double peak_magnitude(const double* v, long n, long stride = 1) {
  long best = 0;
  double vmax = -1;
  if (stride == 1) {
    const long b = first_best_index(v, n, -1.0, [](double x) { return std::abs(x); },
                                    [](double a, double c) { return a > c; });
    if (b >= 0) best = b, vmax = std::abs(v[b]);
  } else {
    for (long i = 0; i < n; ++i) {
      const double a = std::abs(v[i * stride]);
      if (a > vmax) {
        vmax = a;
        best = i;
      }
    }
  }
  if (best > 0 && best < n - 1) {
    const double y0 = std::abs(v[(best - 1) * stride]), y2 = std::abs(v[(best + 1) * stride]);
    const double curv = y0 - 2.0 * vmax + y2;
    if (curv < 0) vmax -= (y0 - y2) * (y0 - y2) / (8.0 * curv);
  }
  return vmax;
}
inline double peak_magnitude(const std::vector<double>& v) {
  return peak_magnitude(v.data(), static_cast<long>(v.size()));
}

// The same for one period of a periodic series (v[n] follows v[n-1]): the parabola wraps around,
// so a peak on the first or last sample is refined too (issue 10: accelerations were 0.2 % low
// when the peak fell on sample 0).
inline double peak_magnitude_periodic(const std::vector<double>& v) {
  const long n = static_cast<long>(v.size());
  if (n < 3) return peak_magnitude(v);
  long best = 0;
  double vmax = -1;
  for (long i = 0; i < n; ++i)
    if (std::abs(v[i]) > vmax) vmax = std::abs(v[i]), best = i;
  const double y0 = std::abs(v[(best + n - 1) % n]), y2 = std::abs(v[(best + 1) % n]);
  const double curv = y0 - 2.0 * vmax + y2;
  if (curv < 0) vmax -= (y0 - y2) * (y0 - y2) / (8.0 * curv);
  return vmax;
}

// Cosine camber at chain position X (spans): amplitude (1 - cos 2 pi X) / 2, upward, zero over the
// piers; zero on the rigid, level approach X < 0 (physics.md section 3).
inline double camber_at(double amplitude, double X) {
  return (amplitude == 0.0 || X < 0.0) ? 0.0 : amplitude * 0.5 * (1.0 - std::cos(2.0 * kPi * X));
}

// Fourier coefficients of one period of P equally spaced samples y[j] (theta_j = 2 pi j / P):
//   y ~ a0 + sum_{i=1..H} a_i cos(i theta) + b_i sin(i theta).
struct FourierSeries {
  double a0 = 0;
  std::vector<double> a, b;  // harmonics 1..H
};
inline FourierSeries fourier_analysis(const std::vector<double>& y, int H) {
  const long P = static_cast<long>(y.size());
  FourierSeries f;
  f.a.assign(H, 0.0);
  f.b.assign(H, 0.0);
  for (long j = 0; j < P; ++j) f.a0 += y[j];
  f.a0 /= static_cast<double>(P);
  for (int i = 1; i <= H; ++i) {
    const double dth = 2.0 * kPi * i / static_cast<double>(P);
    const std::complex<double> rot(std::cos(dth), std::sin(dth));
    std::complex<double> z(1.0, 0.0);
    double as = 0, bs = 0;
    for (long j = 0; j < P; ++j) {
      if ((j & 63) == 0) z = std::polar(1.0, dth * static_cast<double>(j));  // bound the drift
      as += y[j] * z.real();
      bs += y[j] * z.imag();
      z *= rot;
    }
    const double scale = 2.0 / static_cast<double>(P);
    f.a[i - 1] = as * scale;
    f.b[i - 1] = bs * scale;
  }
  return f;
}

// fourier_analysis of two series of the same length at once (the rotations computed once for both):
// the same coefficients, bit for bit, as two calls.
inline std::pair<FourierSeries, FourierSeries> fourier_analysis(const std::vector<double>& y,
                                                                const std::vector<double>& u, int H) {
  const long P = static_cast<long>(y.size());
  if (static_cast<long>(u.size()) != P) return {fourier_analysis(y, H), fourier_analysis(u, H)};
  std::pair<FourierSeries, FourierSeries> f;
  for (FourierSeries* g : {&f.first, &f.second}) {
    g->a.assign(H, 0.0);
    g->b.assign(H, 0.0);
  }
  for (long j = 0; j < P; ++j) f.first.a0 += y[j];
  for (long j = 0; j < P; ++j) f.second.a0 += u[j];
  f.first.a0 /= static_cast<double>(P);
  f.second.a0 /= static_cast<double>(P);
  for (int i = 1; i <= H; ++i) {
    const double dth = 2.0 * kPi * i / static_cast<double>(P);
    const std::complex<double> rot(std::cos(dth), std::sin(dth));
    std::complex<double> z(1.0, 0.0);
    double as = 0, bs = 0, cs = 0, ds = 0;
    for (long j = 0; j < P; ++j) {
      if ((j & 63) == 0) z = std::polar(1.0, dth * static_cast<double>(j));  // bound the drift
      as += y[j] * z.real();
      bs += y[j] * z.imag();
      cs += u[j] * z.real();
      ds += u[j] * z.imag();
      z *= rot;
    }
    const double scale = 2.0 / static_cast<double>(P);
    f.first.a[i - 1] = as * scale;
    f.first.b[i - 1] = bs * scale;
    f.second.a[i - 1] = cs * scale;
    f.second.b[i - 1] = ds * scale;
  }
  return f;
}

// Sum over harmonics i = 1..n of Re(c_i e^{j i theta}) at P equally spaced theta in [0, 2 pi).
inline std::vector<double> harmonic_series(const std::vector<std::complex<double>>& c, long P) {
  std::vector<double> out(P, 0.0);
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double dtheta = 2.0 * kPi * static_cast<double>(i + 1) / static_cast<double>(P);
    const std::complex<double> rot(std::cos(dtheta), std::sin(dtheta));
    std::complex<double> z = c[i];
    for (long p = 0; p < P; ++p) {
      if ((p & 63) == 0) z = c[i] * std::polar(1.0, dtheta * static_cast<double>(p));
      out[p] += z.real();
      z *= rot;
    }
  }
  return out;
}

// Brent's method (Brent 1973, "zeroin") for a root of f on a bracket [a, b] with f(a) f(b) <= 0
// (fa = f(a), fb = f(b) already evaluated). Stops when the bracket is below
// 2 eps |b| + rel_tol |b| / 2, or when can_evaluate() says the evaluation budget is spent.
// Kept here rather than Boost's toms748_solve: the design iteration's evaluation sequence (and so
// its results) is that of zeroin.
struct RootResult {
  double root = 0;
  bool converged = false;
};
template <class F, class CanEvaluate>
RootResult brent_root(F&& f, double a, double fa, double b, double fb, double rel_tol,
                      CanEvaluate&& can_evaluate) {
  RootResult res{fb == 0 ? b : (fa == 0 ? a : b), fa == 0 || fb == 0};
  if (res.converged) return res;
  double c = a, fc = fa, d = b - a, e = d;
  while (true) {
    if ((fb > 0) == (fc > 0)) {
      c = a, fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {
      a = b, b = c, c = a;
      fa = fb, fb = fc, fc = fa;
    }
    const double tol =
        2 * std::numeric_limits<double>::epsilon() * std::abs(b) + 0.5 * rel_tol * std::abs(b);
    const double m = 0.5 * (c - b);
    if (std::abs(m) <= tol || fb == 0) {
      res.converged = true;
      break;
    }
    if (!can_evaluate()) break;
    if (std::abs(e) >= tol && std::abs(fa) > std::abs(fb)) {
      double pn, q;
      const double s = fb / fa;
      if (a == c) {
        pn = 2 * m * s;
        q = 1 - s;
      } else {
        const double qa = fa / fc, r = fb / fc;
        pn = s * (2 * m * qa * (qa - r) - (b - a) * (r - 1));
        q = (qa - 1) * (r - 1) * (s - 1);
      }
      if (pn > 0) q = -q;
      else pn = -pn;
      if (2 * pn < std::min(3 * m * q - std::abs(tol * q), std::abs(e * q))) {
        e = d;
        d = pn / q;
      } else {
        d = m;
        e = m;
      }
    } else {
      d = m;
      e = m;
    }
    a = b, fa = fb;
    b += std::abs(d) > tol ? d : (m > 0 ? tol : -tol);
    fb = f(b);
  }
  res.root = b;
  return res;
}

}  // namespace guideway
