// `guideway table` layout and unit conversions (report Tables 5.2-5.9 layout).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "guideway/errors.h"
#include "guideway/table.h"

namespace guideway {
namespace {

// A 2 (k) x 2 (span_length) design cube; one cell failed.
Cube small_cube() {
  Cube c;
  CubeDim k{"k", 2, false, {{"k", "1", false, {1, 3}, {}}}};
  CubeDim l{"span_length", 2, false, {{"span_length", "m", false, {15.24, 30.48}, {}}}};
  c.dims = {k, l};
  c.status = {1, 1, 1, 2};
  c.case_id = {"a", "b", "c", "d"};
  c.error = {"", "", "", "section too deep"};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // 9.66e12 lb in^2 = 2.7725e10 N m^2 (4.4482216152605 N/lbf, 0.0254 m/in).
  c.outputs.push_back({"EI", "N m^2", "", TrailingDim::None, {2.772e10, 1e10, 2e10, nan}});
  c.outputs.push_back({"height", "m", "", TrailingDim::None, {1.8928, 1, 2, nan}});
  c.outputs.push_back({"deflection_ratio", "1", "", TrailingDim::None, {1.0 / 4540, 1e-4, 2e-4, nan}});
  c.outputs.push_back({"concrete_per_length", "m^3/m", "", TrailingDim::None, {1.0, 1, 1, nan}});
  return c;
}

TEST(Table, ReportLayoutInUsUnits) {
  TableOptions o;
  o.cols = {"span_length"};
  const std::string md = render_tables(small_cube(), o);
  EXPECT_NE(md.find("| k | quantity | 50 ft | 100 ft |"), std::string::npos) << md;
  EXPECT_NE(md.find("| single span | EI (lb in^2) | 9.66e+12 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| single span | h (ft) | 6.21 |"), std::string::npos) << md;
  EXPECT_NE(md.find("1/4540"), std::string::npos) << md;
  // 1 m^3 per m of guideway = 1609.344 / 0.764554857984 = 2105 cubic yards per mile.
  EXPECT_NE(md.find("| 3-span | cubic yards per mile | 2105 | failed[1] |"), std::string::npos) << md;
  EXPECT_NE(md.find("[1] d: section too deep"), std::string::npos) << md;
}

TEST(Table, CsvInSiUnits) {
  TableOptions o;
  o.cols = {"span_length"};
  o.format = "csv";
  o.units = "si";
  o.values = {"EI"};
  const std::string csv = render_tables(small_cube(), o);
  EXPECT_NE(csv.find("table,k,quantity,15.24 m,30.48 m"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",single span,EI (N m^2),2.772e+10,1e+10"), std::string::npos) << csv;
}

// Issue 11.7: the US table wrote "f1 (hertz)"; a unit is a unit.
TEST(Table, FrequencyIsInHzInBothSystems) {
  Cube c = small_cube();
  c.outputs.push_back({"f1", "Hz", "", TrailingDim::None, {2.0, 3, 4, 0}});
  TableOptions o;
  o.cols = {"span_length"};
  o.values = {"f1"};
  const std::string md = render_tables(c, o);
  EXPECT_NE(md.find("| single span | f1 (Hz) | 2.0 | 3.0 |"), std::string::npos) << md;
  EXPECT_EQ(md.find("hertz"), std::string::npos) << md;
}

// Issue 11.9: tables as data. One row per case, bare names, the units in their own row.
TEST(Table, TidyHasOneRowPerCaseAndAUnitsRow) {
  TableOptions o;
  o.format = "tidy";
  o.values = {"EI", "height"};
  const std::string us = render_tables(small_cube(), o);
  EXPECT_NE(us.find("case_id,status,k,span_length,EI,height\n"), std::string::npos) << us;
  EXPECT_NE(us.find("units,,1,ft,lb in^2,ft\n"), std::string::npos) << us;
  // 2.772e10 N m^2 / (4.4482216152605 N/lbf x 0.0254^2 m^2/in^2) = 9.65916e12 lb in^2; 1.8928 m = 6.20997 ft.
  EXPECT_NE(us.find("a,done,1,50,9.65916e+12,6.20997\n"), std::string::npos) << us;
  EXPECT_NE(us.find("d,failed,3,100,,\n"), std::string::npos) << us;
  std::size_t lines = 0;
  for (char ch : us) lines += ch == '\n';
  EXPECT_EQ(lines, 2u + 4u);  // header, units, one per case
  o.units = "si";
  o.format = "long";
  const std::string lng = render_tables(small_cube(), o);
  EXPECT_NE(lng.find("case_id,status,k,span_length,quantity,value,unit\n"), std::string::npos) << lng;
  EXPECT_NE(lng.find("b,done,1,30.48,EI,1e+10,N m^2\n"), std::string::npos) << lng;
  EXPECT_NE(lng.find("b,done,1,30.48,height,1,m\n"), std::string::npos) << lng;
}

TEST(Table, UnknownNamesAreUsageErrors) {
  TableOptions o;
  o.cols = {"fv"};
  EXPECT_THROW(render_tables(small_cube(), o), UsageError);
  o.cols = {"span_length"};
  o.values = {"nope"};
  EXPECT_THROW(render_tables(small_cube(), o), UsageError);
}

}  // namespace
}  // namespace guideway
