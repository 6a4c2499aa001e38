// Every printed column of the design tables checked against the seed report with a tolerance
// taken from the source's precision (issue 12, item 10). The row-by-row table is printed by
// Design.Tables52to54 (test_design.cpp); here each column gets its own assertion.
// The stress column is asserted in test_design.cpp: Design.Tables52to54 (the report's own h, y_m
// through stress_from: deflection's relation) and Design.Tables52to54ReportProcedureOnAppendixFGrid
// (design_vc: appendix-f, the report's Vc-quantised procedure; docs/design.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "csv.h"
#include "design_fixtures.h"
#include "guideway/design.h"

namespace guideway {
namespace {

using testing::kFt;
using testing::kIn;
using testing::kLbf;

constexpr double kLbIn2 = kLbf * kIn * kIn;
constexpr double kYd3PerMile = 1609.344 / 0.764554857984;  // (m^3 per m) -> (yd^3 per mile)

struct Columns {
  std::vector<std::string> names;
  std::vector<std::vector<double>> dev;  // |engine / report - 1| per column, unflagged rows
};

Columns tables_5_2_to_5_4() {
  const auto t = testing::read_csv(testing::data_path("report_tables_5_2_to_5_4.csv"));
  Columns c;
  c.names = {"EI_lb_in2", "area_in2", "height_ft", "f1_hz", "ls_over_ym", "cy_per_mile"};
  c.dev.resize(c.names.size());
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    DesignProblem p = testing::report_table_row_problem(t, r);
    const DesignResult d = design_guideway(p);
    EXPECT_TRUE(d.ok) << "row " << r << ": " << d.error;
    const std::vector<double> mine = {d.EI / kLbIn2, d.area / (kIn * kIn), d.height / kFt, d.f1,
                                      1.0 / d.deflection_ratio, d.concrete_per_length * kYd3PerMile};
    const auto it = t.rows[r].find("flags");
    const std::string flags = it == t.rows[r].end() ? "" : it->second;
    for (std::size_t col = 0; col < c.names.size(); ++col)
      if (flags.find(c.names[col] + ":") == std::string::npos)
        c.dev[col].push_back(std::abs(mine[col] / t.number(r, c.names[col]) - 1.0));
  }
  return c;
}

// Per column: the median engine/report deviation within 5 %. Source precision: the report sizes
// each design against the comfort curve read off its Fig. 4.1 (a plot read to about 5 %: Step 4
// reads 0.045 g where the curve gives 0.0467 g), and the required EI scales linearly with that
// limit; area, height, f1, y_m/l_s and material follow EI with exponents <= 1, so 5 % bounds a
// faithful reconstruction of every column. The median is used because single designs can settle on
// a different Vc fixed point (the report iterates by hand); the count within 10 % is printed.
TEST(DesignColumns, EveryColumnOfTables52to54MedianWithinPlotPrecision) {
  const Columns c = tables_5_2_to_5_4();
  for (std::size_t col = 0; col < c.names.size(); ++col) {
    auto v = c.dev[col];
    ASSERT_GE(v.size(), 50u) << c.names[col];
    std::sort(v.begin(), v.end());
    const double median = v[v.size() / 2];
    const auto within10 = std::count_if(v.begin(), v.end(), [](double x) { return x <= 0.10; });
    std::printf("%-12s median |r-1| %.4f, %ld of %zu within 10 %%\n", c.names[col].c_str(), median,
                static_cast<long>(within10), v.size());
    EXPECT_LE(median, 0.05) << c.names[col];
  }
}

// The material column is the area times a unit conversion: the report's own yd^3/mi must follow
// from its printed area (both to three significant figures: each rounded by at most 0.5 % of a
// leading digit 1, so 1 % together), and the engine's from its area exactly.
TEST(DesignColumns, MaterialColumnIsAreaInCubicYardsPerMile) {
  const auto t = testing::read_csv(testing::data_path("report_tables_5_2_to_5_4.csv"));
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const std::string flags = t.rows[r].count("flags") ? t.rows[r].at("flags") : "";
    if (flags.find("area_in2:") != std::string::npos || flags.find("cy_per_mile:") != std::string::npos)
      continue;
    const double area_m2 = t.number(r, "area_in2") * kIn * kIn;
    EXPECT_NEAR(area_m2 * kYd3PerMile / t.number(r, "cy_per_mile"), 1.0, 0.01) << "row " << r;
  }
  const DesignResult d = design_guideway(testing::table_4_3_problem());
  EXPECT_NEAR(d.concrete_per_length, d.area, 1e-12 * d.area);
}

// Table 4.4 f1: the report prints 4.6 Hz (two significant figures, +-1.1 %), but its own I and a
// (1.9e6 in^4, two figures: +-2.6 %, so +-1.3 % on f1 ~ sqrt(I); 2.49e3 in^2, +-0.2 %) give
// f1 = pi / (2 l^2) sqrt(E I / (rho a)) = 4.49 Hz. The engine's f1 is checked against that value,
// within the 1.5 % the printed I and a allow. (Against the printed 4.6 the engine is 2.6 % off:
// outside the printed precision; the report's f1 is inconsistent with its own I and a.)
TEST(DesignColumns, Table44FrequencyFollowsFromTheReportsOwnIAndArea) {
  const DesignProblem p = testing::table_4_3_problem();
  SectionProperties s;
  s.I = 1.9e6 * std::pow(kIn, 4);
  s.area = 2.49e3 * kIn * kIn;
  const double implied = std::numbers::pi / (2 * p.span_length * p.span_length) *
                         std::sqrt(p.E * s.I / (p.density * s.area));
  EXPECT_NEAR(implied, 4.49, 0.01);
  const DesignResult d = design_guideway(p);
  EXPECT_NEAR(d.f1 / implied, 1.0, 0.015);
}

}  // namespace
}  // namespace guideway
