// Shared inputs of the design tests: the seed report's Table 4.3 example and the Table 5.1
// vehicles, converted to SI with exact unit factors (so the tests do not depend on units.cpp).
#pragma once

#include <cstddef>
#include <string>

#include "guideway/design_case.h"

namespace guideway::testing {

inline constexpr double kFt = 0.3048;                                  // m
inline constexpr double kIn = 0.0254;                                  // m
inline constexpr double kLbf = 0.45359237 * 9.80665;                   // N
inline constexpr double kMph = 0.44704;                                // m/s
inline constexpr double kPsi = kLbf / (kIn * kIn);                     // Pa
inline constexpr double kLbPerFt3 = 0.45359237 / (kFt * kFt * kFt);  // kg/m^3 (weight density / g0)

// Seed Table 4.3: 80,000 lb, 150 mph, pad 30 ft, attachment 50 ft, f_v 2 Hz, xi_v 0.25, K 10,
// M_u 0, I_v 1, 100 ft, k = 3, concrete E = 5e6 psi, 150 lb/ft^3, xi_m = 0, twin I-beam,
// comfort dot-tlv-1975.
inline DesignProblem table_4_3_problem() {
  DesignProblem p;
  p.speed = 150 * kMph;
  p.weight = 80000 * kLbf;
  p.pad_length = 30 * kFt;
  p.attachment_length = 50 * kFt;
  p.fv = 2.0;
  p.vehicle.xi_v = 0.25;
  p.vehicle.K = 10;
  p.vehicle.Mu = 0;
  p.vehicle.Iv = 1;
  p.span_length = 100 * kFt;
  p.k = 3;
  p.E = 5e6 * kPsi;
  p.density = 150 * kLbPerFt3;
  p.xi_m = 0;
  p.section = SectionFamily::twin_i_beam();
  p.comfort = comfort_from_text("dot-tlv-1975");
  return p;
}

// Row r of tests/data/report_tables_5_2_to_5_4.csv (a testing::read_csv table: weight_lb, pad_ft,
// attach_ft, k, fv_hz, span_ft) as the Table 4.3 problem with that row's inputs.
template <class Table>
DesignProblem report_table_row_problem(const Table& t, std::size_t r) {
  DesignProblem p = table_4_3_problem();
  p.weight = t.number(r, "weight_lb") * kLbf;
  p.pad_length = t.number(r, "pad_ft") * kFt;
  p.attachment_length = t.number(r, "attach_ft") * kFt;
  p.k = std::stoi(t.rows[r].at("k"));
  p.fv = t.number(r, "fv_hz");
  p.span_length = t.number(r, "span_ft") * kFt;
  return p;
}

}  // namespace guideway::testing
