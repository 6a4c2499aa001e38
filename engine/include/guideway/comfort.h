// Passenger comfort specifications as data (seed section 4.1, Fig. 4.1; physics.md section 6).
//
// A specification gives the permissible rms vertical body acceleration, in m/s^2, of one
// harmonic (one-octave band) at frequency f in Hz. The design procedure divides each harmonic's
// rms acceleration by this level; the largest ratio limits the design. Built in:
//
//   dot-tlv-1975   The report's Fig. 4.1 ("extension of the one-hour comfort criteria of ISO"),
//                  as RECONSTRUCTED from its own numbers (the figure itself is not legible):
//                  0.040 g for 3-12 Hz, 0.040 g sqrt(3/f) below 3 Hz, 0.040 g f/12 above 12 Hz.
//                  This reproduces the first design iteration of Table 4.4 (EI = 9.66e12 lb in^2).
//   iso2631-1974-reduced-comfort (alias iso-2631-1974-1h)
//                  ISO 2631 (1974), vertical a_z, "reduced comfort" boundary for 1 h exposure:
//                  the fatigue-decreased-proficiency boundary (1.18 m/s^2 rms at 4-8 Hz for 1 h)
//                  divided by 3.15 (-10 dB), i.e. 0.3746 m/s^2 flat for 4-8 Hz,
//                  x sqrt(4/f) below 4 Hz, x f/8 above 8 Hz. The standard covers 1-80 Hz; the
//                  same laws are continued outside that range.
//   none           No rms criterion (every level permissible): use with peak_limit alone.
//   table          User points (f Hz, permissible rms m/s^2), f strictly increasing, levels > 0,
//                  interpolated linearly in log f - log a; outside the table the end level holds.
//
// `scale` (job key comfort_scale) multiplies every permissible level. A peak criterion
// (job key peak_limit, m/s^2, e.g. EN 1990 Annex A2 body accelerations 1.0 / 1.3 / 2.0 m/s^2)
// limits the time-domain peak body acceleration; it is held by the design, not here.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace guideway {

enum class ComfortKind { DotTlv1975, Iso2631_1974_1h, None, Table };

struct ComfortSpec {
  ComfortKind kind = ComfortKind::DotTlv1975;
  std::vector<std::pair<double, double>> table;  // (Hz, m/s^2), Table only
  double scale = 1.0;                            // comfort_scale

  // Permissible rms acceleration (m/s^2) of a harmonic at f Hz (f > 0); +inf for None.
  double permissible_rms(double frequency_hz) const;
  // Canonical name: "dot-tlv-1975", "iso2631-1974-reduced-comfort", "none" or "table".
  std::string name() const;
  // Throws std::invalid_argument naming the rule: scale > 0; table non-empty, f > 0 strictly
  // increasing, levels > 0.
  void validate() const;
};

// Names of the built-in specifications.
const std::vector<std::string>& comfort_names();

}  // namespace guideway
