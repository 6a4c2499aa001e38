// Comfort specifications (comfort.h): the reconstructed seed Fig. 4.1 (dot-tlv-1975), the
// ISO 2631 (1974) one-hour reduced-comfort boundary, user tables and the scale.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "guideway/comfort.h"
#include "guideway/spec_text.h"
#include "guideway/units.h"

namespace guideway {
namespace {

constexpr double g = kStandardGravity;

std::string message_of(const std::string& text) {
  try {
    comfort_from_text(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// physics.md section 6: 0.040 g for 3-12 Hz, 0.040 g sqrt(3/f) below, 0.040 g f/12 above.
TEST(Comfort, DotTlv1975Reconstruction) {
  const ComfortSpec c = comfort_from_text("dot-tlv-1975");
  EXPECT_EQ(c.name(), "dot-tlv-1975");
  for (double f : {3.0, 5.0, 12.0}) EXPECT_NEAR(c.permissible_rms(f), 0.040 * g, 1e-12);
  EXPECT_NEAR(c.permissible_rms(0.75), 0.080 * g, 1e-12);
  EXPECT_NEAR(c.permissible_rms(24.0), 0.080 * g, 1e-12);
  // Seed Step 4 reads 0.045 g off Fig. 4.1 at 2.2 Hz (a plot read to about 5 %); ours 0.0467 g.
  EXPECT_NEAR(c.permissible_rms(2.2) / g / 0.045, 1.0, 0.05);
}

// ISO 2631:1974, a_z: 1 h fatigue-decreased proficiency 1.18 m/s^2 in 4-8 Hz, reduced comfort
// = FDP / 3.15; below 4 Hz the level grows as 1/sqrt(f) (twice the 4-8 Hz level at 1 Hz),
// above 8 Hz in proportion to f (ten times at 80 Hz).
TEST(Comfort, Iso2631OneHourReducedComfort) {
  const ComfortSpec c = comfort_from_text("iso2631-1974-reduced-comfort");
  EXPECT_EQ(c.name(), "iso2631-1974-reduced-comfort");
  EXPECT_EQ(comfort_from_text("iso-2631-1974-1h").name(), c.name());  // alias
  const double flat = 1.18 / 3.15;
  for (double f : {4.0, 5.0, 6.3, 8.0}) EXPECT_NEAR(c.permissible_rms(f), flat, 1e-12);
  EXPECT_NEAR(c.permissible_rms(1.0), 2 * flat, 1e-12);
  EXPECT_NEAR(c.permissible_rms(2.0), std::sqrt(2.0) * flat, 1e-12);
  EXPECT_NEAR(c.permissible_rms(16.0), 2 * flat, 1e-12);
  EXPECT_NEAR(c.permissible_rms(80.0), 10 * flat, 1e-12);
}

TEST(Comfort, TableIsLogLogWithFlatEnds) {
  const ComfortSpec c = comfort_from_text(R"({"table": [[1, 0.8], [4, 0.4], [16, 0.8]]})");
  EXPECT_EQ(c.name(), "table");
  EXPECT_NEAR(c.permissible_rms(2.0), std::sqrt(0.8 * 0.4), 1e-12);  // geometric mean
  EXPECT_NEAR(c.permissible_rms(8.0), std::sqrt(0.4 * 0.8), 1e-12);
  EXPECT_NEAR(c.permissible_rms(4.0), 0.4, 1e-12);
  EXPECT_NEAR(c.permissible_rms(0.1), 0.8, 1e-12);
  EXPECT_NEAR(c.permissible_rms(100.0), 0.8, 1e-12);
  // A table of the dot-tlv-1975 corners reproduces it where it is a power law of f.
  const ComfortSpec dot = comfort_from_text("dot-tlv-1975");
  const ComfortSpec copy = comfort_from_text(
      "{\"table\": [[0.5, " + std::to_string(dot.permissible_rms(0.5)) + "], [3, " +
      std::to_string(dot.permissible_rms(3)) + "], [12, " + std::to_string(dot.permissible_rms(12)) +
      "], [48, " + std::to_string(dot.permissible_rms(48)) + "]]}");
  for (double f : {0.7, 1.3, 2.2, 5.0, 20.0})
    EXPECT_NEAR(copy.permissible_rms(f) / dot.permissible_rms(f), 1.0, 1e-5) << f;
}

TEST(Comfort, ScaleAndNone) {
  EXPECT_NEAR(comfort_from_text("dot-tlv-1975", 2.0).permissible_rms(5.0), 0.080 * g, 1e-12);
  EXPECT_TRUE(std::isinf(comfort_from_text("none").permissible_rms(5.0)));
}

TEST(Comfort, BadInputsAreClearErrors) {
  EXPECT_NE(message_of("iso-2631-1997").find("unknown specification \"iso-2631-1997\""),
            std::string::npos);
  EXPECT_NE(message_of(R"({"table": [[4, 0.4], [2, 0.5]]})").find("strictly increasing (row 2)"),
            std::string::npos);
  EXPECT_NE(message_of(R"({"table": [[4, -0.4]]})").find("row 1: permissible rms"), std::string::npos);
  EXPECT_NE(message_of(R"({"table": [[4, 0.4, 1]]})").find("each row must be [Hz, m/s^2]"),
            std::string::npos);
  EXPECT_NE(message_of(R"({"table": []})").find("at least one"), std::string::npos);
  EXPECT_THROW(comfort_from_text("dot-tlv-1975", 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace guideway
