// Comfort specifications: see comfort.h for the definitions and their sources.
#include "guideway/comfort.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "guideway/units.h"

namespace guideway {

namespace {

// dot-tlv-1975 (physics.md section 6, reconstruction of seed Fig. 4.1).
constexpr double kDotLevelG = 0.040;
constexpr double kDotLowCorner = 3.0;   // Hz
constexpr double kDotHighCorner = 12.0;  // Hz

// ISO 2631 (1974), a_z: 1 h fatigue-decreased proficiency 1.18 m/s^2 rms in 4-8 Hz; the reduced
// comfort boundary is that level divided by 3.15 (-10 dB).
constexpr double kIsoFdp1h = 1.18;
constexpr double kIsoComfortDivisor = 3.15;
constexpr double kIsoLowCorner = 4.0;
constexpr double kIsoHighCorner = 8.0;

double corner_law(double f, double level, double low, double high) {
  if (f < low) return level * std::sqrt(low / f);
  if (f > high) return level * f / high;
  return level;
}

double table_level(const std::vector<std::pair<double, double>>& t, double f) {
  if (f <= t.front().first) return t.front().second;
  if (f >= t.back().first) return t.back().second;
  auto it = std::upper_bound(t.begin(), t.end(), f,
                             [](double x, const std::pair<double, double>& p) { return x < p.first; });
  const auto& hi = *it;
  const auto& lo = *(it - 1);
  const double w = std::log(f / lo.first) / std::log(hi.first / lo.first);
  return std::exp((1 - w) * std::log(lo.second) + w * std::log(hi.second));
}

}  // namespace

const std::vector<std::string>& comfort_names() {
  static const std::vector<std::string> names = {"dot-tlv-1975", "iso2631-1974-reduced-comfort",
                                                 "none"};
  return names;
}

double ComfortSpec::permissible_rms(double f) const {
  if (!(f > 0)) throw std::invalid_argument("comfort: frequency must be > 0 Hz");
  switch (kind) {
    case ComfortKind::DotTlv1975:
      return scale * corner_law(f, kDotLevelG * kStandardGravity, kDotLowCorner, kDotHighCorner);
    case ComfortKind::Iso2631_1974_1h:
      return scale * corner_law(f, kIsoFdp1h / kIsoComfortDivisor, kIsoLowCorner, kIsoHighCorner);
    case ComfortKind::None:
      return std::numeric_limits<double>::infinity();
    case ComfortKind::Table:
      return scale * table_level(table, f);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

std::string ComfortSpec::name() const {
  switch (kind) {
    case ComfortKind::DotTlv1975: return "dot-tlv-1975";
    case ComfortKind::Iso2631_1974_1h: return "iso2631-1974-reduced-comfort";
    case ComfortKind::None: return "none";
    case ComfortKind::Table: return "table";
  }
  return "";
}

void ComfortSpec::validate() const {
  if (!(scale > 0) || !std::isfinite(scale))
    throw std::invalid_argument("comfort_scale: must be a finite number > 0");
  if (kind != ComfortKind::Table) return;
  if (table.empty()) throw std::invalid_argument("comfort table: needs at least one [Hz, m/s^2] row");
  for (std::size_t i = 0; i < table.size(); ++i) {
    const auto& [f, a] = table[i];
    if (!(f > 0) || !std::isfinite(f))
      throw std::invalid_argument("comfort table: row " + std::to_string(i + 1) +
                                  ": frequency must be > 0 Hz");
    if (!(a > 0) || !std::isfinite(a))
      throw std::invalid_argument("comfort table: row " + std::to_string(i + 1) +
                                  ": permissible rms acceleration must be > 0 m/s^2");
    if (i > 0 && !(f > table[i - 1].first))
      throw std::invalid_argument("comfort table: frequencies must be strictly increasing (row " +
                                  std::to_string(i + 1) + ")");
  }
}

}  // namespace guideway
