// Design tables in the layout of the seed report's Tables 5.2-5.9, from a result cube: one block of
// rows per value of the row parameter (k by default: single span, 2-span, 3-span), one line per
// quantity (EI, a, h, f1, y_m/l_s, stress, concrete per length), one column per combination of the
// column parameters (f_v x span length by default). Every other dimension of the cube (the vehicle
// zip, say) gives one table per value, titled with its coordinates.
// US units follow the report (lb in^2, in^2, ft, Hz, 1/N, psi, cubic yards per mile); SI units are
// N m^2, m^2, m, Hz, 1/N, MPa, m^3 per km.
// A response cube with a comfort check (job key comfort) gives instead one line per case (speed
// by speed): the limiting harmonic, its rms acceleration and permissible level in g, their ratio
// and the verdict. --format tidy|long prints one row per case with bare names (docs/tables.md).
#pragma once

#include <string>
#include <vector>

#include "guideway/cube.h"

namespace guideway {

struct TableOptions {
  std::vector<std::string> values;  // output names; empty = the design set present in the cube
  std::string rows = "k";           // a dimension or zip-member name
  std::vector<std::string> cols = {"fv", "span_length"};
  std::string format = "md";        // md | csv | tidy (one row per case, units row) | long
                                    // (one row per case and quantity, unit column)
  std::string units = "us";         // us | si
};

// Renders the tables; throws UsageError naming an unknown value, row or column parameter.
std::string render_tables(const Cube& cube, const TableOptions& options);

}  // namespace guideway
