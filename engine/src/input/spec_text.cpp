// Canonical text of `section` and `comfort` to physics structs: spec_text.h.
#include "guideway/spec_text.h"

#include <yaml-cpp/yaml.h>

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace guideway {
namespace {
constexpr double kInch = 0.0254;
}  // namespace

SectionFamily section_from_text(std::string_view text) {
  const std::string s(text);
  if (s == "twin_i_beam") return SectionFamily::twin_i_beam();
  if (s == "single_i") return SectionFamily::single_i(60 * kInch, 5 * kInch, 10 * kInch);
  if (s == "box") return SectionFamily::box(120 * kInch, 5 * kInch, 10 * kInch);
  YAML::Node node;
  try {
    node = YAML::Load(s);
  } catch (const YAML::Exception&) {
    node = YAML::Node();
  }
  if (!node.IsMap())
    throw std::invalid_argument("section: unknown family \"" + s +
                                "\"; expected twin_i_beam, single_i, box, {\"family\": ..., ...} "
                                "or {\"table\": [[h m, I m^4, area m^2], ...]}");
  auto number = [](const YAML::Node& n, const std::string& key) {
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      throw std::invalid_argument("section: " + key + " must be a number (SI units)");
    }
  };
  if (node["table"]) {
    if (node.size() != 1 || !node["table"].IsSequence())
      throw std::invalid_argument(
          "section: a table must be {\"table\": [[h m, I m^4, area m^2], ...]} and nothing else");
    std::vector<std::array<double, 3>> rows;
    for (const auto& row : node["table"]) {
      if (!row.IsSequence() || row.size() != 3)
        throw std::invalid_argument("section table: each row must be [h m, I m^4, area m^2]");
      rows.push_back({number(row[0], "table height"), number(row[1], "table I"),
                      number(row[2], "table area")});
    }
    return SectionFamily::table(std::move(rows));
  }
  if (!node["family"])
    throw std::invalid_argument("section: a map needs \"family\" (twin_i_beam, single_i, box) or \"table\"");
  const std::string family = node["family"].as<std::string>();
  const bool is_box = family == "box";
  if (family != "box" && family != "single_i" && family != "twin_i_beam")
    throw std::invalid_argument("section: unknown family \"" + family +
                                "\"; expected twin_i_beam, single_i or box");
  double b = (is_box ? 120 : 60) * kInch, t = 5 * kInch, w = 10 * kInch, hmax = 9.144;
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (key == "family") continue;
    const double v = number(kv.second, key);
    if (key == "max_height") hmax = v;
    else if (family != "twin_i_beam" && (key == "width" || key == "flange_width")) b = v;
    else if (family != "twin_i_beam" && key == "flange_thickness") t = v;
    else if (family != "twin_i_beam" && key == "web_thickness") w = v;
    else
      throw std::invalid_argument("section " + family + ": unknown key \"" + key + "\"" +
                                  (family == "twin_i_beam" ? " (only max_height may be set)"
                                                           : "; expected width, flange_thickness, "
                                                             "web_thickness, max_height"));
  }
  if (family == "twin_i_beam") return SectionFamily::twin_i_beam(hmax);
  return is_box ? SectionFamily::box(b, t, w, hmax) : SectionFamily::single_i(b, t, w, hmax);
}

ComfortSpec comfort_from_text(std::string_view text, double scale) {
  ComfortSpec spec;
  spec.scale = scale;
  const std::string s(text);
  if (s == "dot-tlv-1975") {
    spec.kind = ComfortKind::DotTlv1975;
  } else if (s == "iso2631-1974-reduced-comfort" || s == "iso-2631-1974-1h") {
    spec.kind = ComfortKind::Iso2631_1974_1h;
  } else if (s == "none") {
    spec.kind = ComfortKind::None;
  } else {
    YAML::Node node;
    try {
      node = YAML::Load(s);
    } catch (const YAML::Exception&) {
      node = YAML::Node();
    }
    if (!node.IsMap()) {
      throw std::invalid_argument("comfort: unknown specification \"" + s +
                                  "\"; expected dot-tlv-1975, iso2631-1974-reduced-comfort, none or "
                                  "{\"table\": [[Hz, m/s^2], ...]}");
    }
    if (!node["table"] || !node["table"].IsSequence() || node.size() != 1)
      throw std::invalid_argument(
          "comfort: a table must be {\"table\": [[Hz, m/s^2], ...]} and nothing else");
    spec.kind = ComfortKind::Table;
    for (const auto& row : node["table"]) {
      if (!row.IsSequence() || row.size() != 2)
        throw std::invalid_argument("comfort table: each row must be [Hz, m/s^2]");
      try {
        spec.table.emplace_back(row[0].as<double>(), row[1].as<double>());
      } catch (const YAML::Exception&) {
        throw std::invalid_argument("comfort table: each row must be two numbers [Hz, m/s^2]");
      }
    }
  }
  spec.validate();
  return spec;
}

IrregularitySpec irregularity_from_text(std::string_view text) {
  YAML::Node n;
  try {
    n = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string("irregularity: malformed value: ") + e.what());
  }
  if (!n.IsMap() || !n["psd"]) throw std::invalid_argument("irregularity: expected {psd: ...}");
  IrregularitySpec spec;
  const YAML::Node psd = n["psd"];
  if (psd.IsScalar()) {
    spec.psd = german_spectrum(psd.as<std::string>());
  } else {
    for (const auto& row : psd["table"])
      spec.psd.table.emplace_back(row[0].as<double>(), row[1].as<double>());
  }
  if (n["wavelengths"]) {
    spec.psd.lambda_min = n["wavelengths"][0].as<double>();
    spec.psd.lambda_max = n["wavelengths"][1].as<double>();
  }
  if (n["scale"]) spec.psd.scale = n["scale"].as<double>();
  // Whole numbers are written in the shortest form (params.cpp format_number): 100000 is
  // "1e+05", which as<int>() refuses; read them as doubles (range-checked by the job reader).
  if (n["seed"]) spec.seed = static_cast<unsigned long long>(n["seed"].as<double>());
  if (n["components"]) spec.components = static_cast<int>(n["components"].as<double>());
  spec.psd.validate();
  return spec;
}

}  // namespace guideway
