// `guideway table CUBE.h5 [--values a,b] [--rows p] [--cols p,q] [--format md|csv|tidy|long] [--units us|si]`
#include <iostream>
#include <memory>

#include "commands.h"
#include "guideway/cube.h"
#include "guideway/errors.h"
#include "guideway/table.h"

namespace guideway::cli {

CLI::App* add_table_command(CLI::App& app, Action& action) {
  auto cube_path = std::make_shared<std::string>();
  auto opts = std::make_shared<TableOptions>();
  auto* sub = app.add_subcommand(
      "table",
      "Print design tables from a result cube, in the layout of the report's Tables 5.2-5.9.\n"
      "Rows: one block per value of --rows (default k: single span, 2-span, ...), one line per\n"
      "quantity; columns: every combination of --cols (default fv,span_length); every other\n"
      "dimension (the vehicle, say) gives one table per value. A response cube with a comfort\n"
      "check (job key comfort) prints one line per case: rms and limit in g, ratio, verdict.\n\n"
      "Examples:\n"
      "  guideway table results/tables-5-2-to-5-4.h5\n"
      "  guideway table results/tables-5-2-to-5-4.h5 --values EI,height --units si --format csv\n"
      "  guideway table results/tables-5-2-to-5-4.h5 --format tidy");
  sub->add_option("cube", *cube_path, "result cube written by `guideway run`")->required();
  sub->add_option("--values", opts->values,
                  "outputs to show, comma separated (default EI,area,height,f1,deflection_ratio,"
                  "stress,concrete_per_length)")
      ->delimiter(',');
  sub->add_option("--rows", opts->rows, "row parameter (a dimension or zip member; default k)");
  sub->add_option("--cols", opts->cols, "column parameters, comma separated (default fv,span_length)")
      ->delimiter(',');
  sub->add_option("--format", opts->format,
                  "md (Markdown, default), csv (the table as printed), tidy (one row per case, "
                  "bare names, a units row) or long (one row per case and quantity, a unit column)")
      ->check(CLI::IsMember({"md", "csv", "tidy", "long"}));
  sub->add_option("--units", opts->units, "us (the report's units, default) or si")
      ->check(CLI::IsMember({"us", "si"}));
  action = [cube_path, opts, sub] {
    const Cube cube = read_cube(*cube_path);
    TableOptions o = *opts;
    // Defaults that the cube does not sweep (a design study at one k, say) give way to its own
    // dimensions, so `guideway table CUBE` prints something; an explicit --rows/--cols is kept
    // and a wrong one is still an error naming it.
    const auto dim_of = [&cube](const std::string& name) -> long {
      for (std::size_t d = 0; d < cube.dims.size(); ++d)
        for (std::size_t c = 0; c < cube.dims[d].coords.size(); ++c)
          if (cube.dims[d].coords[c].name == name || (cube.dims[d].name == name && c == 0))
            return static_cast<long>(d);
      return -1;
    };
    // An explicit --rows or --cols must name a dimension, once, whatever the layout (the comfort
    // and train tables have no row parameter and ignored a wrong one; hostile-input review).
    const auto known = [&cube] {
      std::string k;
      for (const auto& d : cube.dims)
        for (const auto& c : d.coords) k += (k.empty() ? "" : ", ") + c.name;
      return k.empty() ? std::string("none") : k;
    };
    if (sub->count("--rows") > 0 && dim_of(o.rows) < 0)
      throw UsageError("--rows '" + o.rows + "' is not a dimension of the cube (it has: " + known() + ")");
    if (sub->count("--cols") > 0) {
      for (std::size_t i = 0; i < o.cols.size(); ++i) {
        if (dim_of(o.cols[i]) < 0)
          throw UsageError("--cols '" + o.cols[i] + "' is not a dimension of the cube (it has: " +
                           known() + ")");
        for (std::size_t j = 0; j < i; ++j)
          if (o.cols[j] == o.cols[i]) throw UsageError("--cols '" + o.cols[i] + "' is given twice");
      }
    }
    if (sub->count("--cols") == 0) {
      std::vector<std::string> kept;
      for (const std::string& c : o.cols)
        if (dim_of(c) >= 0) kept.push_back(c);
      o.cols = kept;
    }
    if (sub->count("--rows") == 0 && dim_of(o.rows) < 0 && !cube.dims.empty()) {
      std::string row;
      for (const auto& dim : cube.dims) {
        bool in_cols = false;
        for (const std::string& c : o.cols) in_cols = in_cols || dim_of(c) == dim_of(dim.coords.at(0).name);
        if (!in_cols) {
          row = dim.coords.at(0).name;
          break;
        }
      }
      if (row.empty() && sub->count("--cols") == 0) {  // every dimension is a default column
        row = o.cols.front();
        o.cols.erase(o.cols.begin());
      }
      if (!row.empty()) o.rows = row;
    }
    std::cout << render_tables(cube, o);
    return kExitOk;
  };
  return sub;
}

}  // namespace guideway::cli
