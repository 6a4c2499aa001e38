// Section families (section.h): the twin I-beam of seed Fig. 4.3 / physics.md section 6, the
// parametric box and single-I families, user tables with monotone (PCHIP) interpolation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "guideway/section.h"
#include "guideway/spec_text.h"

namespace guideway {
namespace {

constexpr double kIn = 0.0254;
constexpr double kFt = 0.3048;

// physics.md section 6, in inches: a = 2 (600 + 10 (h - 10)), I = 2 [2 (60 5^3/12 +
// 300 (h/2 - 2.5)^2) + 10 (h - 10)^3 / 12].
double twin_area_in2(double h) { return 2 * (600 + 10 * (h - 10)); }
double twin_I_in4(double h) {
  return 2 * (2 * (60 * 125.0 / 12 + 300 * (h / 2 - 2.5) * (h / 2 - 2.5)) +
              10 * (h - 10) * (h - 10) * (h - 10) / 12);
}

std::string message_of(const std::string& text) {
  try {
    section_from_text(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Section, TwinIBeamMatchesTheReconstructedFormulas) {
  const SectionFamily s = SectionFamily::twin_i_beam();
  for (double h_in : {12.0, 40.0, 74.52, 120.0, 300.0}) {
    const SectionProperties p = s.at(h_in * kIn);
    EXPECT_NEAR(p.I / std::pow(kIn, 4) / twin_I_in4(h_in), 1.0, 1e-12) << h_in;
    EXPECT_NEAR(p.area / (kIn * kIn) / twin_area_in2(h_in), 1.0, 1e-12) << h_in;
    EXPECT_DOUBLE_EQ(p.c, p.height / 2);
  }
}

// Seed Table 4.4 / Step 6: I = 1.9e6 in^4 gives h = 6.21 ft and a = 2.49e3 in^2 (read off
// Fig. 4.2, so within 2 %).
TEST(Section, TwinIBeamTable44Section) {
  const SectionProperties p = SectionFamily::twin_i_beam().with_I(1.9e6 * std::pow(kIn, 4));
  EXPECT_NEAR(p.height / kFt / 6.21, 1.0, 0.02);
  EXPECT_NEAR(p.area / (kIn * kIn) / 2490, 1.0, 0.02);
}

TEST(Section, InverseIsExactAndMonotone) {
  for (const SectionFamily& s : {SectionFamily::twin_i_beam(), SectionFamily::box(3.0, 0.2, 0.3),
                                 SectionFamily::single_i(1.2, 0.15, 0.25)}) {
    double last_I = 0;
    for (int i = 0; i <= 50; ++i) {
      const double h = s.min_height() + (s.max_height() - s.min_height()) * i / 50.0;
      const SectionProperties p = s.at(h);
      EXPECT_GT(p.I, last_I);
      last_I = p.I;
      EXPECT_NEAR(s.with_I(p.I).height / h, 1.0, 1e-11) << s.name() << " h " << h;
    }
  }
}

// A box of 120 in x 5 in flanges with two 10 in webs has, in bending, exactly the twin I-beam's
// I and area (same flange and web material at the same distances); so does twice one I-beam.
TEST(Section, BoxAndSingleIReproduceTheTwinIBeam) {
  const SectionFamily twin = SectionFamily::twin_i_beam();
  const SectionFamily box = section_from_text("box");
  const SectionFamily one = section_from_text("single_i");
  for (double h : {0.3, 1.0, 1.9, 4.0}) {
    EXPECT_NEAR(box.at(h).I / twin.at(h).I, 1.0, 1e-12);
    EXPECT_NEAR(box.at(h).area / twin.at(h).area, 1.0, 1e-12);
    EXPECT_NEAR(2 * one.at(h).I / twin.at(h).I, 1.0, 1e-12);
    EXPECT_NEAR(2 * one.at(h).area / twin.at(h).area, 1.0, 1e-12);
  }
  const SectionFamily custom = section_from_text(
      R"({"family": "box", "width": 3.0, "flange_thickness": 0.2, "web_thickness": 0.3, "max_height": 5})");
  // Closed form of the box at h = 2 m: b h^3/12 - (b - 2w)(h - 2t)^3/12, b h - (b - 2w)(h - 2t).
  EXPECT_NEAR(custom.at(2.0).I, (3.0 * 8 - 2.4 * std::pow(1.6, 3)) / 12, 1e-12);
  EXPECT_NEAR(custom.at(2.0).area, 3.0 * 2 - 2.4 * 1.6, 1e-12);
  EXPECT_DOUBLE_EQ(custom.max_height(), 5.0);
}

// A table sampled from the twin I-beam every foot (2-20 ft): the PCHIP of log I and log a passes through
// the rows, stays monotone, and between rows is within 2 % of the exact family (PCHIP slopes
// are harmonic means, only first-order accurate where log I bends most, at the shallow end).
TEST(Section, TableInterpolatesMonotonically) {
  const SectionFamily twin = SectionFamily::twin_i_beam();
  std::string text = R"({"table": [)";
  for (int i = 2; i <= 20; ++i) {
    const SectionProperties p = twin.at(1.0 * i * kFt);
    char row[128];
    std::snprintf(row, sizeof row, "%s[%.17g, %.17g, %.17g]", i > 2 ? "," : "", p.height, p.I, p.area);
    text += row;
  }
  text += "]}";
  const SectionFamily table = section_from_text(text);
  EXPECT_EQ(table.name(), "table");
  EXPECT_NEAR(table.at(table.min_height()).I / twin.at(table.min_height()).I, 1.0, 1e-5);
  double last = 0;
  for (int i = 0; i <= 400; ++i) {
    const double h = table.min_height() + (table.max_height() - table.min_height()) * i / 400.0;
    const SectionProperties p = table.at(h);
    EXPECT_GT(p.I, last);
    last = p.I;
    EXPECT_NEAR(p.I / twin.at(h).I, 1.0, 0.02) << h;
    EXPECT_NEAR(p.area / twin.at(h).area, 1.0, 0.02) << h;
    EXPECT_NEAR(table.with_I(p.I).height / h, 1.0, 1e-10);
  }
}

TEST(Section, BadInputsAreClearErrors) {
  EXPECT_NE(message_of("triple_t").find("unknown family \"triple_t\""), std::string::npos);
  EXPECT_NE(message_of(R"({"family": "hexagon"})").find("unknown family \"hexagon\""),
            std::string::npos);
  EXPECT_NE(message_of(R"({"table": [[1, 0.5, 1], [2, 0.4, 1.2]]})")
                .find("row 2: I must be strictly increasing"),
            std::string::npos);
  EXPECT_NE(message_of(R"({"table": [[1, 0.5, 1], [1, 0.6, 1.2]]})")
                .find("row 2: heights must be strictly increasing"),
            std::string::npos);
  EXPECT_NE(message_of(R"({"table": [[1, 0.5, 1]]})").find("at least two"), std::string::npos);
  EXPECT_NE(message_of(R"({"family": "box", "depth": 2})").find("unknown key \"depth\""),
            std::string::npos);
  EXPECT_THROW(SectionFamily::twin_i_beam().with_I(1e3), std::out_of_range);
  EXPECT_THROW(SectionFamily::twin_i_beam().at(20.0), std::out_of_range);
}

}  // namespace
}  // namespace guideway
