// The design procedure (seed Chapter 4, Table 4.2) against the report's design example
// (Tables 4.3/4.4) and its own invariants.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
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
using testing::kPsi;

constexpr double kLbIn2 = kLbf * kIn * kIn;  // lb in^2 in N m^2

double report(const std::string& quantity) {
  const auto t = testing::read_csv(testing::data_path("report_table_4_4.csv"));
  for (std::size_t i = 0; i < t.rows.size(); ++i)
    if (t.rows[i].at("quantity") == quantity) return t.number(i, "value");
  throw std::runtime_error("no " + quantity + " in report_table_4_4.csv");
}

// Seed Step 2-5: the first iteration at Vc = 0.66 gives EI = 9.66e12 lb in^2 (within 2 %),
// limited by harmonic 3 at 2.2 Hz (the single-span crossing frequency), rear Y_2r = 0.387.
TEST(Design, Table44FirstIteration) {
  const DesignProblem p = testing::table_4_3_problem();
  const BeamModes modes(3, 3);
  const DesignStep st = design_step(modes, p, 0.66);
  std::printf("first iteration: EI %.4g lb in^2 (report %.4g), harmonic %d at %.3f Hz, Y %.4f\n",
              st.EI_required / kLbIn2, report("EI_first_iteration"), st.limiting_harmonic,
              st.limiting_frequency, st.limiting_accel);
  EXPECT_NEAR(st.EI_required / kLbIn2 / report("EI_first_iteration"), 1.0, 0.02);
  EXPECT_EQ(st.limiting_harmonic, 3);
  EXPECT_NEAR(st.limiting_frequency, report("limiting_frequency"), 1e-9);
  EXPECT_NEAR(st.limiting_accel / report("limiting_accel_rear"), 1.0, 0.03);
}

// Seed Table 4.4: I, a, h, f1 within 3 %; y_m and stress within 10 %.
TEST(Design, Table44Converged) {
  const DesignResult d = design_guideway(testing::table_4_3_problem());
  ASSERT_TRUE(d.ok) << d.error;
  EXPECT_TRUE(d.converged);
  std::printf("Table 4.4: I %.4g in^4 (%.4g), a %.4g in^2 (%.4g), h %.4g ft (%.4g), f1 %.4g Hz "
              "(%.4g), ym %.4g in (%.4g), stress %.4g psi (%.4g), Vc %.4f, %d evaluations\n",
              d.I / std::pow(kIn, 4), report("I"), d.area / (kIn * kIn), report("area"),
              d.height / kFt, report("height"), d.f1, report("f1"), d.ym / kIn, report("ym"),
              d.stress / kPsi, report("stress"), d.Vc, d.iterations);
  EXPECT_NEAR(d.I / std::pow(kIn, 4) / report("I"), 1.0, 0.03);
  EXPECT_NEAR(d.area / (kIn * kIn) / report("area"), 1.0, 0.03);
  EXPECT_NEAR(d.height / kFt / report("height"), 1.0, 0.03);
  EXPECT_NEAR(d.f1 / report("f1"), 1.0, 0.03);
  EXPECT_NEAR(d.ym / kIn / report("ym"), 1.0, 0.10);
  EXPECT_NEAR(d.stress / kPsi / report("stress"), 1.0, 0.10);
  // Step 7: the fixed point lies near Vc = 0.489.
  EXPECT_NEAR(d.Vc / report("Vc_second_iteration"), 1.0, 0.03);
  // At the fixed point the design just meets comfort (by construction, to the root tolerance).
  EXPECT_NEAR(d.comfort_ratio, 1.0, 1e-9);
  EXPECT_EQ(d.limiting_harmonic, 3);
}

// Seed Tables 5.2-5.4 (150 mph, 54 designs), transcribed in tests/data: EI within 3 % at the
// median and within 10 % for >= 90 % of the designs; height within 10 % for >= 95 %. Entries
// flagged in the data file (OCR typos the report's own columns contradict) are compared and
// printed but left out of that column's statistics. Prints the whole table of ratios.
TEST(Design, Tables52to54) {
  const auto t = testing::read_csv(testing::data_path("report_tables_5_2_to_5_4.csv"));
  ASSERT_EQ(t.rows.size(), 54u);
  const std::vector<std::string> cols = {"EI_lb_in2", "area_in2", "height_ft", "f1_hz",
                                         "ls_over_ym", "stress_psi", "cy_per_mile"};
  std::vector<std::vector<double>> dev(cols.size());  // |ratio - 1| of unflagged entries
  std::printf("\nTables 5.2-5.4: engine / report (* = flagged in the data file)\n");
  std::printf("table  W lb   k fv  span |    EI      a      h     f1   ym/ls  stress  yd3/mi | Vc    it\n");
  int flagged = 0;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const auto& row = t.rows[r];
    DesignProblem p = testing::table_4_3_problem();
    p.weight = t.number(r, "weight_lb") * kLbf;
    p.pad_length = t.number(r, "pad_ft") * kFt;
    p.attachment_length = t.number(r, "attach_ft") * kFt;
    p.k = std::stoi(row.at("k"));
    p.fv = t.number(r, "fv_hz");
    p.span_length = t.number(r, "span_ft") * kFt;
    const DesignResult d = design_guideway(p);
    ASSERT_TRUE(d.ok) << "row " << r << ": " << d.error;
    const double cy = d.concrete_per_length * 1609.344 / 0.764554857984;
    const std::vector<double> mine = {d.EI / kLbIn2, d.area / (kIn * kIn), d.height / kFt, d.f1,
                                      1.0 / d.deflection_ratio, d.stress / kPsi, cy};
    const auto it = row.find("flags");
    const std::string flags = it == row.end() ? "" : it->second;
    std::printf("%-5s %6s %2s %2s %5s |", row.at("table").c_str(), row.at("weight_lb").c_str(),
                row.at("k").c_str(), row.at("fv_hz").c_str(), row.at("span_ft").c_str());
    for (std::size_t c = 0; c < cols.size(); ++c) {
      const double ratio = mine[c] / t.number(r, cols[c]);
      const bool is_flagged = flags.find(cols[c] + ":") != std::string::npos;
      std::printf(" %6.3f%s", ratio, is_flagged ? "*" : " ");
      if (is_flagged) ++flagged;
      else dev[c].push_back(std::abs(ratio - 1));
    }
    std::printf("| %.3f %d\n", d.Vc, d.iterations);
    EXPECT_TRUE(d.converged);
  }
  std::printf("column        median |r-1|  within 10 %%  within 3 %%  (n)\n");
  std::vector<double> median(cols.size()), within10(cols.size());
  for (std::size_t c = 0; c < cols.size(); ++c) {
    auto v = dev[c];
    std::sort(v.begin(), v.end());
    median[c] = v[v.size() / 2];
    within10[c] = static_cast<double>(std::count_if(v.begin(), v.end(), [](double x) { return x <= 0.10; })) / static_cast<double>(v.size());
    const double within3 = static_cast<double>(std::count_if(v.begin(), v.end(), [](double x) { return x <= 0.03; })) / static_cast<double>(v.size());
    std::printf("%-13s %8.4f     %6.1f %%    %6.1f %%   (%zu)\n", cols[c].c_str(), median[c],
                100 * within10[c], 100 * within3, v.size());
  }
  std::printf("%d flagged entries left out of the statistics\n", flagged);
  EXPECT_LE(median[0], 0.03);      // EI
  EXPECT_GE(within10[0], 0.90);    // EI
  EXPECT_GE(within10[2], 0.95);    // height
}

}  // namespace
}  // namespace guideway
