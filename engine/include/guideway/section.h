// Span cross-section families as data (seed Figs. 4.2-4.3, physics.md section 6). A family maps
// the overall height h (m) to the second moment of area I (m^4), the area a (m^2) and the
// extreme-fibre distance c (m); I(h) is strictly increasing on [min_height, max_height] so the
// design inverts I -> h uniquely. All values SI.
//
//   twin_i_beam  seed Fig. 4.3 as reconstructed from Table 4.4: two I-beams, each with two
//                flanges 60 in wide x 5 in thick and a 10 in web; h >= 10 in:
//                  a = 2 (600 + 10 (h - 10)) in^2,
//                  I = 2 [ 2 (60 5^3/12 + 300 (h/2 - 2.5)^2) + 10 (h - 10)^3 / 12 ] in^4.
//   single_i     one symmetric I-beam: flanges flange_width x flange_thickness, web web_thickness:
//                  a = 2 b t + w (h - 2t),  I = 2 [b t^3/12 + b t (h - t)^2/4] + w (h - 2t)^3/12.
//                  Defaults: the twin I-beam's single beam (60 in, 5 in, 10 in).
//   box          symmetric single-cell box: flanges width x flange_thickness, two webs of
//                  web_thickness each: a = b h - (b - 2w)(h - 2t),
//                  I = b h^3/12 - (b - 2w)(h - 2t)^3/12. Defaults 120 in, 5 in, 10 in: in
//                  bending identical to twin_i_beam (a check in the tests).
//   table        user rows (h, I, area), h and I strictly increasing, area > 0; log I and log a
//                are interpolated in h with monotone piecewise-cubic Hermite (PCHIP,
//                Fritsch-Carlson), so I(h) stays monotone and the inverse is unique.
// c = h/2 for all (symmetric sections). Heights outside [min_height, max_height] are not
// available: a design needing a deeper section fails ("too deep"); one satisfied by a shallower
// section than min_height uses the shallowest (comfort_ratio < 1).
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace guideway {

enum class SectionKind { TwinIBeam, SingleI, Box, Table };

struct SectionProperties {
  double height = 0;  // m
  double I = 0;       // m^4
  double area = 0;    // m^2
  double c = 0;       // extreme-fibre distance, m
};

class SectionFamily {
 public:
  // The built-in twin I-beam, heights 10 in .. 30 ft.
  SectionFamily();
  static SectionFamily twin_i_beam(double max_height = 9.144);
  // Flange width b, flange thickness t, web thickness w (single_i: one web; box: two webs), m.
  static SectionFamily single_i(double b, double t, double w, double max_height = 9.144);
  static SectionFamily box(double b, double t, double w, double max_height = 9.144);
  // Rows (h m, I m^4, area m^2). Throws std::invalid_argument for fewer than 2 rows or
  // non-monotone / non-positive data, naming the row.
  static SectionFamily table(std::vector<std::array<double, 3>> rows);

  SectionKind kind() const { return kind_; }
  std::string name() const;
  double min_height() const { return h_min_; }
  double max_height() const { return h_max_; }
  double min_I() const { return at(h_min_).I; }
  double max_I() const { return at(h_max_).I; }

  // Properties at height h in [min_height, max_height] (throws std::out_of_range outside).
  SectionProperties at(double h) const;
  // The section with I(h) = I; I must lie in [min_I, max_I] (throws std::out_of_range outside).
  SectionProperties with_I(double I) const;

 private:
  struct RawTag {};
  explicit SectionFamily(RawTag) {}
  double I_of(double h) const;
  double area_of(double h) const;
  SectionKind kind_ = SectionKind::TwinIBeam;
  double b_ = 0, t_ = 0, w_ = 0;  // flange width, flange thickness, web thickness (per web)
  double h_min_ = 0, h_max_ = 0;
  // Table: heights, log I, log a and their PCHIP slopes.
  std::vector<double> th_, tlogI_, tloga_, dlogI_, dloga_;
};

}  // namespace guideway
