// Trains from job values: the `train` reader (train_yaml.h) and the case layer's conversion
// (train_input.h). Formats in docs/trains.md.
#include "guideway/train_input.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "param_yaml.h"
#include "bounded_file.h"
#include "train_yaml.h"
#include "utf8.h"

namespace guideway {

namespace {

using detail::YamlValueError;

constexpr std::uintmax_t kMaxTrainFileBytes = 4u << 20;  // 4 MiB: thousands of cars
constexpr std::size_t kMaxTrainLoads = 100000;
constexpr std::size_t kMaxTrainCars = 1000;  // as the `cars` key (params.cpp): per-car outputs

std::string too_many_loads(const std::string& file) {
  return file + ": more than " + std::to_string(kMaxTrainLoads) + " loads; a train file holds at most " +
         std::to_string(kMaxTrainLoads);
}
std::string too_many_cars(const std::string& file) {
  return file + ": more than " + std::to_string(kMaxTrainCars) + " cars; a train holds at most " +
         std::to_string(kMaxTrainCars) + " (as the cars key)";
}

// A number as the job reader reads it: decimal, finite, the whole text ("0x10", "inf", "1e400"
// and "3 4" are refused; std::stod would take the first three).
bool strict_number(const std::string& text, double& v, std::size_t& used) {
  const char* b = text.data();
  const char* e = b + text.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, v, std::chars_format::general);
  if (r.ec != std::errc() || !std::isfinite(v)) return false;
  used = static_cast<std::size_t>(r.ptr - text.data());
  return true;
}

// Offset of the first byte that is not well-formed UTF-8 (or a NUL), or npos: a train file's
// names go into case ids, cubes and JSON, which hold UTF-8 text.
std::size_t bad_text_byte(const std::string& t) { return detail::invalid_utf8(t, true); }

// line:column (1-based) of byte `pos`.
std::string line_column(const std::string& t, std::size_t pos) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < pos && i < t.size(); ++i) {
    if (t[i] == '\n') { ++line; col = 1; } else { ++col; }
  }
  return std::to_string(line) + ":" + std::to_string(col);
}

// A scalar's text, or an error at its position naming what it should be.
std::string scalar_text(const YAML::Node& n, const std::string& file, const std::string& what);

std::string quote(const std::string& s) { return "\"" + s + "\""; }

std::string trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  return s.substr(i);
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out + "\"";
}

const std::vector<std::string>& builtin_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (int i = 1; i <= 10; ++i) v.push_back("HSLM-A" + std::to_string(i));
    v.push_back("HSLM-B");
    return v;
  }();
  return names;
}

const char* const kHslmBHelp =
    "HSLM-B needs its N and d: write train: {HSLM-B: {N: 10, d: \"3.5 m\"}} with N and d read "
    "from the EN 1991-2 figure for your span (the figure is not transcribed here, docs/trains.md)";

// ---- body quantities the unit table of units.h does not hold --------------------------------

struct UnitRow {
  const char* symbol;
  double factor;  // to SI
};

// Mass, inertia, stiffness and damping of a car body, in SI: kg, kg m^2, N/m, N s/m.
const std::vector<UnitRow>& body_units(const std::string& field) {
  static const std::vector<UnitRow> mass{{"kg", 1}, {"t", 1e3}, {"lb", 0.45359237}};
  static const std::vector<UnitRow> inertia{{"kg m^2", 1}, {"kg*m^2", 1}, {"t m^2", 1e3},
                                            {"t*m^2", 1e3}};
  static const std::vector<UnitRow> stiffness{{"N/m", 1},
                                              {"kN/m", 1e3},
                                              {"MN/m", 1e6},
                                              {"lb/in", 4.4482216152605 / 0.0254},
                                              {"lb/ft", 4.4482216152605 / 0.3048}};
  static const std::vector<UnitRow> damping{{"N s/m", 1}, {"N*s/m", 1}, {"kN s/m", 1e3},
                                            {"kN*s/m", 1e3}};
  if (field == "mass" || field == "unsprung_mass") return mass;
  if (field == "pitch_inertia") return inertia;
  if (field == "secondary_damping") return damping;
  return stiffness;
}

// "<number> <unit>" with a unit of `rows`; bare numbers only with units: si.
double body_value(const std::string& field, const std::string& text, BareNumbers bare) {
  const std::string t = trim(text);
  std::size_t used = 0;
  double v = 0;
  if (!strict_number(t, v, used))
    throw std::invalid_argument(field + ": expected a finite decimal number with a unit, got " +
                                quote(text));
  const std::string unit = trim(t.substr(used));
  const auto& rows = body_units(field);
  if (unit.empty()) {
    if (bare != BareNumbers::SI && v != 0)
      throw std::invalid_argument(field + ": bare number " + t + ": write it with a unit (\"" + t +
                                  " " + rows.front().symbol + "\"), or set units: si");
    return v;
  }
  for (const UnitRow& r : rows)
    if (unit == r.symbol) return v * r.factor;
  std::string accepted;
  for (const UnitRow& r : rows) accepted += (accepted.empty() ? "" : ", ") + std::string(r.symbol);
  throw std::invalid_argument(field + ": unknown unit " + quote(unit) + "; expected " + accepted);
}

// ---- reading a train file ----------------------------------------------------------------

struct FileCar {
  std::string name;
  std::vector<TrainLoad> loads;
  std::optional<CarBody> body;
};

std::string where(const std::string& file, const YAML::Mark& m) {
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

std::string scalar_text(const YAML::Node& n, const std::string& file, const std::string& what) {
  if (!n.IsScalar())
    throw std::invalid_argument(where(file, n.Mark()) + ": " + what + ": expected text, got " +
                                detail::node_kind(n));
  return n.Scalar();
}

double yaml_quantity(const YAML::Node& n, Quantity q, BareNumbers bare, const std::string& file,
                     const std::string& what) {
  if (!n.IsScalar())
    throw std::invalid_argument(where(file, n.Mark()) + ": " + what + ": expected " +
                                std::string(quantity_name(q)) + ", got " + detail::node_kind(n));
  try {
    return detail::number_from_text(what, n.Scalar(), q, bare);
  } catch (const UnitError& e) {
    throw std::invalid_argument(where(file, n.Mark()) + ": " + what + ": " + e.what());
  }
}

std::vector<FileCar> cars_from_yaml(const YAML::Node& root, BareNumbers bare,
                                    const std::string& file, std::string& name) {
  if (!root.IsMap() || !root["cars"])
    throw std::invalid_argument(file + ": expected a mapping with cars: [...] (and optionally "
                                "name:), docs/trains.md");
  for (const auto& kv : root) {
    const std::string k = kv.first.Scalar();
    if (k != "cars" && k != "name")
      throw std::invalid_argument(where(file, kv.first.Mark()) + ": unknown key " + quote(k) +
                                  "; a train file has name and cars");
  }
  if (root["name"]) name = scalar_text(root["name"], file, "name");
  const YAML::Node cars = root["cars"];
  if (!cars.IsSequence() || cars.size() == 0)
    throw std::invalid_argument(where(file, cars.Mark()) + ": cars: expected a non-empty list");
  std::vector<FileCar> out;
  std::size_t load_count = 0;  // counted as read: aliases may repeat a long list of loads
  if (cars.size() > kMaxTrainCars) throw std::invalid_argument(too_many_cars(file));
  for (const auto& c : cars) {
    FileCar fc;
    fc.name = "car " + std::to_string(out.size() + 1);
    if (!c.IsMap() || !c["loads"])
      throw std::invalid_argument(where(file, c.Mark()) + ": a car is a mapping with loads: [...] "
                                  "(and optionally name:, body:)");
    for (const auto& kv : c) {
      const std::string k = kv.first.Scalar();
      if (k != "name" && k != "loads" && k != "body")
        throw std::invalid_argument(where(file, kv.first.Mark()) + ": unknown key " + quote(k) +
                                    " of a car; expected name, loads, body");
    }
    if (c["name"]) fc.name = scalar_text(c["name"], file, "car name");
    const YAML::Node loads = c["loads"];
    if (!loads.IsSequence() || loads.size() == 0)
      throw std::invalid_argument(where(file, loads.Mark()) + ": loads: expected a non-empty list");
    load_count += loads.size();
    if (load_count > kMaxTrainLoads) throw std::invalid_argument(too_many_loads(file));
    for (const auto& l : loads) {
      TrainLoad t;
      if (l.IsSequence() && (l.size() == 2 || l.size() == 3)) {
        t.x = yaml_quantity(l[0], Quantity::Length, bare, file, "position");
        t.force = yaml_quantity(l[1], Quantity::Force, bare, file, "load");
        if (l.size() == 3) t.pad_length = yaml_quantity(l[2], Quantity::Length, bare, file, "pad_length");
      } else if (l.IsMap() && l["position"] && l["load"]) {
        for (const auto& kv : l) {
          const std::string k = kv.first.Scalar();
          if (k != "position" && k != "load" && k != "pad_length")
            throw std::invalid_argument(where(file, kv.first.Mark()) + ": unknown key " + quote(k) +
                                        " of a load; expected position, load, pad_length");
        }
        t.x = yaml_quantity(l["position"], Quantity::Length, bare, file, "position");
        t.force = yaml_quantity(l["load"], Quantity::Force, bare, file, "load");
        if (l["pad_length"])
          t.pad_length = yaml_quantity(l["pad_length"], Quantity::Length, bare, file, "pad_length");
      } else {
        throw std::invalid_argument(where(file, l.Mark()) +
                                    ": a load is [position, load] or [position, load, pad_length], "
                                    "or {position: ..., load: ..., pad_length: ...}");
      }
      fc.loads.push_back(t);
    }
    if (const YAML::Node b = c["body"]) {
      if (!b.IsMap())
        throw std::invalid_argument(where(file, b.Mark()) + ": body: expected a mapping");
      CarBody body;
      static const char* const fields[] = {"mass",          "pitch_inertia",
                                           "unsprung_mass", "secondary_stiffness",
                                           "secondary_damping", "primary_stiffness"};
      double* targets[] = {&body.mass,          &body.pitch_inertia,     &body.unsprung_mass,
                           &body.secondary_stiffness, &body.secondary_damping,
                           &body.primary_stiffness};
      for (const auto& kv : b) {
        const std::string k = kv.first.Scalar();
        if (std::find_if(std::begin(fields), std::end(fields),
                         [&](const char* f) { return k == f; }) == std::end(fields))
          throw std::invalid_argument(where(file, kv.first.Mark()) + ": unknown key " + quote(k) +
                                      " of a body; expected mass, pitch_inertia, unsprung_mass, "
                                      "secondary_stiffness, secondary_damping, primary_stiffness");
      }
      for (std::size_t i = 0; i < 6; ++i) {
        const YAML::Node v = b[fields[i]];
        const bool optional = i == 2 || i == 4;  // unsprung_mass, secondary_damping: default 0
        if (!v) {
          if (optional) continue;
          throw std::invalid_argument(where(file, b.Mark()) + ": body: missing " + fields[i]);
        }
        if (!v.IsScalar())
          throw std::invalid_argument(where(file, v.Mark()) + ": body " + fields[i] +
                                      ": expected a number with a unit");
        try {
          *targets[i] = body_value(fields[i], v.Scalar(), bare);
        } catch (const std::invalid_argument& e) {
          throw std::invalid_argument(where(file, v.Mark()) + ": body " + e.what());
        }
      }
      fc.body = body;
    }
    out.push_back(std::move(fc));
  }
  return out;
}

// CSV: a header `car,position [m],load [kN],pad_length [m]` (pad_length optional; units in
// brackets, any unit of the quantity), '#' comment lines, one row per load; rows of one car
// consecutive.
std::vector<FileCar> cars_from_csv(const std::string& text, BareNumbers bare,
                                   const std::string& file) {
  std::istringstream in(text);
  std::string line;
  std::vector<std::string> header;
  std::vector<double> scale;
  int col_car = -1, col_x = -1, col_f = -1, col_p = -1;
  std::vector<FileCar> out;
  int lineno = 0;
  auto split = [](const std::string& s) {
    std::vector<std::string> cells;
    std::stringstream ss(s);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(trim(cell));
    if (!s.empty() && s.back() == ',') cells.emplace_back();
    return cells;
  };
  std::size_t load_count = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (lineno == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a UTF-8 BOM
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    const std::string at = file + ":" + std::to_string(lineno);
    const std::vector<std::string> cells = split(line);
    if (header.empty()) {
      header = cells;
      for (std::size_t i = 0; i < cells.size(); ++i) {
        std::string name = cells[i], unit;
        if (const auto open = name.find('['); open != std::string::npos) {
          const auto close = name.find(']', open);
          if (close == std::string::npos)
            throw std::invalid_argument(at + ": header " + quote(cells[i]) + ": missing ]");
          unit = trim(name.substr(open + 1, close - open - 1));
          name = trim(name.substr(0, open));
        }
        Quantity q = Quantity::Text;
        for (std::size_t j = 0; j < i; ++j) {
          std::string before = cells[j];
          if (const auto open = before.find('['); open != std::string::npos) before = before.substr(0, open);
          if (trim(before) == name)
            throw std::invalid_argument(at + ": column " + quote(name) + " is given twice");
        }
        if (name == "car") col_car = static_cast<int>(i);
        else if (name == "position") { col_x = static_cast<int>(i); q = Quantity::Length; }
        else if (name == "load") { col_f = static_cast<int>(i); q = Quantity::Force; }
        else if (name == "pad_length") { col_p = static_cast<int>(i); q = Quantity::Length; }
        else
          throw std::invalid_argument(at + ": unknown column " + quote(cells[i]) +
                                      "; expected car, position [unit], load [unit], pad_length "
                                      "[unit]");
        double s = 1;
        if (q != Quantity::Text) {
          if (unit.empty()) {
            if (bare != BareNumbers::SI)
              throw std::invalid_argument(at + ": column " + quote(name) + " needs its unit in "
                                          "brackets, e.g. " + quote(name + (q == Quantity::Force ? " [kN]" : " [m]")) +
                                          " (or units: si)");
          } else {
            try {
              s = parse_quantity("1 " + unit, q);
            } catch (const UnitError& e) {
              throw std::invalid_argument(at + ": column " + quote(name) + ": " + e.what());
            }
          }
        }
        scale.push_back(s);
      }
      if (col_car < 0 || col_x < 0 || col_f < 0)
        throw std::invalid_argument(at + ": the header needs car, position [unit] and load [unit]");
      continue;
    }
    if (cells.size() != header.size())
      throw std::invalid_argument(at + ": " + std::to_string(cells.size()) + " cells; the header "
                                  "has " + std::to_string(header.size()));
    auto number = [&](int col) {
      const std::string& c = cells[static_cast<std::size_t>(col)];
      std::size_t used = 0;
      double v = 0;
      if (!strict_number(c, v, used) || used != c.size())
        throw std::invalid_argument(at + ": " + header[static_cast<std::size_t>(col)] +
                                    ": expected a finite decimal number, got " + quote(c));
      return v * scale[static_cast<std::size_t>(col)];
    };
    const std::string car = cells[static_cast<std::size_t>(col_car)];
    if (car.empty()) throw std::invalid_argument(at + ": empty car name");
    if (out.empty() || out.back().name != car) {
      for (const FileCar& c : out)
        if (c.name == car)
          throw std::invalid_argument(at + ": rows of car " + quote(car) + " must be consecutive");
      if (out.size() >= kMaxTrainCars) throw std::invalid_argument(too_many_cars(file));
      out.push_back(FileCar{car, {}, std::nullopt});
    }
    if (++load_count > kMaxTrainLoads) throw std::invalid_argument(too_many_loads(file));
    TrainLoad t;
    t.x = number(col_x);
    t.force = number(col_f);
    if (col_p >= 0) t.pad_length = number(col_p);
    out.back().loads.push_back(t);
  }
  if (out.empty()) throw std::invalid_argument(file + ": no loads (a header and one row per load)");
  return out;
}

std::string read_train_file(const std::filesystem::path& path, const std::string& shown) {
  // As a job file (job.cpp load_job, bounded_file.h): without blocking, a regular file of a
  // bounded size, read at most that much.
  detail::BoundedFile f = detail::read_bounded_file(path.c_str(), kMaxTrainFileBytes);
  const std::string cannot = "cannot read train file " + shown + ": ";
  using detail::FileProblem;
  switch (f.problem) {
    case FileProblem::None: break;
    case FileProblem::Open:
      throw std::invalid_argument(cannot + (f.error == ENOENT ? std::string("no such file") : std::strerror(f.error)));
    case FileProblem::Stat:
    case FileProblem::Read: throw std::invalid_argument(cannot + std::strerror(f.error));
    case FileProblem::Directory: throw std::invalid_argument(cannot + "it is a directory");
    case FileProblem::NotRegular:
      throw std::invalid_argument(cannot + "not a regular file (a device, FIFO or socket)");
    case FileProblem::TooLarge: throw std::invalid_argument(cannot + "larger than 4 MiB");
  }
  std::string text = std::move(f.text);
  if (const std::size_t bad = bad_text_byte(text); bad != std::string::npos) {
    char buf[160];
    if (text[bad] == '\0')
      std::snprintf(buf, sizeof buf, "NUL byte: a train file is UTF-8 text");
    else
      std::snprintf(buf, sizeof buf, "byte 0x%02X is not UTF-8: a train file is UTF-8 text",
                    static_cast<unsigned>(static_cast<unsigned char>(text[bad])));
    throw std::invalid_argument(shown + ":" + line_column(text, bad) + ": " + buf);
  }
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);  // a UTF-8 byte order mark
  return text;
}

// Canonical text of a train from a file: positions shifted so that the first load is at 0.
std::string cars_json(const std::string& name, std::vector<FileCar> cars, const std::string& file) {
  double first = INFINITY;
  std::size_t count = 0;
  for (const FileCar& c : cars)
    for (const TrainLoad& l : c.loads) {
      first = std::min(first, l.x);
      ++count;
    }
  if (count > kMaxTrainLoads)
    throw std::invalid_argument(file + ": " + std::to_string(count) + " loads; at most 100000");
  Train check;
  check.name = name;
  for (FileCar& c : cars) {
    for (TrainLoad& l : c.loads) l.x -= first;
    check.cars.push_back(Car{c.name, c.loads, c.body});
  }
  try {
    check.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(file + ": " + e.what());
  }
  auto num = [](double v) { return detail::format_number(canonical_number(v)); };
  std::string out = "{\"name\":" + json_string(name) + ",\"cars\":[";
  for (std::size_t i = 0; i < check.cars.size(); ++i) {
    const Car& c = check.cars[i];
    out += i ? ",{" : "{";
    out += "\"name\":" + json_string(c.name) + ",\"loads\":[";
    for (std::size_t j = 0; j < c.loads.size(); ++j) {
      const TrainLoad& l = c.loads[j];
      out += (j ? ",[" : "[") + num(l.x) + "," + num(l.force) + "," + num(l.pad_length) + "]";
    }
    out += "]";
    if (c.body) {
      const CarBody& b = *c.body;
      out += ",\"body\":{\"mass\":" + num(b.mass) + ",\"pitch_inertia\":" + num(b.pitch_inertia) +
             ",\"unsprung_mass\":" + num(b.unsprung_mass) +
             ",\"secondary_stiffness\":" + num(b.secondary_stiffness) +
             ",\"secondary_damping\":" + num(b.secondary_damping) +
             ",\"primary_stiffness\":" + num(b.primary_stiffness) + "}";
    }
    out += "}";
  }
  return out + "]}";
}

}  // namespace

namespace detail {

std::string train_json(const YAML::Node& node, BareNumbers bare,
                       const std::filesystem::path& base_dir) {
  const std::string key = "train";
  if (node.IsScalar()) {
    const std::string name = node.Scalar();
    if (name == "HSLM-B") throw YamlValueError(key, kHslmBHelp, node.Mark());
    const auto& names = builtin_names();
    if (std::find(names.begin(), names.end(), name) != names.end()) return name;
    std::string message = "unknown train " + quote(name) +
                          "; expected HSLM-A1 ... HSLM-A10, {HSLM-B: {N: n, d: LENGTH}} or "
                          "{file: PATH}";
    const std::string guess = closest_match(name, names);
    if (!guess.empty()) message += " (did you mean " + quote(guess) + "?)";
    throw YamlValueError(key, message, node.Mark());
  }
  if (!node.IsMap() || node.size() != 1)
    throw YamlValueError(key,
                         "expected a train name (HSLM-A1 ... HSLM-A10), {HSLM-B: {N: n, d: "
                         "LENGTH}} or {file: PATH}, got " + node_kind(node),
                         node.Mark());
  const std::string kind = node.begin()->first.Scalar();
  const YAML::Node value = node.begin()->second;
  if (kind == "HSLM-B") {
    if (!value.IsMap() || !value["N"] || !value["d"] || value.size() != 2 ||
        !value["N"].IsScalar() || !value["d"].IsScalar())
      throw YamlValueError(key, "expected {HSLM-B: {N: n, d: LENGTH}}", value.Mark());
    double n = 0;
    try {
      n = number_from_text(key, value["N"].Scalar(), Quantity::Integer, bare);
    } catch (const UnitError& e) {
      throw YamlValueError(key, std::string("HSLM-B N: ") + e.what(), value["N"].Mark());
    }
    if (n < 1 || n != std::floor(n) || n > 1000)
      throw YamlValueError(key, "HSLM-B N must be a whole number from 1 to 1000", value["N"].Mark());
    double d = 0;
    try {
      d = number_from_text(key, value["d"].Scalar(), Quantity::Length, bare);
    } catch (const UnitError& e) {
      throw YamlValueError(key, std::string("HSLM-B d: ") + e.what(), value["d"].Mark());
    }
    if (!(d > 0)) throw YamlValueError(key, "HSLM-B d must be > 0 m", value["d"].Mark());
    return "{\"hslm-b\":{\"N\":" + format_number(n) + ",\"d\":" + format_number(d) + "}}";
  }
  if (kind != "file")
    throw YamlValueError(key, "unknown key " + quote(kind) + " of a train; expected file or HSLM-B",
                         node.begin()->first.Mark());
  if (!value.IsScalar() || value.Scalar().empty())
    throw YamlValueError(key, "file: expected the path of a YAML or CSV train file", value.Mark());
  const std::string shown = value.Scalar();
  const std::filesystem::path path = std::filesystem::path(shown).is_absolute()
                                         ? std::filesystem::path(shown)
                                         : base_dir / shown;
  try {
    const std::string text = read_train_file(path, shown);
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    std::string name = path.stem().string();
    std::vector<FileCar> cars;
    if (ext == ".csv") {
      cars = cars_from_csv(text, bare, shown);
    } else if (ext == ".yaml" || ext == ".yml") {
      YAML::Node root;
      try {
        const std::vector<YAML::Node> docs = YAML::LoadAll(text);
        if (docs.size() > 1)
          throw std::invalid_argument(where(shown, docs[1].Mark()) + ": a second YAML document: a "
                                      "train file holds one document");
        if (!docs.empty()) root = docs.front();
      } catch (const YAML::Exception& e) {
        throw std::invalid_argument(where(shown, e.mark) + ": " + e.msg);
      }
      cars = cars_from_yaml(root, bare, shown, name);
    } else {
      throw std::invalid_argument("train file " + shown + ": expected a .yaml, .yml or .csv file");
    }
    return cars_json(name, std::move(cars), shown);
  } catch (const std::invalid_argument& e) {
    throw YamlValueError(key, e.what(), value.Mark());
  } catch (const YAML::Exception& e) {
    throw YamlValueError(key, shown + ": " + e.msg, value.Mark());
  }
}

}  // namespace detail

Train train_from_param(const std::string& canonical_value, double span_length) {
  const std::string& v = canonical_value;
  if (v.rfind("HSLM-A", 0) == 0) {
    const std::string digits = v.substr(6);
    if (digits.empty() || digits.size() > 2 ||
        !std::all_of(digits.begin(), digits.end(), [](unsigned char c) { return std::isdigit(c); }))
      throw std::invalid_argument("unknown train " + quote(v));
    return hslm_a(std::stoi(digits));
  }
  if (v == "HSLM-B") return hslm_b(span_length);
  if (v.empty() || v.front() != '{') throw std::invalid_argument("unknown train " + quote(v));
  YAML::Node root;
  try {
    root = YAML::Load(v);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("train: cannot read " + quote(v) + ": " + e.msg);
  }
  try {
    if (const YAML::Node b = root["hslm-b"]) return hslm_b(static_cast<int>(b["N"].as<double>()), b["d"].as<double>());
    Train t;
    t.name = root["name"] ? root["name"].as<std::string>() : std::string("train");
    for (const auto& c : root["cars"]) {
      Car car;
      car.name = c["name"].as<std::string>();
      for (const auto& l : c["loads"])
        car.loads.push_back(TrainLoad{l[0].as<double>(), l[1].as<double>(), l[2].as<double>()});
      if (const YAML::Node b = c["body"]) {
        CarBody body;
        body.mass = b["mass"].as<double>();
        body.pitch_inertia = b["pitch_inertia"].as<double>();
        body.unsprung_mass = b["unsprung_mass"].as<double>();
        body.secondary_stiffness = b["secondary_stiffness"].as<double>();
        body.secondary_damping = b["secondary_damping"].as<double>();
        body.primary_stiffness = b["primary_stiffness"].as<double>();
        car.body = body;
      }
      t.cars.push_back(std::move(car));
    }
    t.validate();
    return t;
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("train: malformed canonical value " + quote(v) + ": " + e.msg);
  }
}

std::optional<Train> train_of_case(const ParamSet& params) {
  const double span = find_number(params, "span_length").value_or(NAN);
  if (params.count("train") > 0) return train_from_param(get_text(params, "train"), span);
  if (params.count("cars") == 0) return std::nullopt;
  const int n = get_int(params, "cars");
  if (!(span > 0))
    throw std::invalid_argument("cars: needs span_length (car positions are lengths)");
  const double spacing = find_number(params, "car_spacing").value_or(0.0);
  const double la = find_number(params, "attachment_length")
                        .value_or(find_number(params, "La").value_or(0.0) * span);
  const double lp =
      find_number(params, "pad_length").value_or(find_number(params, "Lp").value_or(0.0) * span);
  const double weight = find_number(params, "weight").value_or(1.0);
  return identical_cars(n, spacing, weight, la, lp);
}

}  // namespace guideway
