// Section families: formulas and sources in section.h.
#include "guideway/section.h"

#include <cmath>
#include <stdexcept>

namespace guideway {

namespace {

constexpr double kInch = 0.0254;

// One symmetric I-beam: flanges b x t, web w, overall height h.
double single_i_I(double b, double t, double w, double h) {
  const double web = h - 2 * t;
  return 2 * (b * t * t * t / 12 + b * t * (h - t) * (h - t) / 4) + w * web * web * web / 12;
}
double single_i_area(double b, double t, double w, double h) { return 2 * b * t + w * (h - 2 * t); }

// Fritsch-Carlson / scipy PCHIP slopes of y(x).
std::vector<double> pchip_slopes(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  std::vector<double> d(n, 0.0), h(n - 1), delta(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    h[i] = x[i + 1] - x[i];
    delta[i] = (y[i + 1] - y[i]) / h[i];
  }
  if (n == 2) {
    d[0] = d[1] = delta[0];
    return d;
  }
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (delta[i - 1] * delta[i] <= 0) {
      d[i] = 0;
    } else {
      const double w1 = 2 * h[i] + h[i - 1], w2 = h[i] + 2 * h[i - 1];
      d[i] = (w1 + w2) / (w1 / delta[i - 1] + w2 / delta[i]);
    }
  }
  auto end_slope = [](double h0, double h1, double d0, double d1) {
    double s = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if (s * d0 <= 0) s = 0;
    else if (d0 * d1 <= 0 && std::abs(s) > 3 * std::abs(d0)) s = 3 * d0;
    return s;
  };
  d[0] = end_slope(h[0], h[1], delta[0], delta[1]);
  d[n - 1] = end_slope(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
  return d;
}

double hermite(const std::vector<double>& x, const std::vector<double>& y,
               const std::vector<double>& d, double xv) {
  std::size_t i = 0;
  while (i + 2 < x.size() && xv > x[i + 1]) ++i;
  const double hseg = x[i + 1] - x[i];
  const double s = (xv - x[i]) / hseg;
  const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s);
  const double h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
  return h00 * y[i] + h10 * hseg * d[i] + h01 * y[i + 1] + h11 * hseg * d[i + 1];
}

void check_dims(const char* family, double b, double t, double w, double max_height, bool box) {
  const std::string f(family);
  if (!(b > 0)) throw std::invalid_argument("section " + f + ": flange width must be > 0 m");
  if (!(t > 0)) throw std::invalid_argument("section " + f + ": flange thickness must be > 0 m");
  if (!(w > 0)) throw std::invalid_argument("section " + f + ": web thickness must be > 0 m");
  if (box ? !(b > 2 * w) : !(b >= w))
    throw std::invalid_argument("section " + f + (box ? ": width must exceed two web thicknesses"
                                                      : ": flange width must be >= the web thickness"));
  if (!(max_height > 2 * t))
    throw std::invalid_argument("section " + f + ": max_height must exceed two flange thicknesses");
}

}  // namespace

SectionFamily::SectionFamily() : SectionFamily(twin_i_beam()) {}

SectionFamily SectionFamily::twin_i_beam(double max_height) {
  SectionFamily s = single_i(60 * kInch, 5 * kInch, 10 * kInch, max_height);
  s.kind_ = SectionKind::TwinIBeam;
  return s;
}

SectionFamily SectionFamily::single_i(double b, double t, double w, double max_height) {
  check_dims("single_i", b, t, w, max_height, false);
  SectionFamily s(RawTag{});
  s.kind_ = SectionKind::SingleI;
  s.b_ = b, s.t_ = t, s.w_ = w, s.h_min_ = 2 * t, s.h_max_ = max_height;
  return s;
}

SectionFamily SectionFamily::box(double b, double t, double w, double max_height) {
  check_dims("box", b, t, w, max_height, true);
  SectionFamily s(RawTag{});
  s.kind_ = SectionKind::Box;
  s.b_ = b, s.t_ = t, s.w_ = w, s.h_min_ = 2 * t, s.h_max_ = max_height;
  return s;
}

SectionFamily SectionFamily::table(std::vector<std::array<double, 3>> rows) {
  if (rows.size() < 2)
    throw std::invalid_argument("section table: needs at least two [h m, I m^4, area m^2] rows");
  SectionFamily s(RawTag{});
  s.kind_ = SectionKind::Table;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& [h, I, a] = rows[i];
    const std::string row = "section table: row " + std::to_string(i + 1) + ": ";
    if (!(h > 0) || !std::isfinite(h)) throw std::invalid_argument(row + "height must be > 0 m");
    if (!(I > 0) || !std::isfinite(I)) throw std::invalid_argument(row + "I must be > 0 m^4");
    if (!(a > 0) || !std::isfinite(a)) throw std::invalid_argument(row + "area must be > 0 m^2");
    if (i > 0 && !(h > rows[i - 1][0]))
      throw std::invalid_argument(row + "heights must be strictly increasing");
    if (i > 0 && !(I > rows[i - 1][1]))
      throw std::invalid_argument(row + "I must be strictly increasing with height (I(h) must be "
                                  "monotone to be inverted)");
    s.th_.push_back(h);
    s.tlogI_.push_back(std::log(I));
    s.tloga_.push_back(std::log(a));
  }
  s.dlogI_ = pchip_slopes(s.th_, s.tlogI_);
  s.dloga_ = pchip_slopes(s.th_, s.tloga_);
  s.h_min_ = s.th_.front();
  s.h_max_ = s.th_.back();
  return s;
}

std::string SectionFamily::name() const {
  switch (kind_) {
    case SectionKind::TwinIBeam: return "twin_i_beam";
    case SectionKind::SingleI: return "single_i";
    case SectionKind::Box: return "box";
    case SectionKind::Table: return "table";
  }
  return "";
}

double SectionFamily::I_of(double h) const {
  switch (kind_) {
    case SectionKind::TwinIBeam: return 2 * single_i_I(b_, t_, w_, h);
    case SectionKind::SingleI: return single_i_I(b_, t_, w_, h);
    case SectionKind::Box: {
      const double inner = h - 2 * t_;
      return (b_ * h * h * h - (b_ - 2 * w_) * inner * inner * inner) / 12;
    }
    case SectionKind::Table: return std::exp(hermite(th_, tlogI_, dlogI_, h));
  }
  return 0;
}

double SectionFamily::area_of(double h) const {
  switch (kind_) {
    case SectionKind::TwinIBeam: return 2 * single_i_area(b_, t_, w_, h);
    case SectionKind::SingleI: return single_i_area(b_, t_, w_, h);
    case SectionKind::Box: return b_ * h - (b_ - 2 * w_) * (h - 2 * t_);
    case SectionKind::Table: return std::exp(hermite(th_, tloga_, dloga_, h));
  }
  return 0;
}

SectionProperties SectionFamily::at(double h) const {
  const double slack = 1e-12 * h_max_;
  if (!(h >= h_min_ - slack && h <= h_max_ + slack))
    throw std::out_of_range("section " + name() + ": height " + std::to_string(h) +
                            " m outside the family's range [" + std::to_string(h_min_) + ", " +
                            std::to_string(h_max_) + "] m");
  h = std::min(std::max(h, h_min_), h_max_);
  return {h, I_of(h), area_of(h), h / 2};
}

SectionProperties SectionFamily::with_I(double I) const {
  const double lo_I = I_of(h_min_), hi_I = I_of(h_max_);
  if (!(I >= lo_I * (1 - 1e-12) && I <= hi_I * (1 + 1e-12)))
    throw std::out_of_range("section " + name() + ": I = " + std::to_string(I) +
                            " m^4 outside the family's range [" + std::to_string(lo_I) + ", " +
                            std::to_string(hi_I) + "] m^4");
  double lo = h_min_, hi = h_max_;
  // Bisection on the strictly increasing I(h): 200 halvings reach the last bit of h.
  for (int it = 0; it < 200 && hi - lo > 4e-16 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (I_of(mid) < I) lo = mid;
    else hi = mid;
  }
  return at(0.5 * (lo + hi));
}

}  // namespace guideway
