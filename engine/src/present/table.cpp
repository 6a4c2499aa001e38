// Design tables from a result cube (table.h).
#include "guideway/table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>

#include "guideway/errors.h"
#include "guideway/train_input.h"
#include "guideway/units.h"

namespace guideway {
namespace {

constexpr double kCubicYard = 0.764554857984;  // m^3
constexpr double kMile = 1609.344;             // m

// How one quantity is labelled, converted and printed.
struct Display {
  std::string label_us, label_si;
  double (*us)(double);
  double (*si)(double);
  enum Style { Sci, Fixed0, Fixed1, Fixed2, Fixed3, Reciprocal, General } style;
};

const std::map<std::string, Display>& displays() {
  static const std::map<std::string, Display> d = {
      {"EI", {"EI (lb in^2)", "EI (N m^2)", [](double v) { return from_si(v, "lb*in^2", Quantity::FlexuralRigidity); },
              [](double v) { return v; }, Display::Sci}},
      {"I", {"I (in^4)", "I (m^4)", [](double v) { return from_si(v, "in^4", Quantity::SecondMoment); },
             [](double v) { return v; }, Display::Sci}},
      {"area", {"a (in^2)", "a (m^2)", [](double v) { return from_si(v, "in^2", Quantity::Area); },
                [](double v) { return v; }, Display::Fixed0}},
      {"height", {"h (ft)", "h (m)", [](double v) { return from_si(v, "ft", Quantity::Length); },
                  [](double v) { return v; }, Display::Fixed2}},
      {"f1", {"f1 (Hz)", "f1 (Hz)", [](double v) { return v; }, [](double v) { return v; }, Display::Fixed1}},
      {"Vc", {"Vc", "Vc", [](double v) { return v; }, [](double v) { return v; }, Display::Fixed3}},
      {"ym", {"y_m (in)", "y_m (mm)", [](double v) { return from_si(v, "in", Quantity::Length); },
              [](double v) { return v * 1000.0; }, Display::Fixed3}},
      {"deflection_ratio", {"y_m/l_s", "y_m/l_s", [](double v) { return v; }, [](double v) { return v; },
                            Display::Reciprocal}},
      {"stress", {"stress (psi)", "stress (MPa)", [](double v) { return from_si(v, "psi", Quantity::Pressure); },
                  [](double v) { return v / 1e6; }, Display::Fixed0}},
      {"concrete_per_length", {"cubic yards per mile", "m^3 per km",
                               [](double v) { return v * kMile / kCubicYard; },
                               [](double v) { return v * 1000.0; }, Display::Fixed0}},
      {"comfort_ratio", {"comfort ratio", "comfort ratio", [](double v) { return v; }, [](double v) { return v; },
                         Display::Fixed3}},
      {"limiting_frequency", {"limiting frequency (Hz)", "limiting frequency (Hz)", [](double v) { return v; },
                              [](double v) { return v; }, Display::Fixed2}},
  };
  return d;
}

const std::vector<std::string> kDefaultValues = {"EI", "area", "height", "f1", "deflection_ratio",
                                                 "stress", "concrete_per_length"};

std::string format_number(double v, Display::Style style, bool csv) {
  if (std::isnan(v)) return csv ? "" : "-";
  char buf[64];
  if (csv) {
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
  }
  switch (style) {
    case Display::Sci: std::snprintf(buf, sizeof buf, "%.3g", v); break;
    case Display::Fixed0: std::snprintf(buf, sizeof buf, "%.0f", v); break;
    case Display::Fixed1: std::snprintf(buf, sizeof buf, "%.1f", v); break;
    case Display::Fixed2: std::snprintf(buf, sizeof buf, "%.2f", v); break;
    case Display::Fixed3: std::snprintf(buf, sizeof buf, "%.3f", v); break;
    case Display::Reciprocal:
      if (v > 0) std::snprintf(buf, sizeof buf, "1/%.0f", 1.0 / v);
      else std::snprintf(buf, sizeof buf, "%.3g", v);
      break;
    case Display::General: std::snprintf(buf, sizeof buf, "%.4g", v); break;
  }
  return buf;
}

// A coordinate value for titles and column heads, in the chosen units.
std::string coordinate_text(const CubeCoordinate& c, std::size_t i, bool us) {
  if (c.text) return c.texts.at(i);
  const double v = c.numbers.at(i);
  char buf[64];
  struct Unit { const char* si; const char* us_name; Quantity q; };
  static const std::map<std::string, Unit> units = {
      {"m", {"m", "ft", Quantity::Length}},       {"m/s", {"m/s", "mph", Quantity::Speed}},
      {"N", {"N", "lb", Quantity::Force}},        {"Hz", {"Hz", "Hz", Quantity::Frequency}},
      {"Pa", {"Pa", "psi", Quantity::Pressure}},  {"kg/m^3", {"kg/m^3", "lb/ft^3", Quantity::Density}}};
  const auto it = units.find(c.units);
  if (it == units.end() || c.units == "1" || c.units.empty()) {
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
  }
  const double shown = us ? from_si(v, it->second.us_name, it->second.q) : v;
  std::snprintf(buf, sizeof buf, "%.6g %s", shown, us ? it->second.us_name : it->second.si);
  return buf;
}

// Where a parameter name lives: the dimension index and the coordinate within it.
struct Axis {
  std::size_t dim = 0;
  std::size_t coord = 0;
};

Axis find_axis(const Cube& cube, const std::string& name, const char* what) {
  std::string known;
  for (std::size_t d = 0; d < cube.dims.size(); ++d) {
    for (std::size_t c = 0; c < cube.dims[d].coords.size(); ++c) {
      if (cube.dims[d].coords[c].name == name || (cube.dims[d].name == name && c == 0)) return {d, c};
      known += (known.empty() ? "" : ", ") + cube.dims[d].coords[c].name;
    }
  }
  throw UsageError(std::string(what) + " '" + name + "' is not a dimension of the cube (it has: " +
                   (known.empty() ? std::string("none") : known) + ")");
}

std::string row_label(const Cube& cube, const Axis& axis, std::size_t i, bool us) {
  const CubeCoordinate& c = cube.dims[axis.dim].coords[axis.coord];
  if (c.name == "k" && !c.text) {
    const int k = static_cast<int>(std::lround(c.numbers.at(i)));
    return k == 1 ? "single span" : std::to_string(k) + "-span";
  }
  return c.name + " " + coordinate_text(c, i, us);
}

// The unit a quantity is shown in (tidy and long formats): the text in the label's parentheses,
// with the report's phrases spelled as units.
std::string unit_of(const std::string& name, const CubeVariable& v, bool us) {
  if (name == "concrete_per_length") return us ? "yd^3/mi" : "m^3/km";
  if (name == "ym") return us ? "in" : "mm";
  const auto d = displays().find(name);
  if (d == displays().end()) return v.units.empty() ? "1" : v.units;
  const std::string& label = us ? d->second.label_us : d->second.label_si;
  const auto open = label.find('(');
  if (open == std::string::npos) return "1";
  return label.substr(open + 1, label.rfind(')') - open - 1);
}

// A coordinate value and its unit, separately (tidy and long formats).
std::pair<std::string, std::string> coordinate_parts(const CubeCoordinate& c, std::size_t i, bool us) {
  if (c.text) return {c.texts.at(i), ""};
  const std::string t = coordinate_text(c, i, us);
  const auto space = t.find(' ');
  if (space == std::string::npos) return {t, c.units == "1" ? "1" : c.units};
  return {t.substr(0, space), t.substr(space + 1)};
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out(1, '"');
  for (char ch : s) {
    out.push_back(ch);
    if (ch == '"') out.push_back('"');
  }
  out.push_back('"');
  return out;
}

// A coordinate's column head: its name, with its unit in parentheses when it has one.
std::string coordinate_head(const CubeCoordinate& c, bool us) {
  const std::string u = c.text ? "" : coordinate_parts(c, 0, us).second;
  return u.empty() || u == "1" ? c.name : c.name + " (" + u + ")";
}

// One table row: comma-separated with CSV quoting, or a Markdown row "| a | b |".
void write_row(std::ostream& out, const std::vector<std::string>& fields, bool csv) {
  if (csv) {
    for (std::size_t i = 0; i < fields.size(); ++i) out << (i ? "," : "") << csv_field(fields[i]);
  } else {
    out << "|";
    for (const auto& x : fields) out << " " << x << " |";
  }
  out << "\n";
}

// The Markdown rule under the head row: the first `left` columns left-aligned, the rest right.
void write_rule(std::ostream& out, std::size_t columns, std::size_t left) {
  out << "|";
  for (std::size_t i = 0; i < columns; ++i) out << (i < left ? "---|" : "---:|");
  out << "\n";
}

// Index of every dimension of a cell (C order).
std::vector<std::size_t> cell_index(const Cube& cube, std::size_t cell) {
  const std::vector<std::size_t> shape = cube.shape();
  std::vector<std::size_t> index(shape.size(), 0);
  for (std::size_t d = shape.size(); d-- > 0;) {
    index[d] = cell % shape[d];
    cell /= shape[d];
  }
  return index;
}

const CubeVariable* find_output(const Cube& cube, std::string_view name) {
  for (const auto& v : cube.outputs)
    if (v.name == name) return &v;
  return nullptr;
}

// One row per case: the case id, status, every coordinate and every value, names bare; units in
// a second line (tidy: first field "units") or, in long form, one row per case and quantity with
// a unit column.
std::string render_per_case(const Cube& cube, const std::vector<const CubeVariable*>& vars, bool us,
                            bool long_form) {
  std::vector<std::string> coord_names, coord_units;
  for (const auto& d : cube.dims)
    for (const auto& c : d.coords) {
      coord_names.push_back(c.name);
      coord_units.push_back(c.numbers.empty() && c.text ? "" : coordinate_parts(c, 0, us).second);
    }
  std::ostringstream out;
  auto value_text = [&](const CubeVariable* v, std::size_t cell) {
    if (cube.status.at(cell) != 1) return std::string();
    const auto disp = displays().find(v->name);
    double x = v->data.at(cell);
    if (disp != displays().end()) x = (us ? disp->second.us : disp->second.si)(x);
    return format_number(x, Display::General, true);
  };
  auto status_text = [&](std::size_t cell) {
    const int st = cube.status.at(cell);
    return std::string(st == 1 ? "done" : st == 2 ? "failed" : "pending");
  };
  if (long_form) {
    out << "case_id,status";
    for (const auto& n : coord_names) out << "," << csv_field(n);
    out << ",quantity,value,unit\n";
  } else {
    out << "case_id,status";
    for (const auto& n : coord_names) out << "," << csv_field(n);
    for (const auto* v : vars) out << "," << csv_field(v->name);
    out << "\nunits,";
    for (const auto& u : coord_units) out << "," << csv_field(u);
    for (const auto* v : vars) out << "," << csv_field(unit_of(v->name, *v, us));
    out << "\n";
  }
  for (std::size_t cell = 0; cell < cube.cells(); ++cell) {
    const std::vector<std::size_t> index = cell_index(cube, cell);
    std::string head = csv_field(cube.case_id.at(cell)) + "," + status_text(cell);
    for (std::size_t d = 0; d < cube.dims.size(); ++d)
      for (const auto& c : cube.dims[d].coords) {
        head.push_back(',');
        head += csv_field(coordinate_parts(c, index[d], us).first);
      }
    if (long_form) {
      for (const auto* v : vars)
        out << head << "," << v->name << "," << value_text(v, cell) << ","
            << csv_field(unit_of(v->name, *v, us)) << "\n";
    } else {
      out << head;
      for (const auto* v : vars) out << "," << value_text(v, cell);
      out << "\n";
    }
  }
  return out.str();
}

// The comfort check of a response cube: one line per case (speed by speed), the limiting
// harmonic's rms acceleration against its permissible level, and the verdict.
std::string render_comfort_check(const Cube& cube, const TableOptions& o) {
  const bool us = o.units == "us";
  const CubeVariable* ratio = find_output(cube, "comfort_ratio");
  const CubeVariable* lim = find_output(cube, "limiting_harmonic");
  const CubeVariable* freq = find_output(cube, "limiting_frequency");
  const CubeVariable* ok = find_output(cube, "comfort_ok");
  const CubeVariable* front = find_output(cube, "rms_front_g");
  const CubeVariable* rear = find_output(cube, "rms_rear_g");
  const CubeVariable* allowed = find_output(cube, "permissible_rms");
  if (!ratio || !lim || !ok || !front || !rear || !allowed || !freq)
    throw UsageError("the cube has no comfort check: give comfort (and the vehicle and span) in the "
                     "response job, or name outputs with --values");
  const std::size_t H = cube.harmonic;
  std::vector<std::string> heads;
  for (const auto& d : cube.dims)
    for (const auto& c : d.coords) heads.push_back(coordinate_head(c, us));
  for (const char* h : {"limiting harmonic", "f (Hz)", "rms (g)", "limit (g)", "rms/limit", "verdict"})
    heads.push_back(h);
  const bool csv = o.format == "csv";
  std::ostringstream out;
  if (!csv) out << "Comfort check\n\n";
  write_row(out, heads, csv);
  if (!csv) write_rule(out, heads.size(), heads.size() - 6);  // the six check columns right
  std::size_t passes = 0, fails = 0, not_done = 0;
  for (std::size_t cell = 0; cell < cube.cells(); ++cell) {
    const std::vector<std::size_t> index = cell_index(cube, cell);
    std::vector<std::string> f;
    for (std::size_t d = 0; d < cube.dims.size(); ++d)
      for (const auto& c : cube.dims[d].coords) f.push_back(coordinate_parts(c, index[d], us).first);
    const double r = ratio->data.at(cell);
    const int h = std::isnan(r) ? 0 : static_cast<int>(std::lround(lim->data.at(cell)));
    if (cube.status.at(cell) != 1 || std::isnan(r) || h < 1 || static_cast<std::size_t>(h) > H) {
      ++not_done;
      const std::string why = cube.status.at(cell) == 2 ? "failed: " + cube.error.at(cell)
                              : cube.status.at(cell) == 0 ? "pending"
                              : (!std::isnan(r) && r == 0) ? "ok (no acceleration)"
                                                           : "not evaluated";
      for (int i = 0; i < 5; ++i) f.push_back(csv ? "" : "-");
      f.push_back(why);
    } else {
      // Trains: per-car rms (car dimension), read at the limiting car.
      const CubeVariable* car = find_output(cube, "limiting_car");
      const std::size_t row = !front->per_car ? cell
                              : cell * cube.car + (car && !std::isnan(car->data.at(cell))
                                                       ? static_cast<std::size_t>(car->data.at(cell)) - 1
                                                       : 0);
      const std::size_t at = row * H + static_cast<std::size_t>(h - 1);
      const double rms = std::max(front->data.at(at), rear->data.at(at));
      const double limit = allowed->data.at(at) / kStandardGravity;
      const bool pass = ok->data.at(cell) == 1.0;
      (pass ? passes : fails)++;
      f.push_back(std::to_string(h));
      f.push_back(format_number(freq->data.at(cell), Display::Fixed2, csv));
      f.push_back(format_number(rms, Display::General, csv));
      f.push_back(format_number(limit, Display::General, csv));
      f.push_back(format_number(r, Display::Fixed3, csv));
      f.push_back(pass ? "ok" : "exceeds");
    }
    write_row(out, f, csv);
  }
  if (!csv)
    out << "\n" << passes << " ok, " << fails << " exceeding the comfort limit"
        << (not_done ? ", " + std::to_string(not_done) + " not evaluated" : std::string()) << "\n";
  return out.str();
}


// ---- the train envelope (issue 13) ---------------------------------------------------------

// A train coordinate as a short label: the built-in name, or the name a train file or HSLM-B
// value carries (train_input.h canonical text).
std::string train_label(const std::string& text) {
  if (text.empty() || text.front() != '{') return text;
  try {
    return train_from_param(text, std::numeric_limits<double>::quiet_NaN()).name;
  } catch (const std::exception&) {
    return text;
  }
}

// The grid dimension of parameter `name` with text (or numeric) coordinates, or -1.
long grid_dim(const Cube& cube, const std::string& name, bool text) {
  for (std::size_t d = 0; d < cube.dims.size(); ++d)
    if (!cube.dims[d].indexed && cube.dims[d].coords.size() == 1 &&
        cube.dims[d].coords[0].name == name && cube.dims[d].coords[0].text == text)
      return static_cast<long>(d);
  return -1;
}

// The envelope of a response cube swept over train (or cars) and speed (the HSLM envelope of
// EN 1991-2 6.4.6): one line per train (and per value of every other dimension), with the maximum over the
// speeds of deck_accel_max and of deflection_max, the speed where each occurs, the largest
// phi_dyn and the deck-acceleration verdict over all speeds (deck_accel_ok).
std::string render_train_envelope(const Cube& cube, const TableOptions& o, std::size_t speed_dim) {
  const bool us = o.units == "us";
  const bool csv = o.format == "csv";
  const CubeVariable* accel = find_output(cube, "deck_accel_max");
  const CubeVariable* defl = find_output(cube, "deflection_max");
  const CubeVariable* phi = find_output(cube, "phi_dyn");
  const CubeVariable* ok = find_output(cube, "deck_accel_ok");
  if (accel == nullptr && defl == nullptr)
    throw UsageError("the cube has no deck_accel_max or deflection_max for a train envelope: name "
                     "outputs with --values");
  const CubeCoordinate& speed = cube.dims[speed_dim].coords[0];
  // Display units: SI m/s^2, km/h, mm; US ft/s^2, mph, in.
  const double accel_scale = us ? 1 / 0.3048 : 1.0;
  const double speed_scale = us ? 1 / 0.44704 : 3.6;
  const double defl_scale = us ? 1 / 0.0254 : 1e3;
  const char* accel_unit = us ? "ft/s^2" : "m/s^2";
  const char* speed_unit = us ? "mph" : "km/h";
  const char* defl_unit = us ? "in" : "mm";

  std::vector<std::string> heads;
  for (std::size_t d = 0; d < cube.dims.size(); ++d)
    if (d != speed_dim)
      for (const auto& c : cube.dims[d].coords) heads.push_back(coordinate_head(c, us));
  const std::size_t n_coords = heads.size();
  if (accel) {
    heads.push_back(std::string("max deck accel (") + accel_unit + ")");
    heads.push_back(std::string("at (") + speed_unit + ")");
  }
  if (defl) {
    heads.push_back(std::string("max deflection (") + defl_unit + ")");
    heads.push_back(std::string("at (") + speed_unit + ")");
  }
  if (phi) heads.push_back("max phi_dyn");
  if (ok) heads.push_back("deck accel verdict");

  // Groups: every combination of the other dimensions, in cube order.
  const std::vector<std::size_t> shape = cube.shape();
  std::map<std::vector<std::size_t>, std::vector<std::size_t>> groups;
  std::vector<std::vector<std::size_t>> order;
  for (std::size_t cell = 0; cell < cube.cells(); ++cell) {
    std::vector<std::size_t> key = cell_index(cube, cell);
    key[speed_dim] = 0;
    auto [it, fresh] = groups.try_emplace(key);
    if (fresh) order.push_back(key);
    it->second.push_back(cell);
  }

  std::ostringstream out;
  if (!csv)
    out << "Train envelope over " << speed.name << " "
        << format_number(speed.numbers.front() * speed_scale, Display::General, false) << "-"
        << format_number(speed.numbers.back() * speed_scale, Display::General, false) << " "
        << speed_unit << "\n\n";
  write_row(out, heads, csv);
  if (!csv) write_rule(out, heads.size(), n_coords);
  std::size_t trains_ok = 0, trains_exceeding = 0;
  for (const auto& key : order) {
    const std::vector<std::size_t>& cells = groups[key];
    std::vector<std::string> f;
    for (std::size_t d = 0; d < cube.dims.size(); ++d)
      if (d != speed_dim)
        for (const auto& c : cube.dims[d].coords) {
          std::string t = coordinate_parts(c, key[d], us).first;
          if (c.name == "train") t = train_label(t);
          f.push_back(t);
        }
    // done: finished cases; judged: those with a verdict (deck_accel_ok NaN = not computed).
    std::size_t done = 0, judged = 0, exceed = 0;
    for (std::size_t cell : cells)
      if (cube.status.at(cell) == 1) {
        ++done;
        if (ok && !std::isnan(ok->data.at(cell))) {
          ++judged;
          if (ok->data.at(cell) != 1.0) ++exceed;
        }
      }
    auto envelope = [&](const CubeVariable* v, double scale) {
      double best = std::numeric_limits<double>::quiet_NaN();
      double at = best;
      for (std::size_t cell : cells) {
        const double x = v->data.at(cell);
        if (cube.status.at(cell) != 1 || std::isnan(x)) continue;
        if (std::isnan(best) || x > best) {
          best = x;
          at = speed.numbers.at(cell_index(cube, cell)[speed_dim]);
        }
      }
      const std::string dash = csv ? "" : "-";
      f.push_back(std::isnan(best) ? dash : format_number(best * scale, Display::General, csv));
      f.push_back(std::isnan(at) ? dash : format_number(at * speed_scale, Display::General, csv));
    };
    if (accel) envelope(accel, accel_scale);
    if (defl) envelope(defl, defl_scale);
    if (phi) {
      double best = std::numeric_limits<double>::quiet_NaN();
      for (std::size_t cell : cells)
        if (cube.status.at(cell) == 1 && !std::isnan(phi->data.at(cell)) &&
            (std::isnan(best) || phi->data.at(cell) > best))
          best = phi->data.at(cell);
      f.push_back(std::isnan(best) ? (csv ? "" : "-") : format_number(best, Display::Fixed3, csv));
    }
    if (ok) {
      std::string verdict = judged == 0   ? "not evaluated"
                            : exceed == 0 ? "ok"
                                          : "exceeds at " + std::to_string(exceed) + " of " +
                                                std::to_string(judged) + " speeds";
      if (judged > 0 && judged < cells.size())
        verdict += " (" + std::to_string(cells.size() - judged) + " not done)";
      if (judged > 0) (exceed == 0 ? trains_ok : trains_exceeding)++;
      f.push_back(verdict);
    }
    write_row(out, f, csv);
  }
  if (!csv && ok && trains_ok + trains_exceeding > 0)
    out << "\n" << trains_ok << " within the deck acceleration limit, " << trains_exceeding
        << " exceeding it\n";
  const std::size_t not_done = static_cast<std::size_t>(
      std::count_if(cube.status.begin(), cube.status.end(), [](std::uint8_t s) { return s != 1; }));
  if (!csv && not_done > 0)
    out << "\n" << not_done << " of " << cube.cells()
        << " cases failed or pending, left out of the envelope (guideway status CUBE lists them)\n";
  return out.str();
}
}  // namespace

std::string render_tables(const Cube& cube, const TableOptions& o) {
  const bool csv = o.format == "csv";
  const bool us = o.units == "us";
  const bool per_case = o.format == "tidy" || o.format == "long";
  if (o.format != "md" && o.format != "csv" && !per_case)
    throw UsageError("--format must be md, csv, tidy or long, got '" + o.format + "'");
  if (o.units != "us" && o.units != "si") throw UsageError("--units must be us or si, got '" + o.units + "'");

  // The quantities to show.
  std::vector<const CubeVariable*> vars;
  std::vector<std::string> names = o.values;
  const bool defaults = names.empty();
  // A response cube with a comfort check: the speed-by-speed verdict.
  const auto study = cube.attrs.find("study");
  const bool response = study != cube.attrs.end() && study->second == "response";
  // A response cube swept over train and speed: the train envelope (issue 13, docs/trains.md).
  if (defaults && response && (o.format == "md" || o.format == "csv") &&
      (grid_dim(cube, "train", true) >= 0 || grid_dim(cube, "cars", false) >= 0) &&
      grid_dim(cube, "speed", false) >= 0)
    return render_train_envelope(cube, o, static_cast<std::size_t>(grid_dim(cube, "speed", false)));
  if (defaults && response && (o.format == "md" || o.format == "csv"))
    return render_comfort_check(cube, o);
  if (defaults && response)
    names = {"comfort_ratio", "limiting_harmonic", "limiting_frequency", "comfort_ok", "Ym_m", "Mtm_Nm"};
  else if (defaults) names = kDefaultValues;
  for (const std::string& n : names) {
    const CubeVariable* found = nullptr;
    for (const auto& v : cube.outputs)
      if (v.name == n) found = &v;
    if (found == nullptr) {
      if (defaults) continue;
      std::string have;
      for (const auto& v : cube.outputs) have += (have.empty() ? "" : ", ") + v.name;
      throw UsageError("value '" + n + "' is not an output of the cube (it has: " + have + ")");
    }
    if (found->per_car)
      throw UsageError("value '" + n + "' has a car dimension (one value per car of the train); "
                       "tables show scalar outputs (train maxima: peak_accel_max, comfort_ratio)");
    if (found->trailing != TrailingDim::None)
      throw UsageError("value '" + n + "' has a trailing " +
                       (found->trailing == TrailingDim::Harmonic  ? "harmonic"
                        : found->trailing == TrailingDim::Station ? "station"
                        : found->trailing == TrailingDim::Support ? "support"
                                                                  : "span") +
                       " dimension; tables show scalar outputs");
    vars.push_back(found);
  }
  if (vars.empty())
    throw UsageError("none of the design quantities (" + std::string("EI, area, height, f1, ...") +
                     ") is in the cube: name outputs with --values");
  if (per_case) return render_per_case(cube, vars, us, o.format == "long");

  const Axis row = find_axis(cube, o.rows, "row parameter");
  std::vector<Axis> cols;
  for (const auto& c : o.cols) {
    Axis a = find_axis(cube, c, "column parameter");
    if (a.dim == row.dim) throw UsageError("'" + c + "' is on the same dimension as the rows");
    for (const Axis& b : cols)
      if (b.dim == a.dim) throw UsageError("'" + c + "' shares a dimension with another column");
    cols.push_back(a);
  }
  // Remaining dimensions: one table per combination.
  std::vector<std::size_t> rest;
  for (std::size_t d = 0; d < cube.dims.size(); ++d) {
    bool used = d == row.dim;
    for (const Axis& a : cols) used = used || a.dim == d;
    if (!used) rest.push_back(d);
  }
  const std::vector<std::size_t> shape = cube.shape();
  std::vector<std::size_t> stride(shape.size(), 1);
  for (std::size_t d = shape.size(); d-- > 1;) stride[d - 1] = stride[d] * shape[d];

  std::size_t n_cols = 1, n_rest = 1;
  for (const Axis& a : cols) n_cols *= shape[a.dim];
  for (std::size_t d : rest) n_rest *= shape[d];

  std::ostringstream out;
  std::vector<std::string> footnotes;
  std::map<std::size_t, std::size_t> footnote_of;  // failed cell -> footnote number
  for (std::size_t t = 0; t < n_rest; ++t) {
    std::vector<std::size_t> index(shape.size(), 0);
    std::size_t rem = t;
    std::string title;
    for (std::size_t j = rest.size(); j-- > 0;) {
      index[rest[j]] = rem % shape[rest[j]];
      rem /= shape[rest[j]];
    }
    for (std::size_t d : rest) {
      const CubeDim& dim = cube.dims[d];
      for (const CubeCoordinate& c : dim.coords) {
        if (!title.empty()) title += ", ";
        title += c.name + " " + coordinate_text(c, index[d], us);
      }
    }
    // Column heads.
    std::vector<std::string> heads;
    for (std::size_t c = 0; c < n_cols; ++c) {
      std::size_t r = c;
      std::string head;
      for (std::size_t j = cols.size(); j-- > 0;) {
        const std::size_t i = r % shape[cols[j].dim];
        r /= shape[cols[j].dim];
        const std::string part = coordinate_text(cube.dims[cols[j].dim].coords[cols[j].coord], i, us);
        head = head.empty() ? part : part + (csv ? " " : ", ") + head;
      }
      heads.push_back(head);
    }
    if (csv) {
      if (t == 0) {
        out << "table," << o.rows << ",quantity";
        for (const auto& h : heads) out << "," << h;
        out << "\n";
      }
    } else {
      out << (title.empty() ? std::string("Design table") : title) << "\n\n| " << o.rows << " | quantity |";
      for (const auto& h : heads) out << " " << h << " |";
      out << "\n|---|---|";
      for (std::size_t c = 0; c < n_cols; ++c) out << "---:|";
      out << "\n";
    }
    for (std::size_t r = 0; r < shape[row.dim]; ++r) {
      index[row.dim] = r;
      const std::string rl = row_label(cube, row, r, us);
      for (const CubeVariable* v : vars) {
        const auto disp = displays().find(v->name);
        std::string label = v->name + (v->units.empty() || v->units == "1" ? "" : " (" + v->units + ")");
        Display::Style style = Display::General;
        double (*conv)(double) = nullptr;
        if (disp != displays().end()) {
          label = us ? disp->second.label_us : disp->second.label_si;
          style = disp->second.style;
          conv = us ? disp->second.us : disp->second.si;
        }
        if (csv) out << "\"" << title << "\"," << rl << "," << label;
        else out << "| " << rl << " | " << label << " |";
        for (std::size_t c = 0; c < n_cols; ++c) {
          std::size_t rr = c;
          for (std::size_t j = cols.size(); j-- > 0;) {
            index[cols[j].dim] = rr % shape[cols[j].dim];
            rr /= shape[cols[j].dim];
          }
          std::size_t cell = 0;
          for (std::size_t d = 0; d < shape.size(); ++d) cell += index[d] * stride[d];
          std::string text;
          if (cube.status.at(cell) == 2) {
            auto [it, added] = footnote_of.emplace(cell, footnotes.size() + 1);
            if (added) footnotes.push_back(cube.case_id.at(cell) + ": " + cube.error.at(cell));
            text = csv ? "failed" : "failed[" + std::to_string(it->second) + "]";
          } else if (cube.status.at(cell) == 0) {
            text = "pending";
          } else {
            const double x = v->data.at(cell);
            text = format_number(conv ? conv(x) : x, style, csv);
          }
          out << (csv ? "," : " ") << text << (csv ? "" : " |");
        }
        out << "\n";
      }
    }
    if (!csv) out << "\n";
  }
  if (!csv && !footnotes.empty()) {
    out << "Failed designs:\n";
    for (std::size_t i = 0; i < footnotes.size(); ++i) out << "[" << i + 1 << "] " << footnotes[i] << "\n";
  }
  return out.str();
}

}  // namespace guideway
