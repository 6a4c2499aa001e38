// The design procedure (seed Chapter 4, Table 4.2) against the report's design example
// (Tables 4.3/4.4) and its own invariants.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "csv.h"
#include "design_fixtures.h"
#include "guideway/design_case.h"
#include "guideway/job.h"
#include "guideway/study.h"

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

// Seed Table 4.4: I, a, h, f1 within 3 %; y_m and stress within 10 % (the report's stress
// convention, stress_from: deflection; docs/design.md).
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
  EXPECT_NEAR(d.stress_deflection / kPsi / report("stress"), 1.0, 0.10);
  std::printf("Table 4.4 stress: moment %.4g psi, midspan_moment %.4g, deflection %.4g (report %.4g)\n",
              d.stress_moment / kPsi, d.stress_midspan_moment / kPsi, d.stress_deflection / kPsi,
              report("stress"));
  EXPECT_DOUBLE_EQ(d.stress, d.stress_moment);  // the default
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
  // stress_from (issue 10): the report's stress columns follow sigma = pi^2 E c y_m / l_s^2.
  std::vector<double> dev_deflection, dev_report_columns;
  std::vector<std::string> stress_lines;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const auto& row = t.rows[r];
    DesignProblem p = testing::report_table_row_problem(t, r);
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
    const double report_stress = t.number(r, "stress_psi");
    if (flags.find("stress_psi:") == std::string::npos) {
      dev_deflection.push_back(std::abs(d.stress_deflection / kPsi / report_stress - 1));
      // The same relation on the report's own columns (its h and y_m = l_s / N), E = 5e6 psi.
      const double h = t.number(r, "height_ft") * kFt, l = t.number(r, "span_ft") * kFt;
      const double ym = l / t.number(r, "ls_over_ym");
      const double sigma = std::numbers::pi * std::numbers::pi * p.E * (h / 2) * ym / (l * l);
      dev_report_columns.push_back(std::abs(sigma / kPsi / report_stress - 1));
    }
    char line[200];
    std::snprintf(line, sizeof line, "%-5s %6s %2s %2s %5s | %7.0f %7.0f %7.0f | %6.3f %6.3f %6.3f",
                  row.at("table").c_str(), row.at("weight_lb").c_str(), row.at("k").c_str(),
                  row.at("fv_hz").c_str(), row.at("span_ft").c_str(), report_stress,
                  d.stress_deflection / kPsi, d.stress_moment / kPsi,
                  d.stress_deflection / kPsi / report_stress, d.stress_moment / kPsi / report_stress,
                  d.stress_moment / d.stress_deflection);
    stress_lines.emplace_back(line);
  }
  std::printf("\nStress (psi): report, stress_from deflection, moment (default) | ratios to the "
              "report, moment / deflection\n");
  for (const auto& l : stress_lines) std::printf("%s\n", l.c_str());
  auto stats = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const double within5 = static_cast<double>(std::count_if(v.begin(), v.end(), [](double x) { return x <= 0.05; })) / static_cast<double>(v.size());
    return std::pair<double, double>{v[v.size() / 2], within5};
  };
  const auto [med_cols, w5_cols] = stats(dev_report_columns);
  const auto [med_ours, w5_ours] = stats(dev_deflection);
  std::printf("sigma = pi^2 E (h/2) y_m / l_s^2 on the report's own h, y_m: median |r-1| %.4f, "
              "within 5 %% %.1f %%\n", med_cols, 100 * w5_cols);
  std::printf("stress_from deflection on our designs: median |r-1| %.4f, within 5 %% %.1f %% "
              "(n = %zu)\n", med_ours, 100 * w5_ours, dev_deflection.size());
  // Issue 10: the report's stress columns follow the half-sine relation (median <= 2 %, >= 90 %
  // within 5 %). On our own designs the relation inherits the design's differences in h and y_m
  // (ls_over_ym above: median ~3 %), so there the bound is the deflection column's: median 4 %.
  // Those differences are the report's design procedure, which evaluates comfort and Y_m at the
  // Vc values of its Appendix F rather than at the fixed point: design_vc: appendix-f runs it
  // (Tables52to54ReportProcedureOnAppendixFGrid; docs/design.md, "How the report's stress columns
  // relate to ours").
  EXPECT_LE(med_cols, 0.02);
  EXPECT_GE(w5_cols, 0.90);
  EXPECT_LE(med_ours, 0.04);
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

// The report's own procedure: design_vc: appendix-f (design.h, DesignVc::AppendixF; docs/design.md,
// "How the report's stress columns relate to ours"). Seed Chapter 4 designs by hand on the Vc
// values its Appendix F tabulates (footnote to Step 2: "Data in Appendix F is tabulated for Vc =
// 0.33, 0.5, 0.66, and 0.83 and 1.0"): Step 2 starts "for 150 mph systems" at Vc = 0.66, Step 7
// moves to the tabulated Vc nearest to the resulting one ("quite close to a crossing frequency of
// 0.5 for which data exists in Appendix F. Thus, a second design iteration using Vc = 0.5 should
// be performed"), and the design is the iteration whose Vc it keeps: EI = 9.52e12 lb in^2 at
// Vc = 0.5 (Vc_next 0.489), two iterations. Within 2 % (the EI of the first iteration's test).
TEST(Design, Table44ByTheReportsProcedure) {
  DesignProblem p = testing::table_4_3_problem();
  p.design_vc = DesignVc::AppendixF;
  const DesignResult d = design_guideway(p);
  ASSERT_TRUE(d.ok) << d.error;
  std::printf("Table 4.4 by appendix-f: EI %.4g lb in^2 (report %.4g) at Vc %.3f, own Vc %.3f, "
              "%d iterations, comfort ratio at its own Vc %.3f\n", d.EI / kLbIn2,
              report("EI_second_iteration"), d.Vc, d.steps.back().Vc_next, d.iterations,
              d.comfort_ratio);
  EXPECT_TRUE(d.converged);
  EXPECT_EQ(d.iterations, 2);
  EXPECT_EQ(d.Vc, 0.5);
  EXPECT_NEAR(d.EI / kLbIn2 / report("EI_second_iteration"), 1.0, 0.02);
  EXPECT_NEAR(d.steps.back().Vc_next / report("Vc_second_iteration"), 1.0, 0.03);
  // The design's y_m and stress belong to the tabulated Vc (Step 8), its f1 to its section.
  EXPECT_NEAR(d.f1, p.speed / (p.span_length * d.steps.back().Vc_next), 1e-9 * d.f1);
}

// The rule of design_vc: appendix-f on every design of Tables 5.2-5.4: each step's Vc is
// tabulated; a settled design's Vc is the tabulated value nearest its Vc_next; a cycle's design is
// the exact fixed point between the two tabulated Vc of the cycle that bracket it (design.h).
TEST(Design, AppendixFProcedureRule) {
  const auto t = testing::read_csv(testing::data_path("report_tables_5_2_to_5_4.csv"));
  const std::vector<double> grid(std::begin(kAppendixFVc), std::end(kAppendixFVc));
  auto nearest = [&grid](double x) {
    return *std::min_element(grid.begin(), grid.end(), [x](double a, double b) {
      return std::abs(a - x) < std::abs(b - x);
    });
  };
  int cycles = 0;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    DesignProblem p = testing::report_table_row_problem(t, r);
    p.design_vc = DesignVc::AppendixF;
    const DesignResult d = design_guideway(p);
    ASSERT_TRUE(d.ok) << "row " << r << ": " << d.error;
    ASSERT_FALSE(d.steps.empty());
    EXPECT_TRUE(d.converged) << "row " << r;
    // The tabulated steps: 2/3 first, then the tabulated Vc nearest the last Vc_next until that
    // one is a Vc used before.
    std::vector<double> used = {2.0 / 3};
    EXPECT_EQ(d.steps.front().Vc, used[0]);
    std::size_t n = 1;
    for (; n < d.steps.size(); ++n) {
      const double next = nearest(d.steps[n - 1].Vc_next);
      if (std::find(used.begin(), used.end(), next) != used.end()) break;
      EXPECT_EQ(d.steps[n].Vc, next) << "row " << r << ", step " << n;
      used.push_back(next);
    }
    ASSERT_LE(n, grid.size());
    const double next = nearest(d.steps[n - 1].Vc_next);
    if (!d.vc_cycle) {
      EXPECT_EQ(n, d.steps.size()) << "row " << r;
      EXPECT_EQ(next, d.steps[n - 1].Vc) << "row " << r;
      EXPECT_EQ(d.Vc, d.steps.back().Vc);
      EXPECT_EQ(d.EI, p.E * d.steps.back().section.I);
      continue;
    }
    // A cycle: the repeated Vc is not the last one; Brent's method then runs between the highest
    // tabulated Vc of the cycle that moves up and the lowest one above it that moves down.
    ++cycles;
    const auto first = std::find(used.begin(), used.end(), next);
    ASSERT_NE(first, used.end()) << "row " << r << ": not a cycle";
    ASSERT_NE(next, d.steps[n - 1].Vc) << "row " << r << ": settled, not a cycle";
    double a = -1, b = 1e9;
    for (std::size_t i = static_cast<std::size_t>(first - used.begin()); i < n; ++i)
      if (d.steps[i].Vc < d.steps[i].Vc_next) a = std::max(a, d.steps[i].Vc);
    for (std::size_t i = static_cast<std::size_t>(first - used.begin()); i < n; ++i)
      if (d.steps[i].Vc > d.steps[i].Vc_next && d.steps[i].Vc > a) b = std::min(b, d.steps[i].Vc);
    ASSERT_LT(a, b) << "row " << r;
    EXPECT_GT(d.Vc, a) << "row " << r;
    EXPECT_LT(d.Vc, b) << "row " << r;
    // The exact fixed point: Vc = v / (l_s f1) to Brent's tolerance (1e-12 relative; 1e-9 here),
    // and, where design_vc: exact finds the same root, the same design.
    EXPECT_NEAR(d.Vc, p.speed / (p.span_length * d.f1), 1e-9 * d.Vc) << "row " << r;
    DesignProblem pe = p;
    pe.design_vc = DesignVc::Exact;
    const DesignResult e = design_guideway(pe);
    if (e.ok && std::abs(e.Vc - d.Vc) < 1e-9 * d.Vc) {
      EXPECT_NEAR(d.EI, e.EI, 1e-8 * e.EI) << "row " << r;
    }
  }
  std::printf("appendix-f: %d of %zu designs cycle between tabulated Vc\n", cycles, t.rows.size());
}

// Issue 10's must-show through the user's path: sweeps/report-tables-5-2-to-5-4-appendix-f.yaml
// (design_vc: appendix-f, stress_from: deflection) against seed Tables 5.2-5.4, every case run as
// `guideway run` runs it. Issue 10 bounds the stress column: median |r-1| <= 2 %, >= 90 % within
// 5 %. The report prints EI with 2-3 significant figures (a rounding of up to 2 %, half that at
// the median) and h, y_m with 2-4: each to a median 1.5 %. Flagged entries (OCR typos the
// report's own columns contradict) are left out.
TEST(Design, Tables52to54ReportProcedureOnAppendixFGrid) {
  const auto t = testing::read_csv(testing::data_path("report_tables_5_2_to_5_4.csv"));
  ASSERT_EQ(t.rows.size(), 54u);
  const Job job = load_job(std::string(GUIDEWAY_SOURCE_DIR) +
                           "/sweeps/report-tables-5-2-to-5-4-appendix-f.yaml");
  ASSERT_EQ(job.case_count(), 54u);
  const std::vector<std::string> cols = {"EI_lb_in2", "height_ft", "ls_over_ym", "stress_psi"};
  std::vector<std::vector<double>> dev(cols.size()), dev_settled(cols.size());
  int cycles = 0;
  std::vector<bool> row_seen(t.rows.size(), false);
  std::printf("\nTables 5.2-5.4 by design_vc: appendix-f, stress_from: deflection: ours / report\n");
  std::printf("table  W lb   k fv  span |  Vc    it |   EI      h   y_m  stress | comfort ratio\n");
  for (std::size_t i = 0; i < job.case_count(); ++i) {
    const CaseSpec spec = job.case_spec(i);
    auto param = [&spec](const char* key) { return std::get<double>(spec.params.at(key)); };
    std::size_t r = 0;
    for (; r < t.rows.size(); ++r)
      if (std::abs(t.number(r, "weight_lb") * kLbf / param("weight") - 1) < 1e-9 &&
          std::stoi(t.rows[r].at("k")) == static_cast<int>(param("k")) &&
          t.number(r, "fv_hz") == param("fv") &&
          std::abs(t.number(r, "span_ft") * kFt / param("span_length") - 1) < 1e-9)
        break;
    ASSERT_LT(r, t.rows.size()) << "case " << i << " is no row of the tables";
    ASSERT_FALSE(row_seen[r]);
    row_seen[r] = true;
    const auto& row = t.rows[r];
    const CaseResult c = run_case(spec);
    ASSERT_EQ(c.status, CaseStatus::Done) << "row " << r << ": " << c.error;
    auto out = [&c](const char* name) { return c.outputs.at(name).at(0); };
    ASSERT_EQ(out("converged"), 1) << "row " << r;
    const bool settled = out("vc_cycle") == 0;
    const std::vector<double> mine = {out("EI") / kLbIn2, out("height") / kFt,
                                      1 / out("deflection_ratio"), out("stress") / kPsi};
    const auto it = row.find("flags");
    const std::string flags = it == row.end() ? "" : it->second;
    cycles += !settled;
    std::printf("%-5s %6s %2s %2s %5s | %.3f%s %d |", row.at("table").c_str(),
                row.at("weight_lb").c_str(), row.at("k").c_str(), row.at("fv_hz").c_str(),
                row.at("span_ft").c_str(), out("Vc"), settled ? "      " : " cycle",
                static_cast<int>(out("iterations")));
    for (std::size_t col = 0; col < cols.size(); ++col) {
      // ls_over_ym is l_s / y_m: the ratio of y_m is its inverse.
      double ratio = mine[col] / t.number(r, cols[col]);
      if (cols[col] == "ls_over_ym") ratio = 1 / ratio;
      const bool is_flagged = flags.find(cols[col] + ":") != std::string::npos;
      std::printf(" %6.3f%s", ratio, is_flagged ? "*" : " ");
      if (is_flagged) continue;
      dev[col].push_back(std::abs(ratio - 1));
      if (settled) dev_settled[col].push_back(std::abs(ratio - 1));
    }
    std::printf("| %.3f\n", out("comfort_ratio"));
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  auto within5 = [](const std::vector<double>& v) {
    return static_cast<double>(std::count_if(v.begin(), v.end(), [](double x) { return x <= 0.05; })) /
           static_cast<double>(v.size());
  };
  std::printf("%d of 54 designs cycle between tabulated Vc (the exact fixed point between them, vc_cycle 1)\n",
              cycles);
  for (std::size_t col = 0; col < cols.size(); ++col)
    std::printf("%-11s all: median |r-1| %.4f, within 5 %% %.0f %% (n = %zu); settled: "
                "median %.4f, within 5 %% %.0f %% (n = %zu)\n", cols[col].c_str(), median(dev[col]),
                100 * within5(dev[col]), dev[col].size(), median(dev_settled[col]),
                100 * within5(dev_settled[col]), dev_settled[col].size());
  // Seed 4.2: "For design cases in which Vc < 0.66 convergence is usually very rapid": the
  // procedure settles for most designs (at least 80 %), so the settled bounds speak for the tables.
  EXPECT_GE(dev_settled[3].size(), 0.8 * static_cast<double>(dev[3].size()));
  const std::size_t stress = 3;
  EXPECT_LE(median(dev[stress]), 0.02);
  EXPECT_GE(within5(dev[stress]), 0.90);
  EXPECT_LE(median(dev_settled[stress]), 0.02);
  EXPECT_GE(within5(dev_settled[stress]), 0.90);
  for (std::size_t col = 0; col < stress; ++col) EXPECT_LE(median(dev[col]), 0.015) << cols[col];
}

// Seed Fig. 4.4 and the text after it: on the Table 4.4 guideway, at 135, 120, 105 and 90 mph
// the accelerations stay below the specification (worst ratio < 1), and the design speed
// itself checks to the design's comfort ratio (1).
TEST(Design, LowerSpeedCheck) {
  DesignProblem p = testing::table_4_3_problem();
  p.check_speeds = {135 * testing::kMph, 120 * testing::kMph, 105 * testing::kMph, 90 * testing::kMph};
  const DesignResult d = design_guideway(p);
  ASSERT_TRUE(d.ok) << d.error;
  ASSERT_EQ(d.check_ratio.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i)
    std::printf("check %.0f mph: comfort ratio %.3f\n", p.check_speeds[i] / testing::kMph, d.check_ratio[i]);
  EXPECT_LT(d.worst_check_ratio, 1.0);
  EXPECT_GE(d.worst_check_speed, 90 * testing::kMph);
  EXPECT_EQ(d.check_accel_rms_front.size(), 6u);
  p.check_speeds = {p.speed};
  const DesignResult same = design_guideway(p);
  EXPECT_NEAR(same.worst_check_ratio, same.comfort_ratio, 1e-9);
}

// Camber band (seed Table 5.8): rms accelerations are |linear in camber|, hence convex, so a
// design meeting comfort at both ends of [camber_min, camber_max] meets it inside. Checked on
// the designed section at 9 cambers across the band; a band of one value is that camber.
TEST(Design, CamberBandHoldsInside) {
  DesignProblem p = testing::table_4_3_problem();
  p.k = 1;
  p.camber_min = 0.3;
  p.camber_max = 0.9;
  p.camber = 0.6;
  const DesignResult d = design_guideway(p);
  ASSERT_TRUE(d.ok) << d.error;
  EXPECT_NEAR(std::max(d.camber_min_ratio, d.camber_max_ratio), 1.0, 1e-9);
  EXPECT_NEAR(d.comfort_ratio, 1.0, 1e-9);
  const BeamModes modes(1, 1);
  const double accel_unit = std::pow(2 * std::numbers::pi * p.fv, 2) * d.y_star;
  for (int j = 0; j <= 8; ++j) {
    PartialProblem pp;
    pp.k = 1;
    pp.Vc = d.Vc;
    pp.La = p.attachment_length / p.span_length;
    pp.Lp = p.pad_length / p.span_length;
    pp.camber = 0.3 + 0.6 * j / 8.0;
    pp.vehicle = p.vehicle;
    pp.Omega = d.f1 / p.fv;
    const PartialResult r = solve_partial(modes, pp);
    for (std::size_t i = 0; i < r.rms_front.size(); ++i) {
      const double allowed = p.comfort.permissible_rms(r.freq_ratio[i] * p.fv);
      EXPECT_LE(std::max(r.rms_front[i], r.rms_rear[i]) * accel_unit / allowed, 1.0 + 1e-9);
    }
  }
  DesignProblem point = p;
  point.camber_min = point.camber_max = 0.6;
  DesignProblem nominal = p;
  nominal.camber_min.reset();
  nominal.camber_max.reset();
  EXPECT_NEAR(design_guideway(point).EI / design_guideway(nominal).EI, 1.0, 1e-9);
  // The band costs material relative to its nominal camber alone.
  EXPECT_GE(d.area, design_guideway(nominal).area * (1 - 1e-9));
}

// Seed section 5.2: for 80,000 lb, 2 Hz, 100 ft single span at 150 mph, doubling the
// permissible acceleration (0.045 -> 0.09 g) reduces span material by 15 %. comfort_scale 2.
TEST(Design, ComfortScaleReducesMaterialAsInTheReport) {
  DesignProblem p = testing::table_4_3_problem();
  p.k = 1;
  const DesignResult base = design_guideway(p);
  p.comfort.scale = 2.0;
  const DesignResult relaxed = design_guideway(p);
  ASSERT_TRUE(base.ok && relaxed.ok);
  const double reduction = 1 - relaxed.area / base.area;
  std::printf("material reduction for comfort_scale 2: %.1f %% (report 15 %%)\n", 100 * reduction);
  EXPECT_NEAR(reduction, 0.15, 0.04);
}

// A peak criterion alone (comfort none, peak_limit): the design's time-domain peak body
// acceleration equals the limit, limited by the peak (harmonic 0).
TEST(Design, PeakCriterion) {
  DesignProblem p = testing::table_4_3_problem();
  p.comfort = comfort_from_text("none");
  p.peak_limit = 0.5;  // m/s^2
  const DesignResult d = design_guideway(p);
  ASSERT_TRUE(d.ok) << d.error;
  EXPECT_EQ(d.limiting_harmonic, 0);
  EXPECT_TRUE(std::isnan(d.limiting_frequency));
  EXPECT_NEAR(d.peak_accel / 0.5, 1.0, 1e-9);
  // A generous peak limit leaves the rms design unchanged.
  DesignProblem both = testing::table_4_3_problem();
  both.peak_limit = 50.0;
  EXPECT_NEAR(design_guideway(both).EI / design_guideway(testing::table_4_3_problem()).EI, 1.0, 1e-12);
  DesignProblem neither = p;
  neither.peak_limit = 0;
  EXPECT_THROW(design_guideway(neither), std::invalid_argument);
}

// Unreachable designs are failed results with the reason, not exceptions.
TEST(Design, UnreachableDesignsFailWithAReason) {
  DesignProblem deep = testing::table_4_3_problem();
  deep.section = SectionFamily::twin_i_beam(1.0);  // at most 1 m deep; the design needs 1.9 m
  const DesignResult d = design_guideway(deep);
  EXPECT_FALSE(d.ok);
  EXPECT_NE(d.error.find("section too deep"), std::string::npos) << d.error;
  DesignProblem narrow = testing::table_4_3_problem();
  narrow.vc_initial = 0.05;
  narrow.vc_min = 0.04;
  narrow.vc_max = 0.1;  // the fixed point (0.49) lies outside
  const DesignResult n = design_guideway(narrow);
  EXPECT_FALSE(n.ok);
  EXPECT_NE(n.error.find("no fixed point of the crossing frequency ratio Vc in [0.04, 0.1]"),
            std::string::npos)
      << n.error;
}

// Root-finding is robust to the starting point and converges in a handful of solves.
TEST(Design, StartingPointDoesNotMatter) {
  const DesignResult ref = design_guideway(testing::table_4_3_problem());
  for (double start : {0.1, 0.66, 2.0, 4.5}) {
    DesignProblem p = testing::table_4_3_problem();
    p.vc_initial = start;
    const DesignResult d = design_guideway(p);
    ASSERT_TRUE(d.ok) << start << ": " << d.error;
    EXPECT_NEAR(d.Vc / ref.Vc, 1.0, 1e-9) << start;
    EXPECT_LE(d.iterations, 20) << start;
  }
}

// Units (contract: SI canonical): the same design entered through different conversion paths
// (lbf via kg*g0 or via 4.4482216152605 N, psi via lbf/in^2 or 6894.757293168361 Pa, weight
// density via g0 or 16.018463373960138 kg/m^3 per lb/ft^3) agrees to 1e-9 in every output.
TEST(Design, UnitPathsGiveTheSameDesign) {
  auto params = [](double lbf, double psi, double lb_ft3) {
    ParamSet ps;
    ps["speed"] = 150 * 0.44704;
    ps["weight"] = 80000 * lbf;
    ps["pad_length"] = 30 * 0.3048;
    ps["attachment_length"] = 50 * 0.3048;
    ps["fv"] = 2.0;
    ps["xi_v"] = 0.25;
    ps["K"] = 10.0;
    ps["Mu"] = 0.0;
    ps["Iv"] = 1.0;
    ps["span_length"] = 100 * 0.3048;
    ps["k"] = 3.0;
    ps["E"] = 5e6 * psi;
    ps["density"] = 150 * lb_ft3;
    ps["xi_m"] = 0.0;
    ps["section"] = std::string("twin_i_beam");
    ps["comfort"] = std::string("dot-tlv-1975");
    ps["check_speeds"] = std::string("[60.35, 53.6448]");
    return ps;
  };
  const CaseResult a = run_design_case(params(kLbf, kPsi, testing::kLbPerFt3), false);
  const CaseResult b = run_design_case(params(4.4482216152605, 6894.757293168361, 16.018463373960138), false);
  ASSERT_EQ(a.status, CaseStatus::Done) << a.error;
  ASSERT_EQ(b.status, CaseStatus::Done) << b.error;
  for (const auto& [name, values] : a.outputs) {
    if (name == "iterations") continue;
    const auto& other = b.outputs.at(name);
    ASSERT_EQ(values.size(), other.size()) << name;
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (std::isnan(values[i])) {
        EXPECT_TRUE(std::isnan(other[i])) << name;
      } else {
        EXPECT_NEAR(values[i], other[i], 1e-9 * std::max(1.0, std::abs(values[i]))) << name;
      }
    }
  }
  // Every contract output is present.
  for (const char* name : {"EI", "I", "area", "height", "f1", "Vc", "ym", "deflection_ratio",
                           "stress", "concrete_per_length", "limiting_frequency",
                           "limiting_harmonic", "comfort_ratio", "iterations", "converged"})
    EXPECT_EQ(a.outputs.count(name), 1u) << name;
}

// run_design_case never throws: bad parameters are failed cases naming the key.
TEST(Design, RunDesignCaseReportsBadParameters) {
  ParamSet ps;
  ps["speed"] = 67.0;
  const CaseResult r = run_design_case(ps, false);
  EXPECT_EQ(r.status, CaseStatus::Failed);
  EXPECT_NE(r.error.find("weight: required for a design study"), std::string::npos) << r.error;
  ParamSet bad_section;
  bad_section["section"] = std::string("triple_t");
  for (const char* key : {"speed", "weight", "pad_length", "attachment_length", "fv",
                          "span_length", "E", "density"})
    bad_section[key] = 1.0;
  const CaseResult s = run_design_case(bad_section, false);
  EXPECT_EQ(s.status, CaseStatus::Failed);
  EXPECT_NE(s.error.find("unknown family \"triple_t\""), std::string::npos) << s.error;
}

// Contract (units converted once at the boundary, SI canonical): the Table 4.3 design typed in
// US units and in SI units, through parse_parameter_value and complete_parameters, gives the
// same outputs to 1e-9.
TEST(Design, SameDesignInUsAndSiUnits) {
  auto completed = [](const std::map<std::string, std::string>& typed) {
    ParamSet ps;
    for (const auto& [key, text] : typed) ps[key] = parse_parameter_value(key, text);
    return complete_parameters("design", "partial", ps);
  };
  const ParamSet us = completed({{"weight", "80000 lb"}, {"speed", "150 mph"},
                                 {"pad_length", "30 ft"}, {"attachment_length", "50 ft"},
                                 {"fv", "2 Hz"}, {"span_length", "100 ft"}, {"k", "3"},
                                 {"E", "5e6 psi"}, {"density", "150 lb/ft^3"},
                                 {"check_speeds", "[135 mph, 90 mph]"}});
  const ParamSet si = completed({{"weight", "355.85772922084 kN"}, {"speed", "67.056 m/s"},
                                 {"pad_length", "9.144 m"}, {"attachment_length", "15.24 m"},
                                 {"fv", "2 Hz"}, {"span_length", "30.48 m"}, {"k", "3"},
                                 {"E", "34.473786465841805 GPa"},
                                 {"density", "2402.7695060940205 kg/m^3"},
                                 {"check_speeds", "[60.3504 m/s, 40.2336 m/s]"}});
  const CaseResult a = run_design_case(us, false);
  const CaseResult b = run_design_case(si, false);
  ASSERT_EQ(a.status, CaseStatus::Done) << a.error;
  ASSERT_EQ(b.status, CaseStatus::Done) << b.error;
  for (const char* name : {"EI", "I", "area", "height", "f1", "Vc", "ym", "deflection_ratio",
                           "stress", "concrete_per_length", "limiting_frequency", "comfort_ratio",
                           "worst_check_ratio", "worst_check_speed"}) {
    const double x = a.outputs.at(name).front(), y = b.outputs.at(name).front();
    EXPECT_NEAR(x / y, 1.0, 1e-9) << name;
  }
}

// The design_vc key (docs/job-files.md): no catalogue default, so a design without it completes
// and hashes as before the key existed; `exact` is the same design as no key, bit for bit;
// `appendix-f` changes the case id; a value outside the set is refused naming the key; a design
// whose own Vc lies beyond the Appendix F tables (1/3 to 1, half a step of 1/6 beyond) fails with
// the reason instead of a design read off the end table.
TEST(Design, DesignVcKey) {
  auto completed = [](std::map<std::string, std::string> typed) {
    typed.insert({{"weight", "80000 lb"}, {"speed", "150 mph"}, {"pad_length", "30 ft"},
                  {"attachment_length", "50 ft"}, {"fv", "2 Hz"}, {"span_length", "100 ft"},
                  {"k", "3"}});
    ParamSet ps;
    for (const auto& [key, text] : typed) ps[key] = parse_parameter_value(key, text);
    return complete_parameters("design", "partial", ps);
  };
  const ParamSet none = completed({}), exact = completed({{"design_vc", "exact"}}),
                 grid = completed({{"design_vc", "appendix-f"}});
  EXPECT_EQ(none.count("design_vc"), 0u);
  CaseSpec a, b;
  a.study = b.study = "design";
  a.params = none;
  b.params = grid;
  EXPECT_NE(case_id_of(a), case_id_of(b));
  const CaseResult rn = run_design_case(none, false), re = run_design_case(exact, false),
                   rg = run_design_case(grid, false);
  ASSERT_EQ(rn.status, CaseStatus::Done) << rn.error;
  ASSERT_EQ(rg.status, CaseStatus::Done) << rg.error;
  ASSERT_EQ(rn.outputs.size(), re.outputs.size());
  for (const auto& [name, v] : rn.outputs) {  // bit for bit (NaN included)
    const std::vector<double>& w = re.outputs.at(name);
    ASSERT_EQ(v.size(), w.size()) << name;
    EXPECT_EQ(std::memcmp(v.data(), w.data(), v.size() * sizeof(double)), 0) << name;
  }
  EXPECT_EQ(rg.outputs.at("Vc").front(), 0.5);  // Table 4.4's second iteration
  EXPECT_NE(rn.outputs.at("Vc").front(), 0.5);
  EXPECT_THROW(parse_parameter_value("design_vc", "appendix_f"), ParamError);
  // 450 mph over 50 ft spans, k = 1, f_v 1 Hz: the exact design's Vc is 1.38.
  const CaseResult far = run_design_case(
      completed({{"design_vc", "appendix-f"}, {"speed", "450 mph"}, {"span_length", "50 ft"},
                 {"k", "1"}, {"fv", "1 Hz"}}), false);
  EXPECT_EQ(far.status, CaseStatus::Failed);
  EXPECT_NE(far.error.find("outside the Appendix F tables"), std::string::npos) << far.error;
}

}  // namespace
}  // namespace guideway
