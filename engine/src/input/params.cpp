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
#include <cstdlib>
#include <limits>
#include <set>

#include "guideway/eurocode.h"
#include "case_rules.h"
#include "param_yaml.h"
#include "text_quote.h"
#include "train_yaml.h"

namespace guideway {

namespace {

constexpr double kInf = 1e300;

ParamInfo also_time(ParamInfo p) {
  p.also = Quantity::Time;
  return p;
}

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

// Attaches a default: a number or name in canonical form, shown as `text` in the docs.
ParamInfo with_default(ParamInfo p, DefaultWhen when, ParamValue value, std::string text = {},
                       std::string unless = {}) {
  if (const double* d = std::get_if<double>(&value)) value = canonical_number(*d);
  p.default_when = when;
  p.default_text = !text.empty() ? std::move(text)
                   : std::holds_alternative<double>(value) ? display_number(std::get<double>(value))
                                                           : std::get<std::string>(value);
  p.default_value = std::move(value);
  p.default_unless = std::move(unless);
  return p;
}

// A default computed from k (modes = k, harmonics = 2k).
ParamInfo with_rule(ParamInfo p, std::string rule) {
  p.default_when = DefaultWhen::Always;
  p.default_rule = rule;
  p.default_text = std::move(rule);
  return p;
}

const std::vector<std::string> kSectionNames{"twin_i_beam", "box", "single_i"};

// Dimensions each section family takes (engine/src/physics/section.cpp section_from_yaml;
// docs/design.md "Section families"), all lengths > 0.
const std::vector<std::string>& section_dimensions(const std::string& family) {
  static const std::vector<std::string> twin{"max_height"};
  static const std::vector<std::string> other{"width", "flange_width", "flange_thickness",
                                              "web_thickness", "max_height"};
  return family == "twin_i_beam" ? twin : other;
}
const std::vector<std::string> kComfortNames{"dot-tlv-1975", "iso2631-1974-reduced-comfort"};
const std::vector<std::string> kTrainNames{"HSLM-A1", "HSLM-A2", "HSLM-A3", "HSLM-A4",
                                           "HSLM-A5", "HSLM-A6", "HSLM-A7", "HSLM-A8",
                                           "HSLM-A9", "HSLM-A10"};

// Bounds where the numerics stop being valid (hardening issue 12, item 4). Beyond them a case
// would not be "done" with a meaningful number: 40000 modes give Ym 5e24 (the modal sums lose
// every digit), La = 1e6 allocates 7 GB of passage, camber = 1e300 overflows to NaN.
constexpr double kMaxModesPerSpan = 50;  // modes per unit <= 50 k (checked with k below)
constexpr double kMaxLengthRatio = 20;   // La, Lp: a vehicle up to 20 spans long
constexpr double kMaxCamber = 1e3;       // |camber| in y* (seed Fig. 3.12-3.15 use <= 2)

std::vector<ParamInfo> build_catalogue() {
  using Q = Quantity;
  using W = DefaultWhen;
  const unsigned R = kResponse, D = kDesign, B = kBothStudies;
  const double psi = parse_quantity("5e6 psi", Q::Pressure);
  const double pcf = parse_quantity("150 lb/ft^3", Q::Density);
  return {
      // Nondimensional groups (seed Table 2.1).
      with_default(entry("k", Q::Integer, B, "spans per continuous unit (1 = single span)", 1, true, 20),
                   W::Always, 1.0),
      with_rule(entry("modes", Q::Integer, B, "beam modes per unit (k: one band; at most 50 k)", 1,
                      true, 1000),
                "k"),
      entry("Vc", Q::Dimensionless, R, "crossing frequency ratio v / (l_s f*)", 0, false, 100),
      with_default(entry("La", Q::Dimensionless, R, "suspension separation ratio l_a / l_s", 0, true,
                         kMaxLengthRatio),
                   W::Response, 0.0, "", "attachment_length"),
      with_default(entry("Lp", Q::Dimensionless, R, "pad length ratio l_p / l_s", 0, true,
                         kMaxLengthRatio),
                   W::Response, 0.0, "", "pad_length"),
      with_default(entry("xi_m", Q::Dimensionless, B,
                         "span modal damping ratio, every mode; or {en1991-2: steel|composite|"
                         "prestressed|reinforced|filler}: the EN 1991-2 Table 6.6 lower bound for "
                         "span_length",
                         0, true, 1, false),
                   W::Always, 0.0),
      entry("Omega", Q::Dimensionless, R, "span to vehicle frequency ratio f* / f_v", 0, false, 1e3),
      entry("M", Q::Dimensionless, R, "vehicle to span mass ratio (m_v + m_u) / (rho a l_s)", 0, true,
            1e3),
      with_default(entry("K", Q::Dimensionless, B, "primary to secondary stiffness ratio k_sr / k_b",
                         0, false, 1e6),
                   W::Always, 10.0),
      with_default(entry("Mu", Q::Dimensionless, B, "unsprung to sprung mass ratio m_u / m_v", 0, true,
                         1e3),
                   W::Always, 0.0),
      with_default(entry("Iv", Q::Dimensionless, B,
                         "pitch inertia ratio I_v / (m_v l_a^2 / 12) (1: body uniform over l_a)", 0,
                         false, 1e3),
                   W::Always, 1.0),
      with_default(entry("xi_v", Q::Dimensionless, B, "vehicle suspension damping ratio", 0, true, 100),
                   W::Always, 0.25),
      with_default(entry("camber", Q::Dimensionless, B,
                         "cosine camber amplitude at mid-span, in units of y*", -kMaxCamber, true,
                         kMaxCamber),
                   W::Always, 0.0),
      with_rule(entry("harmonics", Q::Integer, B, "Fourier terms of the suspension deflections", 1,
                      true, 500),
                "2k"),
      // Dimensional alternatives.
      entry("speed", Q::Speed, B, "vehicle speed v", 0, false, 1e3),
      entry("span_length", Q::Length, B, "span length l_s", 0, false, 1e4),
      entry("weight", Q::Force, B, "vehicle weight W = (m_v + m_u) g", 0, false),
      with_default(entry("pad_length", Q::Length, B, "pad length l_p (response default: Lp = 0)", 0),
                   W::Design, 0.0, "0 m"),
      with_default(entry("attachment_length", Q::Length, B,
                         "distance l_a between front and rear suspension (response default: La = 0)",
                         0),
                   W::Design, 0.0, "0 m"),
      entry("fv", Q::Frequency, B, "vehicle heave natural frequency f_v (secondary springs)", 0, false,
            1e4),
      entry("EI", Q::FlexuralRigidity, R, "span flexural rigidity (with mass_per_length)", 0, false),
      entry("mass_per_length", Q::MassPerLength, R, "span mass per unit length rho a (with EI)", 0,
            false),
      entry("height", Q::Length, R,
            "span section height: EI and mass_per_length follow from section, E and density", 0,
            false, 1e3),
      with_default(entry("section", Q::Text, B,
                         "section family: twin_i_beam (seed Fig. 4.3), box, single_i, {table: [[h, I, "
                         "area], ...]} or {family: NAME, <dimension>: <length>, ...}",
                         -kInf, true, kInf, true, kSectionNames),
                   W::DeriveSpan, std::string("twin_i_beam")),
      with_default(entry("E", Q::Pressure, B, "elastic modulus of the span material", 0, false),
                   W::DeriveSpan, psi, "5e6 psi"),
      with_default(entry("density", Q::Density, B,
                         "mass density, or weight density by its unit (kN/m^3), of the span material",
                         0, false),
                   W::DeriveSpan, pcf, "150 lb/ft^3"),
      // Design study.
      with_default(entry("comfort", Q::Text, B,
                         "ride comfort specification: dot-tlv-1975 (seed Fig. 4.1), "
                         "iso2631-1974-reduced-comfort, or {table: [[frequency, rms acceleration], "
                         "...]}; response studies: a comfort check when given",
                         -kInf, true, kInf, true, kComfortNames),
                   W::Design, std::string("dot-tlv-1975")),
      with_default(entry("comfort_scale", Q::Dimensionless, B, "multiplies the permissible rms levels",
                         0, false, 1e3),
                   W::Design, 1.0),
      entry("camber_min", Q::Dimensionless, D, "lowest camber (units of y*) the design must tolerate",
            -kMaxCamber, true, kMaxCamber),
      entry("camber_max", Q::Dimensionless, D, "highest camber (units of y*) the design must tolerate",
            -kMaxCamber, true, kMaxCamber),
      entry("check_speeds", Q::Speed, D,
            "lower speeds at which the design is also checked (seed Fig. 4.4): a list, {from, to, "
            "step} or {linspace: [a, b, n]}"),
      entry("peak_limit", Q::Acceleration, D, "limit on the peak body acceleration (optional)", 0,
            false),
      with_default(entry("vc_min", Q::Dimensionless, D,
                         "lower end of the Vc bracket of the design iteration", 0, false, 100),
                   W::Design, 0.05),
      with_default(entry("vc_max", Q::Dimensionless, D,
                         "upper end of the Vc bracket of the design iteration", 0, false, 100),
                   W::Design, 4.0),
      with_default(entry("stress_from", Q::Text, D,
                         "moment behind the design stress: moment (governing |M| anywhere on the "
                         "unit), midspan_moment (mid-span, during the passage) or deflection (the "
                         "report's pi^2 E c y_m / l_s^2)",
                         -kInf, true, kInf, true, {"moment", "midspan_moment", "deflection"}),
                   W::Design, std::string("moment")),
      entry("design_vc", Q::Text, D,
            "how the design's Vc is found: exact (the fixed point Vc = Vc_next; when not given) "
            "or appendix-f (the report's hand procedure on the Vc its Appendix F tabulates, "
            "reproducing seed Tables 4.4, 5.2-5.7)",
            -kInf, true, kInf, true, {"exact", "appendix-f"}),
      // Model settings.
      with_default(entry("steps_per_span", Q::Integer, B, "time steps per span crossing", 16, true,
                         65536),
                   W::Always, 256.0),
      with_default(entry("frame", Q::Text, R,
                         "frame of the Fourier series: common (both pads as functions of the front "
                         "position, Appendix F) or rear",
                         -kInf, true, kInf, true, {"common", "rear"}),
                   W::Response, std::string("common")),
      with_default(entry("force_threshold", Q::Dimensionless, B,
                         "force variation above which the partially coupled model is flagged (seed "
                         "3.5)",
                         0, false),
                   W::Always, 0.15),
      with_default(entry("max_crossings", Q::Integer, B,
                         "span crossings allowed to reach the periodic steady state", 2, true, 10000),
                   W::Always, 60.0),
      with_default(entry("steady_tol", Q::Dimensionless, B, "relative tolerance of the steady state",
                         0, false),
                   W::Always, 1e-4),
      with_default(entry("auto_tolerance", Q::Dimensionless, R,
                         "solver auto: largest estimated relative error of the partially coupled "
                         "comfort outputs (Ym, rms per harmonic, peak accelerations) kept without the "
                         "coupled run",
                         0, false),
                   W::Auto, 0.02),
      // Pier model (pier.h, docs/piers.md; both solvers): on when pier_height is given; the
      // other pier keys default to the reinforced-concrete column of pier.h.
      entry("pier_height", Q::Length, R, "pier column height; turns the pier model on (docs/piers.md)",
            0, false, 1e3),
      entry("pier_area", Q::Area, R, "pier column cross-section area (default 1.824 m^2, 5 ft diameter)",
            0, false),
      entry("pier_E", Q::Pressure, R, "pier concrete elastic modulus (default 27.79 GPa, ACI 318 for "
            "f'c = 5000 psi)", 0, false),
      entry("pier_density", Q::Density, R, "pier material density (default 150 lb/ft^3)", 0, true),
      entry("pier_damping", Q::Dimensionless, R, "pier damping ratio (default 0.015, EN 1991-2 "
            "Table 6.6 reinforced concrete)", 0, true, 100),
      entry("pier_cap_weight", Q::Force, R, "weight carried at the pier top besides the span "
            "(cap, bearings; default 0)", 0, true),
      entry("pier_feedback", Q::Integer, R, "1: the pier motions act back (support motions as coordinates "
            "with their quasi-static shapes, both solvers); 0 (default): piers driven one way", 0, true, 1),
      // The whole guideway (issue 10).
      with_default(entry("stations", Q::Integer, R,
                         "stations per span for the envelopes along the unit, supports included", 1,
                         true, 1000),
                   W::Response, 20.0),
      entry("modes_up_to", Q::Frequency, B,
            "number of modes by frequency: every mode up to max(modes_up_to, 1.5 f1, f3) (EN 1990 "
            "A2, EN 1991-2 6.4.6.3.3: 30 Hz); a response needs the span (f* in Hz), a design "
            "takes f1 of the designed span (docs/design.md); not with modes",
            0, false),
      also_time(entry("headway", Q::Length, R,
                      "distance or time between successive vehicles (front to front; a time "
                      "becomes a distance at the case's speed): the free vibration after a vehicle "
                      "counts until the next arrives (default: until it has decayed)",
                      0, false)),
      // Trains (issue 13, train.h, docs/trains.md).
      entry("train", Q::Text, R,
            "a train instead of the single vehicle: HSLM-A1 ... HSLM-A10 (EN 1991-2 Table 6.3), "
            "{HSLM-B: {N: n, d: LENGTH}} or {file: PATH} (YAML or CSV, relative to the job file)",
            -kInf, true, kInf, true, kTrainNames),
      entry("cars", Q::Integer, R,
            "number of identical cars of the report's vehicle (a consist; with car_spacing)", 1,
            true, 1000),
      entry("car_spacing", Q::Length, R,
            "distance between successive cars of a consist, front pad to front pad", 0, false),
      entry("deck_accel_limit", Q::Acceleration, R,
            "deck acceleration limit of the EN 1990 A2.4.4.2.1 check (deck_accel_ok): ballasted "
            "(3.5 m/s^2), direct (direct fastening, 5 m/s^2) or an acceleration; 3.5 m/s^2 when "
            "not given",
            0, false),
      // Random guideway irregularity (issue 15, docs/irregularity.md).
      entry("irregularity", Q::Text, B,
            "random guideway irregularity: {psd: german-low | german-high | {table: [[Omega rad/m, "
            "S m^2/(rad/m)], ...]}, wavelengths: [1 m, 100 m], scale: 1, seed: 1, components: "
            "2000} (one-sided spatial PSD; docs/irregularity.md)"),
      entry("comfort_measure", Q::Text, B,
            "what the comfort check compares with the specification: harmonic (each periodic "
            "harmonic, the report's rule; default), total (each harmonic with the random power in "
            "its octave band) or total_wk (the W_k-weighted total; response studies)",
            -kInf, true, kInf, true, {"harmonic", "total", "total_wk"}),
  };
}

std::string fmt_g(double x) { return display_number(x); }

// A value of a key's second quantity as it is kept: "<number> <SI unit>" ("30 s").
std::string also_text(double x, Quantity q) { return display_number(x) + " " + std::string(si_unit(q)); }

std::string with_unit(double x, Quantity q) {
  const std::string_view u = si_unit(q);
  if (u.empty() || u == "1") return fmt_g(x);
  return fmt_g(x) + " " + std::string(u);
}

using detail::quote;

std::string trim_copy(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return std::string(s);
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

// Forward declarations of the structured readers (below), for the table that names them.
std::string speeds_json(const std::string& key, const YAML::Node& node, BareNumbers bare);
std::string named_or_table(const ParamInfo& info, const YAML::Node& node, BareNumbers bare);
std::string irregularity_json(const ParamInfo& info, const YAML::Node& node, BareNumbers bare);

// Structured values: keys whose value is one object read by its own function into canonical
// JSON text (params.h canonical_text). A new kind (a train, an irregularity spectrum) is one row
// here, one catalogue entry, and one branch of schemas/make_job_schema.py for its JSON Schema;
// validate, plan, run and case then read it with file:line:column like any other key.
struct StructuredKind {
  const char* key;
  const char* schema_kind;  // "Speeds", "Comfort", "Section": the schema branch
  // base_dir: the job file's directory, for values that name files (train: {file: PATH}).
  std::string (*read)(const ParamInfo&, const YAML::Node&, BareNumbers,
                      const std::filesystem::path& base_dir);
};

const std::vector<StructuredKind>& structured_kinds() {
  static const std::vector<StructuredKind> kinds{
      {"check_speeds", "Speeds",
       [](const ParamInfo& info, const YAML::Node& node, BareNumbers bare,
          const std::filesystem::path&) { return speeds_json(info.name, node, bare); }},
      {"comfort", "Comfort",
       [](const ParamInfo& info, const YAML::Node& node, BareNumbers bare,
          const std::filesystem::path&) { return named_or_table(info, node, bare); }},
      {"section", "Section",
       [](const ParamInfo& info, const YAML::Node& node, BareNumbers bare,
          const std::filesystem::path&) { return named_or_table(info, node, bare); }},
      {"train", "Train",
       [](const ParamInfo&, const YAML::Node& node, BareNumbers bare,
          const std::filesystem::path& base_dir) { return detail::train_json(node, bare, base_dir); }},
      {"irregularity", "Irregularity",
       [](const ParamInfo& info, const YAML::Node& node, BareNumbers bare,
          const std::filesystem::path&) { return irregularity_json(info, node, bare); }},
  };
  return kinds;
}

const StructuredKind* structured_kind(std::string_view name) {
  for (const auto& k : structured_kinds())
    if (name == k.key) return &k;
  return nullptr;
}

bool structured_key(std::string_view name) { return structured_kind(name) != nullptr; }

// ---- structured values -------------------------------------------------------------------

using detail::YamlValueError;

double scalar_number(const std::string& key, const YAML::Node& node, Quantity q, double min,
                     bool min_inclusive, const std::string& what, BareNumbers bare) {
  if (!node.IsScalar())
    throw YamlValueError(key, what + ": expected " + std::string(quantity_name(q)) + ", got " +
                                  detail::node_kind(node),
                         node.Mark());
  double v = 0.0;
  try {
    v = detail::number_from_text(key, node.Scalar(), q, bare);
  } catch (const UnitError& e) {
    throw YamlValueError(key, what + ": " + e.what(), node.Mark());
  }
  if (min_inclusive ? v < min : v <= min)
    throw YamlValueError(key, what + " must be " + (min_inclusive ? ">= " : "> ") +
                                  with_unit(min, q) + ", got " + quote(node.Scalar()),
                         node.Mark());
  return v;
}

std::string speeds_json(const std::string& key, const YAML::Node& node, BareNumbers bare) {
  std::vector<double> speeds;
  if (node.IsScalar()) {
    speeds.push_back(scalar_number(key, node, Quantity::Speed, 0, false, "speed", bare));
  } else if (node.IsSequence()) {
    if (node.size() == 0) throw YamlValueError(key, "empty list of speeds", node.Mark());
    for (const auto& item : node)
      speeds.push_back(scalar_number(key, item, Quantity::Speed, 0, false, "speed", bare));
  } else if (detail::is_range(node)) {
    speeds = detail::expand_range(key, Quantity::Speed, node, bare);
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
                       const std::vector<std::pair<Quantity, std::string>>& columns,
                       BareNumbers bare) {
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
                                     "table row " + std::to_string(r + 1) + " " + columns[c].second,
                                     bare);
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

// irregularity: a built-in spectrum name or {psd, wavelengths, scale, seed, components} to the
// canonical JSON {"psd": NAME | {"table": [[Omega, S], ...]}, "wavelengths": [m, m], "scale": x,
// "seed": n, "components": n} (SI: rad/m, m^2/(rad/m), m); defaults written out so that an
// omitted default and the default written hash to the same case.
double spectrum_number(const std::string& key, const YAML::Node& node, const char* unit,
                       const std::string& what) {
  if (!node.IsScalar())
    throw YamlValueError(key, what + ": expected a number, got " + detail::node_kind(node), node.Mark());
  std::string text = trim_copy(node.Scalar());
  const std::string u(unit);
  if (text.size() > u.size() && text.compare(text.size() - u.size(), u.size(), u) == 0)
    text = trim_copy(text.substr(0, text.size() - u.size()));
  double v = 0;
  std::size_t used = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v) || !(v > 0))
    throw YamlValueError(key, what + " must be a number > 0 (in " + u + "), got " +
                                  quote(node.Scalar()),
                         node.Mark());
  return canonical_number(v);
}

constexpr double kMinWavelength = 0.01, kMaxWavelength = 1e4;  // m
constexpr double kMaxPsdScale = 1e3, kMaxPsdDensity = 1.0, kMaxPsdOmega = 1e4;

std::string irregularity_json(const ParamInfo& info, const YAML::Node& node, BareNumbers bare) {
  const std::string& key = info.name;
  const char* expected =
      "expected german-low, german-high or {psd: ..., wavelengths: [1 m, 100 m], scale: 1, seed: "
      "1, components: 2000}";
  std::string psd;
  double lmin = 1.0, lmax = 100.0, scale = 1.0, seed = 1.0, components = 2000.0;
  auto named = [&](const YAML::Node& n) {
    const std::string& name = n.Scalar();
    if (name != "german-low" && name != "german-high")
      throw YamlValueError(key, "unknown spectrum " + quote(name) + "; " + expected, n.Mark());
    return "\"" + name + "\"";
  };
  if (node.IsScalar()) {
    psd = named(node);
  } else if (!node.IsMap()) {
    throw YamlValueError(key, std::string(expected) + ", got " + detail::node_kind(node), node.Mark());
  } else {
    for (const auto& kv : node) {
      const std::string& k = kv.first.Scalar();
      const YAML::Node& v = kv.second;
      if (k == "psd") {
        if (v.IsScalar()) {
          psd = named(v);
        } else if (v.IsMap() && v.size() == 1 && v["table"]) {
          const YAML::Node t = v["table"];
          if (!t.IsSequence() || t.size() < 2)
            throw YamlValueError(key, "a psd table is a list of at least two rows [Omega, S]", t.Mark());
          psd = "{\"table\":[";
          double previous = 0;
          for (std::size_t r = 0; r < t.size(); ++r) {
            const YAML::Node row = t[r];
            const std::string where = "psd table row " + std::to_string(r + 1);
            if (!row.IsSequence() || row.size() != 2)
              throw YamlValueError(key, where + ": expected [Omega, S], got " + detail::node_kind(row),
                                   row.Mark());
            const double O = spectrum_number(key, row[0], "rad/m", where + " Omega");
            const double S = spectrum_number(key, row[1], "m^2/(rad/m)", where + " S");
            if (S > kMaxPsdDensity || O > kMaxPsdOmega)
              throw YamlValueError(key, where + ": Omega must be <= 1e4 rad/m and S <= 1 "
                                            "m^2/(rad/m) (the German spectra stay below 1e-3)",
                                   row.Mark());
            if (O <= previous)
              throw YamlValueError(key, "psd table rows must be in increasing Omega (row " +
                                            std::to_string(r + 1) + ")",
                                   row.Mark());
            previous = O;
            psd += (r ? ",[" : "[") + detail::format_number(O) + "," + detail::format_number(S) + "]";
          }
          psd += "]}";
        } else {
          throw YamlValueError(key, "psd: expected german-low, german-high or {table: [[Omega, S], "
                                    "...]}, got " + detail::node_kind(v),
                               v.Mark());
        }
      } else if (k == "wavelengths") {
        if (!v.IsSequence() || v.size() != 2)
          throw YamlValueError(key, "wavelengths: expected [shortest, longest] such as [1 m, 100 m]",
                               v.Mark());
        lmin = scalar_number(key, v[0], Quantity::Length, 0, false, "shortest wavelength", bare);
        lmax = scalar_number(key, v[1], Quantity::Length, 0, false, "longest wavelength", bare);
        if (!(lmax > lmin))
          throw YamlValueError(key, "wavelengths: the longest must exceed the shortest", v.Mark());
        // Bounds of the spectral quadrature (irregularity.cpp; hostile-input review): shorter
        // wavelengths than 1 cm or longer than 10 km are outside any track spectrum and made
        // the adaptive integral run for minutes.
        if (lmin < kMinWavelength)
          throw YamlValueError(key, "shortest wavelength must be >= 0.01 m, got " +
                                        with_unit(lmin, Quantity::Length), v[0].Mark());
        if (lmax > kMaxWavelength)
          throw YamlValueError(key, "longest wavelength must be <= 10 km, got " +
                                        with_unit(lmax, Quantity::Length), v[1].Mark());
      } else if (k == "scale") {
        scale = scalar_number(key, v, Quantity::Dimensionless, 0, true, "scale", bare);
        if (scale > kMaxPsdScale)
          throw YamlValueError(key, "scale must be <= 1000, got " + quote(v.Scalar()), v.Mark());
      } else if (k == "seed" || k == "components") {
        const double x = scalar_number(key, v, Quantity::Integer, k == "seed" ? 0 : 1, true, k, bare);
        if (x != std::floor(x) || x > (k == "seed" ? 4294967295.0 : 100000.0))
          throw YamlValueError(key, k + " must be a whole number " +
                                        (k == "seed" ? "in 0..4294967295" : "in 1..100000"),
                               v.Mark());
        (k == "seed" ? seed : components) = x;
      } else {
        throw YamlValueError(key, "unknown key " + quote(k) + " in an irregularity; " + expected,
                             kv.first.Mark());
      }
    }
    if (psd.empty()) throw YamlValueError(key, "missing psd; " + std::string(expected), node.Mark());
  }
  using detail::format_number;
  return "{\"psd\":" + psd + ",\"wavelengths\":[" + format_number(lmin) + "," + format_number(lmax) +
         "],\"scale\":" + format_number(scale) + ",\"seed\":" + format_number(seed) +
         ",\"components\":" + format_number(components) + "}";
}

std::string named_or_table(const ParamInfo& info, const YAML::Node& node, BareNumbers bare) {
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
                                           {Quantity::Acceleration, "rms acceleration"}},
                      bare);
  }
  // section
  if (node["table"]) {
    if (node.size() != 1)
      throw YamlValueError(key, "a section table stands alone: {table: [[height, I, area], ...]}",
                           node.Mark());
    return table_json(key, node["table"], {{Quantity::Length, "height"},
                                           {Quantity::SecondMoment, "I"},
                                           {Quantity::Area, "area"}},
                      bare);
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
  const std::vector<std::string>& allowed = section_dimensions(family.Scalar());
  for (const auto& kv : node) {
    const std::string& name = kv.first.Scalar();
    if (name == "family") continue;
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      std::string message = "unknown dimension " + quote(name) + " of section family " +
                            family.Scalar() + "; expected " + list_names(allowed);
      const std::string guess = detail::closest_match(name, allowed);
      if (!guess.empty()) message += " (did you mean " + quote(guess) + "?)";
      throw YamlValueError(key, message, kv.first.Mark());
    }
    if (name == "width" && node["flange_width"])
      throw YamlValueError(key, "give width or flange_width (the same dimension), not both",
                           kv.first.Mark());
    dims[name] = scalar_number(key, kv.second, Quantity::Length, 0, false, "section " + name, bare);
  }
  std::string out = "{\"family\":\"" + family.Scalar() + "\"";
  for (const auto& [name, v] : dims) out += ",\"" + name + "\":" + detail::format_number(v);
  return out + "}";
}

// xi_m: {en1991-2: <deck type>} -> {"en1991-2":"<deck type>"}, resolved against span_length by
// complete_parameters (EN 1991-2 Table 6.6, eurocode.h).
std::string en1991_damping_json(const YAML::Node& node) {
  const std::vector<std::string>& types = deck_type_names();
  if (node.size() != 1 || !node["en1991-2"] || !node["en1991-2"].IsScalar())
    throw YamlValueError("xi_m",
                         "expected a damping ratio or {en1991-2: " + list_names(types) + "}",
                         node.Mark());
  const std::string type = node["en1991-2"].Scalar();
  if (!deck_type_from_name(type)) {
    std::string message = "unknown EN 1991-2 deck type " + quote(type) + "; expected " +
                          list_names(types);
    const std::string guess = detail::closest_match(type, types);
    if (!guess.empty()) message += " (did you mean " + quote(guess) + "?)";
    throw YamlValueError("xi_m", message, node["en1991-2"].Mark());
  }
  return "{\"en1991-2\":\"" + type + "\"}";
}

// The deck type of a canonical xi_m text, or nullopt when it is not {"en1991-2":"<type>"}.
std::optional<DeckType> en1991_damping_type(const std::string& text) {
  const std::string head = "{\"en1991-2\":\"";
  if (text.rfind(head, 0) != 0 || text.size() < head.size() + 2 ||
      text.compare(text.size() - 2, 2, "\"}") != 0)
    return std::nullopt;
  return deck_type_from_name(text.substr(head.size(), text.size() - head.size() - 2));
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

std::vector<double> expand_range(const std::string& key, Quantity q, const YAML::Node& node,
                                 BareNumbers bare) {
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
    const double a = scalar_number(key, l[0], q, -kInf, true, "linspace start", bare);
    const double b = scalar_number(key, l[1], q, -kInf, true, "linspace end", bare);
    const double n = scalar_number(key, l[2], Quantity::Integer, 1, true, "linspace count", bare);
    if (n > static_cast<double>(kMaxValues))
      throw YamlValueError(key, "linspace count is at most 1000000", l[2].Mark());
    const auto count = static_cast<std::size_t>(n);
    std::vector<double> out(count);
    for (std::size_t i = 0; i < count; ++i)
      out[i] = canonical_number(
          count == 1 ? a
          : i + 1 == count
              ? b
              : a + (b - a) * static_cast<double>(i) / static_cast<double>(count - 1));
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
  const double from = scalar_number(key, node["from"], q, -kInf, true, "from", bare);
  const double to = scalar_number(key, node["to"], q, -kInf, true, "to", bare);
  const double step = scalar_number(key, node["step"], q, -kInf, true, "step", bare);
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
    out[i] = canonical_number(out[i]);
  }
  return out;
}

double number_from_text(const std::string& key, const std::string& text, Quantity q,
                        BareNumbers bare) {
  const QuantityText t = read_quantity(text, q);
  if (t.bare && is_dimensional(q) && bare == BareNumbers::Reject && t.value != 0.0) {
    const std::string number = trim_copy(text);
    throw UnitError("bare number " + number + " for " + std::string(quantity_name(q)) +
                    ": write " + with_units_hint(number, q) +
                    ", or set units: si (--units si on the command line) to read bare numbers as " +
                    std::string(si_unit(q)));
  }
  (void)key;
  return canonical_number(t.value);
}

ParamValue value_from_yaml(const ParamInfo& info, const YAML::Node& node, BareNumbers bare,
                           const std::filesystem::path& base_dir) {
  const std::string& key = info.name;
  ParamValue value;
  if (const StructuredKind* kind = structured_kind(info.name)) {
    value = kind->read(info, node, bare, base_dir);
  } else if (key == "xi_m" && node.IsMap()) {
    value = en1991_damping_json(node);
  } else if (key == "deck_accel_limit" && node.IsScalar() &&
             (node.Scalar() == "ballasted" || node.Scalar() == "direct")) {
    value = node.Scalar() == "ballasted" ? kDeckAccelBallasted : kDeckAccelDirectFastening;
  } else if (!node.IsScalar()) {
    throw YamlValueError(key, "expected " + std::string(quantity_name(info.quantity)) +
                                  (info.quantity == Quantity::Text ? "" : " (a number or a string with a unit)") +
                                  ", got " + node_kind(node),
                         node.Mark());
  } else if (info.quantity == Quantity::Text) {
    value = node.Scalar();
  } else {
    try {
      value = number_from_text(key, node.Scalar(), info.quantity, bare);
    } catch (const UnitError& e) {
      // The key's second quantity (headway: a time), kept as canonical text "<seconds> s".
      std::optional<double> other;
      if (info.also) {
        try {
          const QuantityText t = read_quantity(node.Scalar(), *info.also);
          if (!t.bare) other = canonical_number(t.value);
        } catch (const UnitError&) {
        }
      }
      if (!other)
        throw YamlValueError(key, std::string(e.what()) +
                                      (info.also ? " (or " + std::string(quantity_name(*info.also)) +
                                                       " such as \"30 s\")"
                                                 : std::string()),
                             node.Mark());
      value = also_text(*other, *info.also);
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
  if (const auto* text = std::get_if<std::string>(&value); text != nullptr && info.also) {
    // The second quantity, as value_from_yaml keeps it: "<number> s", above the key's minimum.
    double v = 0;
    try {
      v = parse_quantity(*text, *info.also);
    } catch (const UnitError&) {
      throw ParamError(key, key + ": expected " + std::string(quantity_name(info.quantity)) + " or " +
                                std::string(quantity_name(*info.also)) + ", got " + quote(*text));
    }
    const bool below = info.min_inclusive ? v < info.min : v <= info.min;
    if (below || !std::isfinite(v))
      throw ParamError(key, key + " must be " + (info.min_inclusive ? ">= " : "> ") +
                                with_unit(info.min, *info.also) + ", got " + quote(*text));
    return;
  }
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
  if (key == "xi_m" && std::holds_alternative<std::string>(value)) {
    if (!en1991_damping_type(std::get<std::string>(value)))
      throw ParamError(key, "xi_m: expected a damping ratio or {en1991-2: " +
                                list_names(deck_type_names()) + "}, got " +
                                quote(std::get<std::string>(value)));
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
    // The side that was broken, with its unit: "must be > 0 m", "must be <= 20".
    std::string rule;
    if (below)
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
    if (c.has("comfort") || c.has("comfort_scale")) {
      // The comfort check (study.cpp) needs accelerations in m/s^2 (M and Omega) and the
      // harmonics' frequencies in Hz (fv, or Omega with the span's frequency).
      const bool mass = c.has("M") || c.has("weight");
      const bool hz = c.has("fv") || (c.has("Omega") && span && c.has("span_length"));
      const char* key = c.has("comfort") ? "comfort" : "comfort_scale";
      if (!mass)
        c.add(key, "the comfort check needs the vehicle's mass: give M, or weight with the span's "
                   "mass_per_length (or height)");
      else if (!hz)
        c.add(key, "the comfort check needs the suspension frequency in Hz: give fv (with "
                   "span_length and EI + mass_per_length or height), or Omega with the span");
    }
    // Trains (issue 13): a train gives its own loads; a consist repeats the report's vehicle.
    c.exclusive("train", "cars", "cars repeats the report's vehicle; a train has its own cars");
    c.needs("train", "span_length", "to place the train's loads along the spans");
    for (const char* key : {"La", "Lp", "attachment_length", "pad_length"})
      if (c.has("train") && c.has(key))
        c.add(key, std::string(key) + " is the single vehicle's; a train gives its own load "
                                      "positions and pad lengths (remove " + key + ")");
    c.needs("cars", "span_length", "to place the cars along the spans");
    c.needs("car_spacing", "cars", "(the number of identical cars)");
    if (c.has("cars") && !c.has("car_spacing") && std::holds_alternative<double>(given.find("cars")->second) &&
        std::get<double>(given.find("cars")->second) > 1)
      c.add("car_spacing", "missing: cars needs car_spacing (front pad to front pad) for more "
                           "than one car");
    if (c.has("xi_m") && std::holds_alternative<std::string>(given.find("xi_m")->second))
      c.needs("xi_m", "span_length", "for the EN 1991-2 Table 6.6 damping by span length");
    if (c.has("irregularity")) {
      // The random part is dimensional (study.cpp): the suspension frequency in Hz and the speed
      // in m/s turn the spatial spectrum into the body's acceleration spectrum.
      const bool hz = c.has("fv") || (c.has("Omega") && span && c.has("span_length"));
      const bool ms = c.has("speed") || (c.has("Vc") && span && c.has("span_length"));
      if (!hz)
        c.add("irregularity", "the random irregularity needs the suspension frequency in Hz: give "
                              "fv (with span_length and EI + mass_per_length or height), or Omega "
                              "with the span");
      else if (!ms)
        c.add("irregularity", "the random irregularity needs the speed in m/s: give speed, or Vc "
                              "with span_length and EI + mass_per_length or height");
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
  if (problems.empty()) problems = detail::combination_problems(mask, solver, given);  // case_rules.h
  if (!problems.empty()) return problems;

  // Relations between values, once every value is individually valid.
  auto num = [&given](const char* key) { return std::get<double>(given.find(key)->second); };
  {
    const double k = c.has("k") ? num("k") : 1.0;
    if (c.has("modes") && num("modes") > kMaxModesPerSpan * k)
      problems.emplace_back("modes", "modes must be <= " + fmt_g(kMaxModesPerSpan) + " per span (" +
                                         fmt_g(kMaxModesPerSpan * k) + " for k = " + fmt_g(k) +
                                         "), got " + fmt_g(num("modes")) +
                                         ": beyond, the modal sums lose their accuracy");
    for (const char* key : {"attachment_length", "pad_length"})
      if (c.has(key) && c.has("span_length") && num(key) > kMaxLengthRatio * num("span_length"))
        problems.emplace_back(key, std::string(key) + " must be <= " + fmt_g(kMaxLengthRatio) +
                                       " span lengths, got " + with_unit(num(key), Quantity::Length) +
                                       " for span_length " +
                                       with_unit(num("span_length"), Quantity::Length));
  }
  if (mask == kResponse && c.has("cars") && c.has("car_spacing") && num("cars") > 1) {
    const double span = num("span_length");
    const double la = c.has("attachment_length") ? num("attachment_length")
                      : c.has("La")              ? num("La") * span
                                                 : 0.0;
    const double lp = c.has("pad_length") ? num("pad_length") : c.has("Lp") ? num("Lp") * span : 0.0;
    if (num("car_spacing") < la + lp)
      problems.emplace_back("car_spacing",
                            "car_spacing must be >= attachment_length + pad_length (" +
                                with_unit(la + lp, Quantity::Length) + "): the cars would overlap, got " +
                                with_unit(num("car_spacing"), Quantity::Length));
  }
  if (mask == kDesign) {
    if (c.has("camber_min") && num("camber_min") > num("camber_max"))
      problems.emplace_back("camber_min", "camber_min (" + fmt_g(num("camber_min")) +
                                              ") must not exceed camber_max (" +
                                              fmt_g(num("camber_max")) + ")");
    auto dflt = [](const char* key) { return std::get<double>(*find_parameter(key)->default_value); };
    const double lo = c.has("vc_min") ? num("vc_min") : dflt("vc_min");
    const double hi = c.has("vc_max") ? num("vc_max") : dflt("vc_max");
    if (lo >= hi)
      problems.emplace_back(c.has("vc_min") ? "vc_min" : "vc_max",
                            "vc_min (" + fmt_g(lo) + ") must be below vc_max (" + fmt_g(hi) + ")");
  }
  if (problems.empty()) problems = detail::value_problems(mask, solver, given);  // case_rules.h
  return problems;
}

ParamSet complete_parameters(std::string_view study, std::string_view solver, const ParamSet& given) {
  const std::vector<ParamError> problems = parameter_problems(study, solver, given);
  if (!problems.empty()) throw problems.front();
  ParamSet out = given;
  // xi_m: {en1991-2: <type>} is the EN 1991-2 Table 6.6 lower bound for the span: the number is
  // what the case runs and what its id hashes (the same as xi_m given as that number).
  if (const auto it = out.find("xi_m"); it != out.end() && std::holds_alternative<std::string>(it->second)) {
    const auto type = en1991_damping_type(std::get<std::string>(it->second));
    const auto span = out.find("span_length");
    if (!type || span == out.end() || !std::holds_alternative<double>(span->second))
      throw ParamError("xi_m", "xi_m: {en1991-2: ...} needs span_length");
    it->second = canonical_number(en1991_2_damping(*type, std::get<double>(span->second)));
  }
  const unsigned mask = study_mask(study);
  const bool design = mask == kDesign;
  const bool derive_span = design || out.count("height") > 0;
  const double k = out.count("k") ? std::get<double>(out.find("k")->second)
                                  : std::get<double>(*find_parameter("k")->default_value);
  for (const ParamInfo& info : parameter_catalogue()) {
    if ((info.studies & mask) == 0 || out.count(info.name) > 0) continue;
    if (!info.default_unless.empty() && out.count(info.default_unless) > 0) continue;
    bool applies = false;
    switch (info.default_when) {
      case DefaultWhen::Never: break;
      case DefaultWhen::Always: applies = true; break;
      case DefaultWhen::Design: applies = design; break;
      case DefaultWhen::Response: applies = !design; break;
      case DefaultWhen::DeriveSpan: applies = derive_span; break;
      case DefaultWhen::Auto: applies = solver == "auto" && !design; break;
    }
    if (!applies) continue;
    if (info.default_rule == "k")
      out.emplace(info.name, k);
    else if (info.default_rule == "2k")
      out.emplace(info.name, 2.0 * k);
    else if (info.default_value)
      out.emplace(info.name, *info.default_value);
  }
  return out;
}

ParamValue parse_parameter_value(std::string_view key, const std::string& text, BareNumbers bare) {
  const ParamInfo* info = find_parameter(key);
  if (info == nullptr) detail::lookup_for_study(key, "");  // throws with a suggestion
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ParamError(std::string(key), std::string(key) + ": cannot read " + quote(text) + ": " + e.msg);
  }
  try {
    return detail::value_from_yaml(*info, node, bare, std::filesystem::current_path());
  } catch (const detail::YamlValueError& e) {
    throw ParamError(std::string(key), e.what());
  }
}

double canonical_number(double x) {
  if (!std::isfinite(x)) return x;
  if (x == 0.0) return 0.0;  // -0 -> 0
  // std::to_chars / from_chars: the same digits as "%.15g" and strtod (both correctly rounded),
  // several times faster, which matters for a million-value range.
  char buf[64];
  const auto end = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 15).ptr;
  double y = x;
  std::from_chars(buf, end, y);
  return y;
}

std::string display_number(double x) {
  if (x == 0.0) return "0";
  if (std::isfinite(x) && x == std::floor(x) && std::abs(x) < 1e15) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", x);
    return buf;
  }
  std::string out = detail::format_number(x);  // "1e-04" -> "1e-4"
  const std::size_t e = out.find('e');
  if (e != std::string::npos && e + 2 < out.size() && out[e + 2] == '0') out.erase(e + 2, 1);
  return out;
}

std::string ParamInfo::doc_line() const {
  if (default_text.empty()) return description;
  return description + " (default " + default_text + ")";
}

namespace {

std::string json_str(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') { out += '\\'; out += c; }
    else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
      out += buf;
    } else out += c;
  }
  return out + "\"";
}

const char* quantity_id(Quantity q) {
  switch (q) {
    case Quantity::Dimensionless: return "Dimensionless";
    case Quantity::Integer: return "Integer";
    case Quantity::Length: return "Length";
    case Quantity::Speed: return "Speed";
    case Quantity::Force: return "Force";
    case Quantity::Frequency: return "Frequency";
    case Quantity::Pressure: return "Pressure";
    case Quantity::Density: return "Density";
    case Quantity::FlexuralRigidity: return "FlexuralRigidity";
    case Quantity::MassPerLength: return "MassPerLength";
    case Quantity::Acceleration: return "Acceleration";
    case Quantity::SecondMoment: return "SecondMoment";
    case Quantity::Area: return "Area";
    case Quantity::Time: return "Time";
    case Quantity::Text: return "Text";
  }
  return "Text";
}

const char* when_id(DefaultWhen w) {
  switch (w) {
    case DefaultWhen::Never: return "never";
    case DefaultWhen::Always: return "always";
    case DefaultWhen::Design: return "design";
    case DefaultWhen::Response: return "response";
    case DefaultWhen::DeriveSpan: return "derive_span";
    case DefaultWhen::Auto: return "auto";
  }
  return "never";
}

}  // namespace

std::string catalogue_json() {
  std::string out = "{\"format\": 1, \"quantities\": {";
  bool first = true;
  for (Quantity q : {Quantity::Length, Quantity::Speed, Quantity::Force, Quantity::Frequency,
                     Quantity::Pressure, Quantity::Density, Quantity::FlexuralRigidity,
                     Quantity::MassPerLength, Quantity::Acceleration, Quantity::SecondMoment,
                     Quantity::Area, Quantity::Time}) {
    out += first ? "\n  " : ",\n  ";
    first = false;
    out += json_str(quantity_id(q)) + ": {\"si\": " + json_str(si_unit(q)) + ", \"units\": [";
    const auto symbols = unit_symbols(q);
    for (std::size_t i = 0; i < symbols.size(); ++i) out += (i ? ", " : "") + json_str(symbols[i]);
    out += "], \"example\": " + json_str(with_units_hint("1", q)) + "}";
  }
  out += "},\n \"section_families\": {";
  for (std::size_t f = 0; f < kSectionNames.size(); ++f) {
    out += (f ? ", " : "") + json_str(kSectionNames[f]) + ": [";
    const auto& dims = section_dimensions(kSectionNames[f]);
    for (std::size_t i = 0; i < dims.size(); ++i) out += (i ? ", " : "") + json_str(dims[i]);
    out += "]";
  }
  out += "},\n \"parameters\": [";
  first = true;
  for (const ParamInfo& p : parameter_catalogue()) {
    out += first ? "\n  " : ",\n  ";
    first = false;
    const char* studies = p.studies == kResponse ? "response" : p.studies == kDesign ? "design" : "both";
    const StructuredKind* sk = structured_kind(p.name);
    // xi_m and deck_accel_limit take a number or a name: schema branches of their own.
    const char* kind = sk != nullptr                    ? sk->schema_kind
                       : p.name == "xi_m"               ? "Damping"
                       : p.name == "deck_accel_limit"   ? "AccelLimit"
                                                        : quantity_id(p.quantity);
    out += "{\"name\": " + json_str(p.name) + ", \"quantity\": " + json_str(kind) +
           ", \"studies\": " + json_str(studies) + ", \"description\": " + json_str(p.description) +
           (p.also ? ", \"also\": " + json_str(quantity_id(*p.also)) : std::string()) +
           ", \"doc\": " + json_str(p.doc_line());
    auto num = [](double v) { return detail::format_number(v); };
    out += ", \"min\": " + (p.min > -kInf ? num(p.min) : std::string("null")) +
           ", \"min_inclusive\": " + (p.min_inclusive ? "true" : "false") +
           ", \"max\": " + (p.max < kInf ? num(p.max) : std::string("null")) +
           ", \"max_inclusive\": " + (p.max_inclusive ? "true" : "false");
    out += ", \"choices\": [";
    for (std::size_t i = 0; i < p.choices.size(); ++i) out += (i ? ", " : "") + json_str(p.choices[i]);
    out += "], \"default_when\": " + json_str(when_id(p.default_when)) + ", \"default\": ";
    if (p.default_value) {
      if (const double* d = std::get_if<double>(&*p.default_value)) out += num(*d);
      else out += json_str(std::get<std::string>(*p.default_value));
    } else {
      out += "null";
    }
    out += ", \"default_text\": " + json_str(p.default_text) + ", \"default_rule\": " +
           json_str(p.default_rule) + ", \"default_unless\": " + json_str(p.default_unless) + "}";
  }
  return out + "\n ]}\n";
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
