// The parameter catalogue, defaults and cross-key rules (params.h), and the conversion of YAML
// values to canonical values shared with the job reader (param_yaml.h).
//
// Symbols follow seed Table 2.1 (physics.md section 1). Dimensional keys are checked and kept in
// SI here; their conversion to the nondimensional groups happens once, in study.cpp.
#include "guideway/params.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include "param_yaml.h"

namespace guideway {

namespace {

constexpr double kInf = 1e300;

ParamInfo entry(std::string name, Quantity q, unsigned studies, std::string description,
                double min = -kInf, bool min_inclusive = true, double max = kInf,
                bool max_inclusive = true, std::vector<std::string> choices = {}) {
  ParamInfo p;
  p.name = std::move(name);
  p.quantity = q;
  p.studies = studies;
  p.description = std::move(description);
  p.min = min;
  p.min_inclusive = min_inclusive;
  p.max = max;
  p.max_inclusive = max_inclusive;
  p.choices = std::move(choices);
  return p;
}

const std::vector<std::string> kSectionNames{"twin_i_beam", "box", "single_i"};
const std::vector<std::string> kComfortNames{"dot-tlv-1975", "iso2631-1974-reduced-comfort"};

std::vector<ParamInfo> build_catalogue() {
  using Q = Quantity;
  const unsigned R = kResponse, D = kDesign, B = kBothStudies;
  return {
      // Nondimensional groups (seed Table 2.1).
      entry("k", Q::Integer, B, "spans per continuous unit (1 = single span)", 1, true, 20),
      entry("modes", Q::Integer, B, "beam modes per unit (default k: one band)", 1),
      entry("Vc", Q::Dimensionless, R, "crossing frequency ratio v / (l_s f*)", 0, false),
      entry("La", Q::Dimensionless, R, "suspension separation ratio l_a / l_s (default 0)", 0),
      entry("Lp", Q::Dimensionless, R, "pad length ratio l_p / l_s (default 0)", 0),
      entry("xi_m", Q::Dimensionless, B, "span modal damping ratio, every mode (default 0)", 0, true,
            1, false),
      entry("Omega", Q::Dimensionless, R, "span to vehicle frequency ratio f* / f_v", 0, false),
      entry("M", Q::Dimensionless, R, "vehicle to span mass ratio (m_v + m_u) / (rho a l_s)", 0),
      entry("K", Q::Dimensionless, B, "primary to secondary stiffness ratio k_sr / k_b (default 10)",
            0, false),
      entry("Mu", Q::Dimensionless, B, "unsprung to sprung mass ratio m_u / m_v (default 0)", 0),
      entry("Iv", Q::Dimensionless, B,
            "pitch inertia ratio I_v / (m_v l_a^2 / 12) (default 1: body uniform over l_a)", 0,
            false),
      entry("xi_v", Q::Dimensionless, B, "vehicle suspension damping ratio (default 0.25)", 0),
      entry("camber", Q::Dimensionless, B,
            "cosine camber amplitude at mid-span, in units of y* (default 0)"),
      entry("harmonics", Q::Integer, B, "Fourier terms of the suspension deflections (default 2k)",
            1, true, 500),
      // Dimensional alternatives.
      entry("speed", Q::Speed, B, "vehicle speed v", 0, false),
      entry("span_length", Q::Length, B, "span length l_s", 0, false),
      entry("weight", Q::Force, B, "vehicle weight W = (m_v + m_u) g", 0, false),
      entry("pad_length", Q::Length, B, "pad length l_p (design default 0)", 0),
      entry("attachment_length", Q::Length, B,
            "distance l_a between front and rear suspension (design default 0)", 0),
      entry("fv", Q::Frequency, B, "vehicle heave natural frequency f_v (secondary springs)", 0,
            false),
      entry("EI", Q::FlexuralRigidity, R, "span flexural rigidity (with mass_per_length)", 0, false),
      entry("mass_per_length", Q::MassPerLength, R, "span mass per unit length rho a (with EI)", 0,
            false),
      entry("height", Q::Length, R,
            "span section height: EI and mass_per_length follow from section, E and density", 0,
            false),
      entry("section", Q::Text, B,
            "section family: twin_i_beam (seed Fig. 4.3), box, single_i, {table: [[h, I, area], "
            "...]} or {family: NAME, <dimension>: <length>, ...} (default twin_i_beam)",
            -kInf, true, kInf, true, kSectionNames),
      entry("E", Q::Pressure, B, "elastic modulus of the span material (default 5e6 psi)", 0, false),
      entry("density", Q::Density, B,
            "mass density, or weight density by its unit (kN/m^3), of the span material (default "
            "150 lb/ft^3)",
            0, false),
      // Design study.
      entry("comfort", Q::Text, D,
            "ride comfort specification: dot-tlv-1975 (seed Fig. 4.1), "
            "iso2631-1974-reduced-comfort, or {table: [[frequency, rms acceleration], ...]} "
            "(default dot-tlv-1975)",
            -kInf, true, kInf, true, kComfortNames),
      entry("comfort_scale", Q::Dimensionless, D, "multiplies the permissible rms levels (default 1)",
            0, false),
      entry("camber_min", Q::Dimensionless, D, "lowest camber (units of y*) the design must tolerate"),
      entry("camber_max", Q::Dimensionless, D, "highest camber (units of y*) the design must tolerate"),
      entry("check_speeds", Q::Speed, D,
            "lower speeds at which the design is also checked (seed Fig. 4.4): a list, {from, to, "
            "step} or {linspace: [a, b, n]}"),
      entry("peak_limit", Q::Acceleration, D, "limit on the peak body acceleration (optional)", 0,
            false),
      entry("stress_from", Q::Text, D,
            "moment behind the design stress: moment (governing |M| anywhere on the unit, "
            "default), midspan_moment (mid-span, during the passage) or deflection (the report's "
            "pi^2 E c y_m / l_s^2)",
            -kInf, true, kInf, true, {"moment", "midspan_moment", "deflection"}),
      entry("vc_min", Q::Dimensionless, D, "lower end of the Vc bracket of the design iteration "
            "(default 0.05)", 0, false),
      entry("vc_max", Q::Dimensionless, D, "upper end of the Vc bracket of the design iteration "
            "(default 4)", 0, false),
      // Model settings.
      entry("steps_per_span", Q::Integer, B, "time steps per span crossing (default 256)", 16, true,
            65536),
      entry("frame", Q::Text, R,
            "frame of the Fourier series: common (both pads as functions of the front position, "
            "Appendix F) or rear (default common)",
            -kInf, true, kInf, true, {"common", "rear"}),
      entry("force_threshold", Q::Dimensionless, B,
            "force variation above which the partially coupled model is flagged (default 0.15, "
            "seed 3.5)",
            0, false),
      entry("max_crossings", Q::Integer, B,
            "span crossings allowed to reach the periodic steady state (default 60)", 2, true,
            10000),
      entry("steady_tol", Q::Dimensionless, B, "relative tolerance of the steady state (default 1e-4)",
            0, false),
      // The whole guideway (issue 10).
      entry("stations", Q::Integer, R,
            "stations per span for the envelopes along the unit, supports included (default 20)", 1,
            true, 1000),
      entry("headway", Q::Length, R,
            "distance between successive vehicles (front to front): the free vibration after a "
            "vehicle counts until the next arrives (default: until it has decayed)",
            0, false),
  };
}

std::string fmt_g(double x) {
  if (x == 0.0) x = 0.0;  // -0 -> 0
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

std::string with_unit(double x, Quantity q) {
  const std::string_view u = si_unit(q);
  if (u.empty() || u == "1") return fmt_g(x);
  return fmt_g(x) + " " + std::string(u);
}

std::string quote(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  out.push_back('"');
  out.append(s);
  out.push_back('"');
  return out;
}

std::string list_names(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
    out += names[i];
  }
  return out;
}

// Optimal-string-alignment distance (Levenshtein plus adjacent transpositions), ignoring case:
// "spn_length" -> "span_length" and "lsit" -> "list" are both 1.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  auto eq = [](char x, char y) {
    return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
  };
  const std::size_t w = b.size() + 1;
  std::vector<std::size_t> d((a.size() + 1) * w);
  for (std::size_t i = 0; i <= a.size(); ++i) d[i * w] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = eq(a[i - 1], b[j - 1]) ? 0 : 1;
      std::size_t v = std::min({d[(i - 1) * w + j] + 1, d[i * w + j - 1] + 1,
                                d[(i - 1) * w + j - 1] + cost});
      if (i > 1 && j > 1 && eq(a[i - 1], b[j - 2]) && eq(a[i - 2], b[j - 1]))
        v = std::min(v, d[(i - 2) * w + j - 2] + 1);
      d[i * w + j] = v;
    }
  }
  return d[a.size() * w + b.size()];
}

const char* study_name(unsigned mask) {
  return mask == kResponse ? "response" : mask == kDesign ? "design" : "response and design";
}

unsigned study_mask(std::string_view study) {
  if (study == "response") return kResponse;
  if (study == "design") return kDesign;
  return 0;
}

bool structured_key(std::string_view name) {
  return name == "section" || name == "comfort" || name == "check_speeds";
}

// ---- structured values -------------------------------------------------------------------

using detail::YamlValueError;

double scalar_number(const std::string& key, const YAML::Node& node, Quantity q, double min,
                     bool min_inclusive, const std::string& what) {
  if (!node.IsScalar())
    throw YamlValueError(key, what + ": expected " + std::string(quantity_name(q)) + ", got " +
                                  detail::node_kind(node),
                         node.Mark());
  double v = 0.0;
  try {
    v = parse_quantity(node.Scalar(), q);
  } catch (const UnitError& e) {
    throw YamlValueError(key, what + ": " + e.what(), node.Mark());
  }
  if (min_inclusive ? v < min : v <= min)
    throw YamlValueError(key, what + " must be " + (min_inclusive ? ">= " : "> ") +
                                  with_unit(min, q) + ", got " + quote(node.Scalar()),
                         node.Mark());
  return v;
}

std::string speeds_json(const std::string& key, const YAML::Node& node) {
  std::vector<double> speeds;
  if (node.IsScalar()) {
    speeds.push_back(scalar_number(key, node, Quantity::Speed, 0, false, "speed"));
  } else if (node.IsSequence()) {
    if (node.size() == 0) throw YamlValueError(key, "empty list of speeds", node.Mark());
    for (const auto& item : node)
      speeds.push_back(scalar_number(key, item, Quantity::Speed, 0, false, "speed"));
  } else if (detail::is_range(node)) {
    speeds = detail::expand_range(key, Quantity::Speed, node);
    for (double s : speeds)
      if (s <= 0)
        throw YamlValueError(key, "speeds must be > 0 m/s, got " + with_unit(s, Quantity::Speed),
                             node.Mark());
  } else {
    throw YamlValueError(key,
                         "expected a list of speeds, {from, to, step} or {linspace: [a, b, n]}, got " +
                             detail::node_kind(node),
                         node.Mark());
  }
  std::string out = "[";
  for (std::size_t i = 0; i < speeds.size(); ++i)
    { if (i) out += ','; out += detail::format_number(speeds[i]); }
  return out + "]";
}

// {table: [[c0, c1, ...], ...]} with one quantity per column, every entry > 0, first column
// strictly increasing, at least two rows.
std::string table_json(const std::string& key, const YAML::Node& table,
                       const std::vector<std::pair<Quantity, std::string>>& columns) {
  if (!table.IsSequence() || table.size() < 2)
    throw YamlValueError(key, "a table is a list of at least two rows [" + [&] {
      std::string s;
      for (std::size_t i = 0; i < columns.size(); ++i) { if (i) s += ", "; s += columns[i].second; }
      return s;
    }() + "], got " + detail::node_kind(table), table.Mark());
  std::string out = "{\"table\":[";
  double previous = -std::numeric_limits<double>::infinity();
  std::size_t r = 0;
  for (const auto& row : table) {
    if (!row.IsSequence() || row.size() != columns.size())
      throw YamlValueError(key, "table row " + std::to_string(r + 1) + ": expected " +
                                    std::to_string(columns.size()) + " entries, got " +
                                    detail::node_kind(row),
                           row.Mark());
    out += r ? ",[" : "[";
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const double v = scalar_number(key, row[c], columns[c].first, 0, false,
                                     "table row " + std::to_string(r + 1) + " " + columns[c].second);
      if (c == 0) {
        if (v <= previous)
          throw YamlValueError(key, "table rows must be in increasing " + columns[0].second +
                                        " (row " + std::to_string(r + 1) + ")",
                               row[c].Mark());
        previous = v;
      }
      if (c) out += ',';
      out += detail::format_number(v);
    }
    out += "]";
    ++r;
  }
  return out + "]}";
}

std::string named_or_table(const ParamInfo& info, const YAML::Node& node) {
  const std::string& key = info.name;
  if (node.IsScalar()) {
    const std::string& name = node.Scalar();
    if (std::find(info.choices.begin(), info.choices.end(), name) == info.choices.end())
      throw YamlValueError(key, "unknown " + key + " " + quote(name) + "; expected " +
                                    list_names(info.choices) + " or {table: ...}",
                           node.Mark());
    return name;
  }
  if (!node.IsMap())
    throw YamlValueError(key, "expected a name (" + list_names(info.choices) +
                                  ") or a mapping such as {table: ...}, got " + detail::node_kind(node),
                         node.Mark());
  if (key == "comfort") {
    for (const auto& kv : node)
      if (kv.first.Scalar() != "table")
        throw YamlValueError(key, "unknown key " + quote(kv.first.Scalar()) +
                                      " in a comfort specification; expected {table: [[frequency, "
                                      "rms acceleration], ...]}",
                             kv.first.Mark());
    if (!node["table"]) throw YamlValueError(key, "expected {table: [[frequency, rms], ...]}", node.Mark());
    return table_json(key, node["table"], {{Quantity::Frequency, "frequency"},
                                           {Quantity::Acceleration, "rms acceleration"}});
  }
  // section
  if (node["table"]) {
    if (node.size() != 1)
      throw YamlValueError(key, "a section table stands alone: {table: [[height, I, area], ...]}",
                           node.Mark());
    return table_json(key, node["table"], {{Quantity::Length, "height"},
                                           {Quantity::SecondMoment, "I"},
                                           {Quantity::Area, "area"}});
  }
  if (!node["family"])
    throw YamlValueError(key,
                         "expected {table: [[height, I, area], ...]} or {family: NAME, "
                         "<dimension>: <length>, ...}",
                         node.Mark());
  const YAML::Node family = node["family"];
  if (!family.IsScalar() ||
      std::find(info.choices.begin(), info.choices.end(), family.Scalar()) == info.choices.end())
    throw YamlValueError(key, "family must be " + list_names(info.choices), family.Mark());
  std::map<std::string, double> dims;
  for (const auto& kv : node) {
    const std::string& name = kv.first.Scalar();
    if (name == "family") continue;
    if (name.empty() || !std::all_of(name.begin(), name.end(), [](char ch) {
          return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
        }))
      throw YamlValueError(key, "section dimension names are letters, digits and _, got " +
                                    quote(name),
                           kv.first.Mark());
    dims[name] = scalar_number(key, kv.second, Quantity::Length, 0, true, "section " + name);
  }
  std::string out = "{\"family\":\"" + family.Scalar() + "\"";
  for (const auto& [name, v] : dims) out += ",\"" + name + "\":" + detail::format_number(v);
  return out + "}";
}

// ---- cross-key rules -----------------------------------------------------------------------

struct Checker {
  const ParamSet& given;
  std::vector<ParamError> problems;
  bool has(std::string_view key) const { return given.find(key) != given.end(); }
  void add(const std::string& key, const std::string& message) { problems.emplace_back(key, message); }
  void needs(const std::string& key, const std::string& other, const std::string& why) {
    if (has(key) && !has(other)) add(other, "missing: " + key + " needs " + other + " " + why);
  }
  void exclusive(const std::string& a, const std::string& b, const std::string& what) {
    if (has(a) && has(b)) add(b, "give " + a + " or " + b + ", not both (" + what + ")");
  }
};

void put_default(ParamSet& out, const std::string& key, ParamValue value) {
  if (out.find(key) == out.end()) out.emplace(key, std::move(value));
}

}  // namespace

// ---- detail (param_yaml.h) -----------------------------------------------------------------

namespace detail {

bool is_structured(const ParamInfo& info) { return structured_key(info.name); }

std::string format_number(double x) {
  if (x == 0.0) x = 0.0;
  // Shortest text that reads back to the same double (std::to_chars): exact like %.17g, and
  // "40.2336" rather than "40.233600000000003".
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, result.ptr);
}

std::string node_kind(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Scalar: return quote(node.Scalar());
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Undefined: return "nothing";
  }
  return "a value";
}

std::string closest_match(std::string_view name, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(name, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  const std::size_t allowed = std::max<std::size_t>(1, std::min(name.size(), best.size()) / 3);
  return best_d <= allowed ? best : std::string();
}

const ParamInfo& lookup_for_study(std::string_view key, std::string_view study) {
  const ParamInfo* info = find_parameter(key);
  if (info == nullptr) {
    std::vector<std::string> names;
    for (const auto& p : parameter_catalogue()) names.push_back(p.name);
    std::string message = "unknown parameter " + quote(key);
    const std::string guess = closest_match(key, names);
    if (!guess.empty()) message += "; did you mean " + quote(guess) + "?";
    throw ParamError(std::string(key), message);
  }
  const unsigned mask = study_mask(study);
  if (mask != 0 && (info->studies & mask) == 0)
    throw ParamError(std::string(key), quote(key) + " is a " + study_name(info->studies) +
                                           "-study parameter; this is a " + std::string(study) +
                                           " study");
  return *info;
}

bool is_range(const YAML::Node& node) {
  return node.IsMap() && (node["from"] || node["to"] || node["step"] || node["linspace"]);
}

std::vector<double> expand_range(const std::string& key, Quantity q, const YAML::Node& node) {
  constexpr std::size_t kMaxValues = 1000000;
  if (node["linspace"]) {
    for (const auto& kv : node)
      if (kv.first.Scalar() != "linspace")
        throw YamlValueError(key, "unexpected key " + quote(kv.first.Scalar()) +
                                      " next to linspace; expected {linspace: [a, b, n]}",
                             kv.first.Mark());
    const YAML::Node l = node["linspace"];
    if (!l.IsSequence() || l.size() != 3)
      throw YamlValueError(key, "expected {linspace: [a, b, n]}, got linspace: " + node_kind(l),
                           l.Mark());
    const double a = scalar_number(key, l[0], q, -kInf, true, "linspace start");
    const double b = scalar_number(key, l[1], q, -kInf, true, "linspace end");
    const double n = scalar_number(key, l[2], Quantity::Integer, 1, true, "linspace count");
    if (n > static_cast<double>(kMaxValues))
      throw YamlValueError(key, "linspace count is at most 1000000", l[2].Mark());
    const auto count = static_cast<std::size_t>(n);
    std::vector<double> out(count);
    for (std::size_t i = 0; i < count; ++i)
      out[i] = count == 1 ? a
               : i + 1 == count
                   ? b
                   : a + (b - a) * static_cast<double>(i) / static_cast<double>(count - 1);
    return out;
  }
  for (const auto& kv : node) {
    const std::string& k = kv.first.Scalar();
    if (k != "from" && k != "to" && k != "step")
      throw YamlValueError(key, "unexpected key " + quote(k) + " in a range; expected {from, to, step}",
                           kv.first.Mark());
  }
  for (const char* part : {"from", "to", "step"})
    if (!node[part])
      throw YamlValueError(key, std::string("a range needs from, to and step; ") + part +
                                    " is missing",
                           node.Mark());
  const double from = scalar_number(key, node["from"], q, -kInf, true, "from");
  const double to = scalar_number(key, node["to"], q, -kInf, true, "to");
  const double step = scalar_number(key, node["step"], q, -kInf, true, "step");
  if (step == 0.0) throw YamlValueError(key, "step must not be zero", node["step"].Mark());
  const double ratio = (to - from) / step;
  if (ratio < -1e-9)
    throw YamlValueError(key, "empty range: from " + with_unit(from, q) + " to " + with_unit(to, q) +
                                  " in steps of " + with_unit(step, q) + " gives no value",
                         node.Mark());
  const double n = std::floor(ratio + 1e-9) + 1.0;
  if (n > static_cast<double>(kMaxValues))
    throw YamlValueError(key, "range gives " + fmt_g(n) + " values; at most 1000000", node.Mark());
  const auto count = static_cast<std::size_t>(n);
  std::vector<double> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    out[i] = from + static_cast<double>(i) * step;
    if (std::abs(out[i] - to) <= 1e-9 * std::abs(step)) out[i] = to;
  }
  return out;
}

ParamValue value_from_yaml(const ParamInfo& info, const YAML::Node& node) {
  const std::string& key = info.name;
  ParamValue value;
  if (info.name == "check_speeds") {
    value = speeds_json(key, node);
  } else if (is_structured(info)) {
    value = named_or_table(info, node);
  } else if (!node.IsScalar()) {
    throw YamlValueError(key, "expected " + std::string(quantity_name(info.quantity)) +
                                  (info.quantity == Quantity::Text ? "" : " (a number or a string with a unit)") +
                                  ", got " + node_kind(node),
                         node.Mark());
  } else if (info.quantity == Quantity::Text) {
    value = node.Scalar();
  } else {
    try {
      value = parse_quantity(node.Scalar(), info.quantity);
    } catch (const UnitError& e) {
      throw YamlValueError(key, e.what(), node.Mark());
    }
  }
  try {
    check_parameter(info, value);
  } catch (const ParamError& e) {
    throw YamlValueError(key, e.what(), node.Mark());
  }
  return value;
}

}  // namespace detail

// ---- public interface ----------------------------------------------------------------------

const std::vector<ParamInfo>& parameter_catalogue() {
  static const std::vector<ParamInfo> catalogue = build_catalogue();
  return catalogue;
}

const ParamInfo* find_parameter(std::string_view name) {
  for (const auto& p : parameter_catalogue())
    if (p.name == name) return &p;
  return nullptr;
}

void check_parameter(const ParamInfo& info, const ParamValue& value) {
  const std::string& key = info.name;
  if (info.quantity == Quantity::Text || structured_key(key)) {
    const auto* text = std::get_if<std::string>(&value);
    if (text == nullptr)
      throw ParamError(key, key + ": expected " +
                                (info.choices.empty() ? std::string("a structured value")
                                                      : "a name (" + list_names(info.choices) + ")") +
                                ", got the number " + fmt_g(std::get<double>(value)));
    const bool json = !text->empty() && (text->front() == '{' || text->front() == '[');
    if (key == "check_speeds") {
      if (!json || text->front() != '[')
        throw ParamError(key, key + ": expected a list of speeds, got " + quote(*text));
      return;
    }
    if (json && structured_key(key)) return;  // produced by value_from_yaml
    if (std::find(info.choices.begin(), info.choices.end(), *text) == info.choices.end())
      throw ParamError(key, key + ": expected " + list_names(info.choices) + ", got " + quote(*text));
    return;
  }
  const auto* number = std::get_if<double>(&value);
  if (number == nullptr)
    throw ParamError(key, key + ": expected " + std::string(quantity_name(info.quantity)) +
                              ", got the text " + quote(std::get<std::string>(value)));
  const double v = *number;
  if (!std::isfinite(v)) throw ParamError(key, key + ": expected a finite number, got " + fmt_g(v));
  if (info.quantity == Quantity::Integer && v != std::floor(v))
    throw ParamError(key, key + ": expected a whole number, got " + fmt_g(v));
  const bool below = info.min_inclusive ? v < info.min : v <= info.min;
  const bool above = info.max_inclusive ? v > info.max : v >= info.max;
  if (below || above) {
    std::string rule;
    const bool has_min = info.min > -kInf, has_max = info.max < kInf;
    if (has_min && has_max)
      rule = "be in " + std::string(info.min_inclusive ? "[" : "(") + fmt_g(info.min) + ", " +
             fmt_g(info.max) + (info.max_inclusive ? "]" : ")");
    else if (has_min)
      rule = std::string("be ") + (info.min_inclusive ? ">= " : "> ") + with_unit(info.min, info.quantity);
    else
      rule = std::string("be ") + (info.max_inclusive ? "<= " : "< ") + with_unit(info.max, info.quantity);
    throw ParamError(key, key + " must " + rule + ", got " + with_unit(v, info.quantity));
  }
}

std::vector<ParamError> parameter_problems(std::string_view study, std::string_view solver,
                                           const ParamSet& given) {
  std::vector<ParamError> problems;
  const unsigned mask = study_mask(study);
  if (mask == 0) {
    problems.emplace_back("study", "study must be response or design, got " + quote(study));
    return problems;
  }
  if (solver != "partial" && solver != "coupled" && solver != "auto")
    problems.emplace_back("solver", "solver must be partial, coupled or auto, got " + quote(solver));
  for (const auto& [key, value] : given) {
    try {
      check_parameter(detail::lookup_for_study(key, study), value);
    } catch (const ParamError& e) {
      problems.push_back(e);
    }
  }
  Checker c{given, {}};
  if (mask == kResponse) {
    c.exclusive("Vc", "speed", "the crossing frequency ratio follows from speed");
    if (!c.has("Vc") && !c.has("speed"))
      c.add("Vc", "missing: a response study needs Vc (crossing frequency ratio) or speed (with "
                  "span_length and EI + mass_per_length or height)");
    const bool beam = c.has("EI") && c.has("mass_per_length");
    if (c.has("height") && (c.has("EI") || c.has("mass_per_length")))
      c.add(c.has("EI") ? "EI" : "mass_per_length",
            "give either height (EI and mass_per_length follow from section, E and density) or EI "
            "and mass_per_length, not both");
    else if (c.has("EI") != c.has("mass_per_length"))
      c.add(c.has("EI") ? "mass_per_length" : "EI", "missing: EI and mass_per_length go together");
    const bool span = beam || c.has("height");
    if (c.has("speed")) {
      c.needs("speed", "span_length", "to compute Vc");
      if (!span && c.has("EI") == c.has("mass_per_length"))
        c.add("speed", "speed needs the span's frequency to compute Vc: give EI and "
                       "mass_per_length, or height");
    }
    c.exclusive("La", "attachment_length", "La = attachment_length / span_length");
    c.needs("attachment_length", "span_length", "to compute La");
    c.exclusive("Lp", "pad_length", "Lp = pad_length / span_length");
    c.needs("pad_length", "span_length", "to compute Lp");
    c.exclusive("Omega", "fv", "Omega = f* / fv");
    if (c.has("fv")) {
      c.needs("fv", "span_length", "to compute Omega");
      if (!span && c.has("EI") == c.has("mass_per_length"))
        c.add("fv", "fv needs the span's frequency to compute Omega: give EI and mass_per_length, "
                    "or height");
    }
    c.exclusive("M", "weight", "M = weight / (g mass_per_length span_length)");
    if (c.has("weight")) {
      c.needs("weight", "span_length", "to compute M");
      if (!c.has("mass_per_length") && !c.has("height"))
        c.add("weight", "weight needs the span's mass per length to compute M: give "
                        "mass_per_length, or height");
    }
    for (const char* key : {"section", "E", "density"})
      if (c.has(key) && !c.has("height"))
        c.add(key, std::string(key) + " is used only to derive the span from height; give height, "
                                      "or remove " + key);
  } else {
    for (const char* key : {"weight", "speed", "span_length", "fv"})
      if (!c.has(key))
        c.add(key, std::string("missing: a design study needs ") + key +
                       " (required: weight, speed, span_length, fv)");
    if (c.has("camber_min") != c.has("camber_max"))
      c.add(c.has("camber_min") ? "camber_max" : "camber_min",
            "missing: camber_min and camber_max go together");
  }
  problems.insert(problems.end(), c.problems.begin(), c.problems.end());
  if (!problems.empty()) return problems;

  // Relations between values, once every value is individually valid.
  auto num = [&given](const char* key) { return std::get<double>(given.find(key)->second); };
  if (mask == kDesign) {
    if (c.has("camber_min") && num("camber_min") > num("camber_max"))
      problems.emplace_back("camber_min", "camber_min (" + fmt_g(num("camber_min")) +
                                              ") must not exceed camber_max (" +
                                              fmt_g(num("camber_max")) + ")");
    const double lo = c.has("vc_min") ? num("vc_min") : 0.05;
    const double hi = c.has("vc_max") ? num("vc_max") : 4.0;
    if (lo >= hi)
      problems.emplace_back(c.has("vc_min") ? "vc_min" : "vc_max",
                            "vc_min (" + fmt_g(lo) + ") must be below vc_max (" + fmt_g(hi) + ")");
  }
  return problems;
}

ParamSet complete_parameters(std::string_view study, std::string_view solver, const ParamSet& given) {
  const std::vector<ParamError> problems = parameter_problems(study, solver, given);
  if (!problems.empty()) throw problems.front();
  ParamSet out = given;
  const double k = out.count("k") ? std::get<double>(out.find("k")->second) : 1.0;
  put_default(out, "k", 1.0);
  put_default(out, "modes", k);
  put_default(out, "harmonics", 2.0 * k);
  put_default(out, "xi_m", 0.0);
  put_default(out, "K", 10.0);
  put_default(out, "Mu", 0.0);
  put_default(out, "Iv", 1.0);
  put_default(out, "xi_v", 0.25);
  put_default(out, "camber", 0.0);
  put_default(out, "steps_per_span", 256.0);
  put_default(out, "force_threshold", 0.15);
  put_default(out, "max_crossings", 60.0);
  put_default(out, "steady_tol", 1e-4);
  if (study != "design") put_default(out, "stations", 20.0);
  const bool design = study == "design";
  const bool derive_span = design || out.count("height") > 0;
  if (derive_span) {
    put_default(out, "section", std::string("twin_i_beam"));
    put_default(out, "E", parse_quantity("5e6 psi", Quantity::Pressure));
    put_default(out, "density", parse_quantity("150 lb/ft^3", Quantity::Density));
  }
  if (design) {
    put_default(out, "pad_length", 0.0);
    put_default(out, "attachment_length", 0.0);
    put_default(out, "comfort", std::string("dot-tlv-1975"));
    put_default(out, "comfort_scale", 1.0);
    put_default(out, "vc_min", 0.05);
    put_default(out, "vc_max", 4.0);
  } else {
    if (!out.count("attachment_length")) put_default(out, "La", 0.0);
    if (!out.count("pad_length")) put_default(out, "Lp", 0.0);
    put_default(out, "frame", std::string("common"));
  }
  return out;
}

ParamValue parse_parameter_value(std::string_view key, const std::string& text) {
  const ParamInfo* info = find_parameter(key);
  if (info == nullptr) detail::lookup_for_study(key, "");  // throws with a suggestion
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ParamError(std::string(key), std::string(key) + ": cannot read " + quote(text) + ": " + e.msg);
  }
  try {
    return detail::value_from_yaml(*info, node);
  } catch (const detail::YamlValueError& e) {
    throw ParamError(std::string(key), e.what());
  }
}

std::string canonical_text(const ParamValue& value) {
  if (const auto* d = std::get_if<double>(&value)) return detail::format_number(*d);
  return std::get<std::string>(value);
}

double get_number(const ParamSet& params, std::string_view key) {
  const auto it = params.find(key);
  if (it == params.end()) throw ParamError(std::string(key), "missing parameter " + quote(key));
  const auto* d = std::get_if<double>(&it->second);
  if (d == nullptr)
    throw ParamError(std::string(key), quote(key) + " is a name (" + std::get<std::string>(it->second) +
                                           "), not a number");
  return *d;
}

int get_int(const ParamSet& params, std::string_view key) {
  const double v = get_number(params, key);
  if (v != std::floor(v) || std::abs(v) > 2e9)
    throw ParamError(std::string(key), quote(key) + " must be a whole number, got " + fmt_g(v));
  return static_cast<int>(v);
}

const std::string& get_text(const ParamSet& params, std::string_view key) {
  const auto it = params.find(key);
  if (it == params.end()) throw ParamError(std::string(key), "missing parameter " + quote(key));
  const auto* s = std::get_if<std::string>(&it->second);
  if (s == nullptr)
    throw ParamError(std::string(key), quote(key) + " is a number (" + fmt_g(std::get<double>(it->second)) +
                                           "), not a name");
  return *s;
}

std::optional<double> find_number(const ParamSet& params, std::string_view key) {
  const auto it = params.find(key);
  if (it == params.end()) return std::nullopt;
  const auto* d = std::get_if<double>(&it->second);
  if (d == nullptr) return std::nullopt;
  return *d;
}

}  // namespace guideway
