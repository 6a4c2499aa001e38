// Exact normal modes of a k-span continuous beam on rigid pinned supports (seed Appendix A.1,
// physics.md section 2), in the report's nondimensional form: X = x / l_s in [0, k], modes
// normalised so that  integral_0^k phi_m(X)^2 dX = 1,  modal frequency omega_m / omega* = (lambda_m/pi)^2.
//
// Band j = 1, 2, ... holds exactly k eigenvalues in [j*pi, lambda_cc,j): lambda = j*pi with all
// support moments zero, and for n = 1..k-1 the root of
//     (cosh L sin L - sinh L cos L) / (sinh L - sin L) = -cos(n pi / k)
// with support moments M_i = sin(i n pi / k).
//
// On span i (local xi in [0,1]) every mode is a combination of the four bounded functions
//     b(xi) = [ sin(L xi), cos(L xi), exp(L (xi - 1)), exp(-L xi) ]
// so shapes, slopes, curvatures and integrals (pad averages) are evaluated in closed form, with no
// quadrature and no large intermediate numbers, for any lambda.
#pragma once

#include <array>
#include <memory>
#include <vector>

namespace guideway {

struct BeamMode {
  double lambda = 0;           // eigenvalue per span length
  double frequency_ratio = 0;  // omega_m / omega* = (lambda / pi)^2
  int band = 1;                // 1-based band index
  double exp_neg_lambda = 0;   // exp(-lambda), used by the integrals
  // coef[i] = coefficients of phi on span i in the basis b(xi) above (already normalised).
  std::vector<std::array<double, 4>> coef;
  // integral_start[i] = integral_0^i phi dX (the antiderivative at the start of span i).
  std::vector<double> integral_start;
};

class BeamModes {
 public:
  // The first `mode_count` modes (ascending lambda) of a `spans`-span unit; spans >= 1,
  // mode_count >= 1. Throws std::invalid_argument for bad arguments.
  BeamModes(int spans, int mode_count);

  int spans() const { return spans_; }
  int size() const { return static_cast<int>(modes_.size()); }
  const BeamMode& mode(int m) const { return modes_[m]; }
  const std::vector<BeamMode>& modes() const { return modes_; }

  // Point values on the unit, X in [0, k]; zero outside. Derivatives are d/dX.
  double shape(int m, double X) const;
  double slope(int m, double X) const;
  double curvature(int m, double X) const;  // phi''
  // Third derivative on span `span` (0-based) at local xi in [0, 1]; the side of a support is
  // explicit because the shear (and so the support reaction) jumps there.
  double third_derivative(int m, int span, double xi) const;
  // Antiderivative  integral_0^X phi dX, clamped: 0 for X <= 0, the full integral for X >= k.
  double integral(int m, double X) const;
  // Average of phi over the part of the pad [Xc - Lp/2, Xc + Lp/2] that lies on the unit,
  // divided by the whole pad length (a pad half off the unit carries half its load here).
  // For Lp == 0 this is shape(m, Xc).
  double pad_average(int m, double Xc, double Lp) const;

 private:
  int spans_;
  std::vector<BeamMode> modes_;
};

// Modes by frequency (EN 1990 A2.4.4.2.1, EN 1991-2 6.4.6.3.3 (3)): the number of lowest modes of
// a k-span unit whose frequency is at most max(cutoff, 1.5 f1, f3), all frequencies as ratios to
// f* (f1 = f* on rigid pinned supports; cutoff = 30 Hz / f* for the codes' 30 Hz). Throws
// std::invalid_argument if that takes more than max_modes modes (or cutoff is not positive).
int modes_for_cutoff(int k, double cutoff_ratio, int max_modes);

// BeamModes(spans, mode_count), memoised per thread: the geometry of a unit is a pure function of
// its two integers, and a sweep asks for the same few again and again (docs/solvers.md, "Cost").
// The object is the one the constructor builds, bit for bit; it lives while the thread does (at
// most 8 a thread: the least recently used goes). Throws as the constructor does.
std::shared_ptr<const BeamModes> shared_beam_modes(int spans, int mode_count);
// The frequency ratio max(cutoff, 1.5 f1, f3) / f* that modes_for_cutoff applies.
double mode_cutoff_ratio(int k, double cutoff_ratio);

// Clamped-clamped roots (cosh L cos L = 1) that close band j: 4.7300, 7.8532, ...
double clamped_clamped_root(int band);

// Evaluates all modes' shape and antiderivative at equally spaced points x0 + n*dx, n = 0, 1, ...
// Within a span the basis is advanced by exact rotation / scaling recurrences and re-evaluated
// from its closed form whenever a span boundary is crossed, so the hot loop evaluates no
// trigonometric or hyperbolic function. Values outside [0, k] follow shape() / integral().
class ShapeSampler {
 public:
  enum Outputs : unsigned { kShape = 1u, kIntegral = 2u, kBoth = 3u };
  ShapeSampler(const BeamModes& modes, double x0, double dx, Outputs outputs = kBoth);
  // Moves to point n (must be the next point, or any point: a jump re-evaluates exactly).
  void seek(long n);
  void next() { seek(index_ + 1); }
  long index() const { return index_; }
  double position() const { return x_; }
  const std::vector<double>& shape() const { return shape_; }      // phi_m(x)
  const std::vector<double>& integral() const { return integral_; }  // integral_0^x phi_m

 private:
  void enter_span();  // the span's coefficients and the exact basis at x
  void update_outputs();
  template <bool Shape, bool Integral>
  void advance();  // one step within the span: the recurrences and the outputs in one pass
  const BeamModes& modes_;
  Outputs outputs_;
  int nm_, k_;
  double x0_, dx_, x_ = 0;
  long index_ = -1;
  int span_ = -2;  // span index of x (-1 before the unit, k after it)
  // Structure of arrays, component q of mode m at data_[q nm + m] (the loop over the modes
  // vectorizes): the basis b(xi) at x (sin L xi, cos L xi, e^{L (xi - 1)}, e^{-L xi}), the step
  // factors (cos L dx, sin L dx, e^{L dx}, e^{-L dx}), the current span's coefficients, the
  // antiderivative at the span's start, L and e^{-L}.
  enum Slot : int { kBasis = 0, kStep = 4, kCoef = 8, kStart = 12, kLambda = 13, kExpNegLambda = 14, kSlots = 15 };
  double* slot(int q) { return data_.data() + static_cast<std::size_t>(q) * static_cast<std::size_t>(nm_); }
  const double* slot(int q) const { return data_.data() + static_cast<std::size_t>(q) * static_cast<std::size_t>(nm_); }
  std::vector<double> data_;
  std::vector<double> shape_, integral_;
};

// The antiderivatives of all modes at E points moving together, x0_e + n dx (n = 0, 1, ...: the
// edges of the pads of a passage): the values of E ShapeSamplers (kIntegral) stepped with next(),
// bit for bit, with the step of every point inside its span done in one loop over modes and
// points (it vectorizes). integral(m, e) = integral_0^x phi_m at point e.
class IntegralSampler {
 public:
  IntegralSampler(const BeamModes& modes, const std::vector<double>& x0, double dx);
  void next();  // n -> n + 1 (the first call after construction evaluates n = 0)
  int points() const { return E_; }
  double integral(int m, int e) const { return integral_[static_cast<std::size_t>(e * nm_ + m)]; }

 private:
  void enter_span(int e);   // the span's coefficients and the exact basis at point e
  void output(int e);       // point e's outputs from its basis
  const BeamModes& modes_;
  int nm_, k_, E_;
  double dx_;
  long index_ = -1;
  std::vector<double> x0_, x_;
  std::vector<int> span_;  // per point: span of x (-1 before the unit, k after it; -2: none yet)
  // Component q of mode m at point e: data_[q nm E + e nm + m] (slots as ShapeSampler).
  enum Slot : int { kBasis = 0, kStep = 4, kCoef = 8, kStart = 12, kLambda = 13, kExpNegLambda = 14, kSlots = 15 };
  double* slot(int q) { return data_.data() + static_cast<std::size_t>(q) * static_cast<std::size_t>(nm_ * E_); }
  std::vector<double> data_;
  std::vector<double> integral_;  // [e nm + m]
  std::vector<char> advance_;     // per point: steps within its span this time
  std::vector<long> stable_until_;  // per point: the first index that may be in another span
  int span_at(int e, long n) const;
  long first_change(int e, long n, int span) const;
};

}  // namespace guideway
