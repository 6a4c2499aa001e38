// Job files: parsing, validation and expansion into cases (job.h).
//
// Reading is two passes over one yaml-cpp tree: a structural walk that reports duplicate keys
// (yaml-cpp keeps both and silently answers lookups with the first), then the job keys
// themselves. Every problem becomes a JobDiagnostic at the 1-based line:column of the node that
// holds it; nothing throws until the whole file has been read, so the user sees every problem
// at once. Finally every case is completed (params.h) and each distinct problem reported once.
#include "guideway/job.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <sstream>
#include <unordered_map>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include "guideway/errors.h"
#include "guideway/sha256.h"
#include "param_yaml.h"
#include "bounded_file.h"
#include "text_quote.h"
#include "utf8.h"

namespace guideway {

std::string JobDiagnostic::to_string() const {
  std::ostringstream out;
  out << file << ":" << line << ":" << column << ": ";
  if (!key.empty()) out << key << ": ";
  out << message;
  return out.str();
}

namespace {
std::string first_message(const std::vector<JobDiagnostic>& d) {
  return d.empty() ? std::string("invalid job file") : d.front().to_string();
}
}  // namespace

JobError::JobError(std::vector<JobDiagnostic> diagnostics)
    : std::runtime_error(first_message(diagnostics)), diagnostics_(std::move(diagnostics)) {}

namespace {

using detail::YamlValueError;

// Cases checked one by one against the cross-key rules; beyond this the first case only (the
// rules depend on which keys are present, the same in every case, and on a few value pairs).
constexpr std::size_t kMaxCasesChecked = 200000;
// Values of one list (as many as a range may give, param_yaml.h expand_range).
constexpr std::size_t kMaxListValues = 1000000;

const std::vector<std::string> kTopKeys{"guideway", "name",    "study",       "solver", "fixed",
                                        "sweep",    "outputs", "description", "units"};

// ---- the text before YAML: bytes, documents, alias expansion ----------------------------------

// 1-based line and column (in bytes) of byte offset `pos`.
YAML::Mark mark_at(const std::string& text, std::size_t pos) {
  YAML::Mark m;
  m.pos = static_cast<int>(pos);
  m.line = 0;
  m.column = 0;
  for (std::size_t i = 0; i < pos && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++m.line;
      m.column = 0;
    } else {
      ++m.column;
    }
  }
  return m;
}

using detail::invalid_utf8;

// Walks the YAML events once, without building nodes: counts documents and the number of nodes
// the tree would have with every alias expanded, and stops as soon as that passes the limit (an
// "alias bomb" of nine nested lists of nine aliases is 9^9 nodes from a few hundred bytes).
constexpr std::size_t kMaxListEntries = 1000000;  // = kMaxListValues below, and ranges

class ExpansionCounter : public YAML::EventHandler {
 public:
  struct TooLarge {};
  struct SecondDocument { YAML::Mark mark; };
  struct LongList { YAML::Mark mark; std::size_t limit; std::string key; };
  explicit ExpansionCounter(std::size_t limit) : limit_(limit) {}
  std::size_t documents = 0;
  std::size_t total = 0;

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents > 1) throw SecondDocument{mark};
    sizes_.clear();
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t anchor) override { leaf(anchor); }
  void OnAlias(const YAML::Mark&, YAML::anchor_t anchor) override {
    entry();
    const auto it = sizes_.find(anchor);
    add(it == sizes_.end() ? 1 : it->second);
  }
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t anchor,
                const std::string& value) override {
    // A scalar in key position of a mapping names what its value is (for the long-list message).
    if (!stack_.empty() && !stack_.back().sequence && stack_.back().entries % 2 == 0)
      stack_.back().last_key = value;
    leaf(anchor);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(anchor, mark, true);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(anchor, mark, false);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Open {
    YAML::anchor_t anchor;
    std::size_t start;
    YAML::Mark mark;
    bool sequence;
    std::size_t entries;
    std::string key;       // path of this node ("sweep[0].grid.Vc"; "" at the top)
    std::string last_key;  // mappings: the latest key read
  };
  void add(std::size_t n) {
    total = n > limit_ - std::min(total, limit_) ? limit_ + 1 : total + n;
    if (total > limit_) throw TooLarge{};
  }
  // One more entry in the innermost open sequence: lists are capped like ranges, here, before
  // a tree of a million nodes is built.
  void entry() {
    if (stack_.empty()) return;
    Open& top = stack_.back();
    ++top.entries;  // mappings count keys and values alike (the parity tells which)
    if (top.sequence && top.entries > kMaxListEntries) throw LongList{top.mark, kMaxListEntries, top.key};
  }
  void leaf(YAML::anchor_t anchor) {
    entry();
    add(1);
    if (anchor != YAML::NullAnchor) sizes_[anchor] = 1;
  }
  void open(YAML::anchor_t anchor, const YAML::Mark& mark, bool sequence) {
    entry();
    // Its path as the diagnostics spell it ("sweep[0].grid.Vc"): a mapping's value sits under the
    // key read just before it, a list element under its index.
    std::string path;
    if (!stack_.empty()) {
      const Open& parent = stack_.back();
      if (parent.sequence)
        path = parent.key + "[" + std::to_string(parent.entries - 1) + "]";
      else
        path = parent.key.empty() ? parent.last_key : parent.key + "." + parent.last_key;
    }
    stack_.push_back({anchor, total, mark, sequence, 0, std::move(path), {}});
    add(1);
  }
  void close() {
    if (stack_.empty()) return;
    const Open o = stack_.back();
    stack_.pop_back();
    if (o.anchor != YAML::NullAnchor) sizes_[o.anchor] = total - o.start;
  }
  std::size_t limit_;
  std::map<YAML::anchor_t, std::size_t> sizes_;
  std::vector<Open> stack_;
};

using detail::quote;

struct Reader {
  std::string file;
  std::vector<JobDiagnostic> diags;
  BareNumbers bare = BareNumbers::Reject;
  std::filesystem::path base_dir;  // the job file's directory (train: {file: PATH})
  std::set<int> duplicate_positions;  // byte offsets of repeated keys, reported once

  void add(const YAML::Mark& mark, std::string key, std::string message) {
    JobDiagnostic d;
    d.file = file;
    d.line = mark.line >= 0 ? mark.line + 1 : 1;
    d.column = mark.column >= 0 ? mark.column + 1 : 1;
    d.key = std::move(key);
    d.message = std::move(message);
    diags.push_back(std::move(d));
  }

  // yaml-cpp keeps duplicate mapping keys; report every repeat at its own position.
  void find_duplicates(const YAML::Node& node, const std::string& path) {
    if (node.IsMap()) {
      std::map<std::string, YAML::Mark> seen;
      for (const auto& kv : node) {
        const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("?");
        const std::string sub = path.empty() ? key : path + "." + key;
        const auto [it, fresh] = seen.emplace(key, kv.first.Mark());
        if (!fresh) {
          duplicate_positions.insert(kv.first.Mark().pos);
          add(kv.first.Mark(), sub,
              "duplicate key (first given at line " + std::to_string(it->second.line + 1) +
                  "); each key may appear once");
        }
        find_duplicates(kv.second, sub);
      }
    } else if (node.IsSequence()) {
      std::size_t i = 0;
      for (const auto& item : node) find_duplicates(item, path + "[" + std::to_string(i++) + "]");
    }
  }
};

// Where each parameter was given, for messages about the completed cases.
struct Origin {
  std::string path;
  YAML::Mark mark;
};

struct Parsed {
  Job job;
  std::map<std::string, Origin, std::less<>> origins;
  YAML::Mark fixed_mark;
  bool study_ok = true;
};

bool scalar_is(const YAML::Node& n, const std::vector<std::string>& choices) {
  return n.IsScalar() && std::find(choices.begin(), choices.end(), n.Scalar()) != choices.end();
}

bool valid_name(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '.' || c == '-';
  });
}

// Positions of the first case of a dimension given twice (by canonical value), if any.
std::optional<std::pair<std::size_t, std::size_t>> first_repeat(const SweepDim& dim) {
  const std::size_t n = dim.size();
  if (dim.members.size() == 1 &&
      std::all_of(dim.values[0].begin(), dim.values[0].end(),
                  [](const ParamValue& v) { return std::holds_alternative<double>(v); })) {
    // One numeric key (the common case, up to a million values): sort, compare neighbours.
    // Values are canonical, so equal canonical text is equal doubles.
    std::vector<std::pair<double, std::size_t>> sorted(n);
    for (std::size_t i = 0; i < n; ++i) sorted[i] = {std::get<double>(dim.values[0][i]), i};
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 1; i < n; ++i)
      if (sorted[i].first == sorted[i - 1].first)
        return std::make_pair(sorted[i - 1].second, sorted[i].second);
    return std::nullopt;
  }
  std::unordered_map<std::string, std::size_t> seen;
  seen.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::string key;
    for (std::size_t m = 0; m < dim.members.size(); ++m) {
      key += canonical_text(dim.values[m][i]);
      key += '\x1f';
    }
    const auto [it, fresh] = seen.emplace(std::move(key), i);
    if (!fresh) return std::make_pair(it->second, i);
  }
  return std::nullopt;
}

std::string describe_case(const SweepDim& dim, std::size_t i) {
  std::string s;
  for (std::size_t m = 0; m < dim.members.size(); ++m) {
    if (m) s += ", ";
    s += dim.members[m] + " = " + canonical_text(dim.values[m][i]);
  }
  return s;
}

// Reports a dimension that holds one case twice: the cube would have two cells of one case id,
// and only one of them would ever be filled.
bool report_repeat(Reader& r, const SweepDim& dim, const YAML::Mark& mark, const std::string& path) {
  const auto rep = first_repeat(dim);
  if (!rep) return false;
  const bool single = dim.members.size() == 1;
  r.add(mark, path,
        std::string(single ? "value " : "case (") + describe_case(dim, rep->second) +
            (single ? "" : ")") + " is given twice (positions " + std::to_string(rep->first) +
            " and " + std::to_string(rep->second) +
            ", counting from 0" +
            (single && find_parameter(dim.members[0]) != nullptr &&
                     is_dimensional(find_parameter(dim.members[0])->quantity)
                 ? ", in SI " + std::string(si_unit(find_parameter(dim.members[0])->quantity))
                 : std::string()) +
            "); give each value once");
  return true;
}

// Values of one swept key: a scalar, a list, {from, to, step} or {linspace: [a, b, n]}.
// Structured keys take a list of whole values (or one value); never their elements.
std::vector<ParamValue> sweep_values(Reader& r, const ParamInfo& info, const YAML::Node& node,
                                     const std::string& path) {
  std::vector<ParamValue> out;
  auto convert = [&](const YAML::Node& item) {
    try {
      out.push_back(detail::value_from_yaml(info, item, r.bare, r.base_dir));
    } catch (const YamlValueError& e) {
      r.add(e.mark, path, e.what());
    }
  };
  if (node.IsSequence()) {
    if (node.size() == 0) {
      r.add(node.Mark(), path, "empty list: a swept key needs at least one value");
      return out;
    }
    if (node.size() > kMaxListValues) {
      r.add(node.Mark(), path, "list of " + std::to_string(node.size()) + " values; at most " +
                                   std::to_string(kMaxListValues) + " (as for ranges)");
      return out;
    }
    for (const auto& item : node) {
      if (!detail::is_structured(info) && !item.IsScalar()) {
        r.add(item.Mark(), path,
              "list elements must be single values, got " + detail::node_kind(item));
        continue;
      }
      convert(item);
    }
    // A key of two quantities (headway: distances or times) takes one of them per list: the
    // cube's coordinate is numbers in SI or texts, not both.
    if (info.also && !out.empty()) {
      const bool text = std::holds_alternative<std::string>(out.front());
      for (const auto& v : out)
        if (std::holds_alternative<std::string>(v) != text) {
          r.add(node.Mark(), path,
                "a list mixes values of two kinds (" + std::string(quantity_name(info.quantity)) +
                    ", " + std::string(quantity_name(*info.also)) + "); give all of one kind");
          out.clear();
          break;
        }
    }
    return out;
  }
  if (!detail::is_structured(info) && node.IsMap()) {
    if (!detail::is_range(node)) {
      r.add(node.Mark(), path,
            "expected a value, a list, {from, to, step} or {linspace: [a, b, n]}, got a mapping");
      return out;
    }
    if (info.quantity == Quantity::Text) {
      r.add(node.Mark(), path, "a range needs numbers; " + info.name + " takes names");
      return out;
    }
    try {
      for (double v : detail::expand_range(info.name, info.quantity, node, r.bare)) {
        try {
          check_parameter(info, v);
          out.push_back(v);
        } catch (const ParamError& e) {
          r.add(node.Mark(), path, std::string(e.what()) + " (a value of this range)");
          return {};
        }
      }
    } catch (const YamlValueError& e) {
      r.add(e.mark, path, e.what());
    }
    return out;
  }
  convert(node);
  return out;
}

// Looks up a parameter key for the study, reporting unknown keys, keys of the other study, and
// keys given twice (fixed and swept, or swept twice).
const ParamInfo* claim_key(Reader& r, Parsed& p, const YAML::Node& key_node,
                           const std::string& path) {
  const std::string key = key_node.IsScalar() ? key_node.Scalar() : std::string();
  if (r.duplicate_positions.count(key_node.Mark().pos) > 0) return nullptr;  // reported already
  if (!key_node.IsScalar() || key.empty()) {
    r.add(key_node.Mark(), path, "parameter names are plain words, got " + detail::node_kind(key_node));
    return nullptr;
  }
  try {
    const ParamInfo& info = detail::lookup_for_study(key, p.study_ok ? p.job.study : "");
    const auto it = p.origins.find(key);
    if (it != p.origins.end()) {
      const bool was_fixed = it->second.path.rfind("fixed.", 0) == 0;
      r.add(key_node.Mark(), path,
            quote(key) + (was_fixed ? " is both fixed (" : " is swept twice (also ") +
                it->second.path + " at line " + std::to_string(it->second.mark.line + 1) +
                "); give each parameter once");
      return nullptr;
    }
    p.origins.emplace(key, Origin{path, key_node.Mark()});
    return &info;
  } catch (const ParamError& e) {
    r.add(key_node.Mark(), path, e.what());
    return nullptr;
  }
}

void read_fixed(Reader& r, Parsed& p, const YAML::Node& fixed) {
  if (fixed.IsNull()) return;
  if (!fixed.IsMap()) {
    r.add(fixed.Mark(), "fixed", "expected a mapping of parameters (key: value), got " +
                                     detail::node_kind(fixed));
    return;
  }
  for (const auto& kv : fixed) {
    const std::string path = "fixed." + kv.first.Scalar();
    const ParamInfo* info = claim_key(r, p, kv.first, path);
    if (info == nullptr) continue;
    if (!detail::is_structured(*info) && (kv.second.IsSequence() || detail::is_range(kv.second))) {
      r.add(kv.second.Mark(), path,
            "fixed parameters take one value; move lists and ranges under sweep");
      continue;
    }
    try {
      p.job.fixed[info->name] = detail::value_from_yaml(*info, kv.second, r.bare, r.base_dir);
    } catch (const YamlValueError& e) {
      r.add(e.mark, path, e.what());
    }
  }
}

void read_block_keys(Reader& r, Parsed& p, const YAML::Node& body, const std::string& path,
                     bool zip, int number) {
  if (!body.IsMap() || body.size() == 0) {
    r.add(body.Mark(), path,
          std::string("expected a non-empty mapping of swept keys, got ") + detail::node_kind(body));
    return;
  }
  SweepDim zip_dim;
  zip_dim.name = "zip" + std::to_string(number);
  std::string first_key;
  for (const auto& kv : body) {
    const std::string sub = path + "." + kv.first.Scalar();
    const ParamInfo* info = claim_key(r, p, kv.first, sub);
    if (info == nullptr) continue;
    std::vector<ParamValue> values = sweep_values(r, *info, kv.second, sub);
    if (values.empty()) continue;
    if (!zip) {
      SweepDim dim{info->name, {info->name}, {std::move(values)}};
      if (!report_repeat(r, dim, kv.second.Mark(), sub)) p.job.dims.push_back(std::move(dim));
      continue;
    }
    if (!zip_dim.values.empty() && values.size() != zip_dim.size()) {
      r.add(kv.first.Mark(), sub,
            "zip lists must have equal lengths: " + first_key + " has " +
                std::to_string(zip_dim.size()) + " values, " + info->name + " has " +
                std::to_string(values.size()));
      continue;
    }
    if (first_key.empty()) first_key = info->name;
    zip_dim.members.push_back(info->name);
    zip_dim.values.push_back(std::move(values));
  }
  if (zip && !zip_dim.members.empty() && !report_repeat(r, zip_dim, body.Mark(), path))
    p.job.dims.push_back(std::move(zip_dim));
}

void read_list_block(Reader& r, Parsed& p, const YAML::Node& body, const std::string& path,
                     int number) {
  if (!body.IsSequence() || body.size() == 0) {
    r.add(body.Mark(), path,
          "expected a non-empty list of cases (each a mapping key: value), got " +
              detail::node_kind(body));
    return;
  }
  if (body.size() > kMaxListValues) {
    r.add(body.Mark(), path, "list of " + std::to_string(body.size()) + " cases; at most " +
                                 std::to_string(kMaxListValues) + " (as for ranges)");
    return;
  }
  SweepDim dim;
  dim.name = "list" + std::to_string(number);
  const YAML::Node first = body[0];
  if (!first.IsMap() || first.size() == 0) {
    r.add(first.Mark(), path + "[0]", "expected a mapping key: value, got " + detail::node_kind(first));
    return;
  }
  std::vector<const ParamInfo*> infos;
  for (const auto& kv : first) {
    const ParamInfo* info = claim_key(r, p, kv.first, path + "." + kv.first.Scalar());
    if (info == nullptr) return;
    infos.push_back(info);
    dim.members.push_back(info->name);
  }
  dim.values.assign(infos.size(), {});
  bool ok = true;
  for (std::size_t c = 0; c < body.size(); ++c) {
    const YAML::Node item = body[c];
    const std::string ipath = path + "[" + std::to_string(c) + "]";
    if (!item.IsMap()) {
      r.add(item.Mark(), ipath, "expected a mapping key: value, got " + detail::node_kind(item));
      ok = false;
      continue;
    }
    for (const auto& kv : item) {
      const std::string& key = kv.first.Scalar();
      if (std::find(dim.members.begin(), dim.members.end(), key) == dim.members.end()) {
        r.add(kv.first.Mark(), ipath + "." + key,
              "every case of a list block has the same keys as the first (" + [&] {
                std::string s;
                for (const auto& m : dim.members) { if (!s.empty()) s += ", "; s += m; }
                return s;
              }() + ")");
        ok = false;
      }
    }
    for (std::size_t m = 0; m < infos.size(); ++m) {
      const YAML::Node v = item[dim.members[m]];
      if (!v) {
        r.add(item.Mark(), ipath, "missing " + dim.members[m] +
                                      " (every case of a list block has the same keys as the first)");
        ok = false;
        continue;
      }
      if (!detail::is_structured(*infos[m]) && !v.IsScalar()) {
        r.add(v.Mark(), ipath + "." + dim.members[m],
              "a list block gives one value per key and case, got " + detail::node_kind(v));
        ok = false;
        continue;
      }
      try {
        dim.values[m].push_back(detail::value_from_yaml(*infos[m], v, r.bare, r.base_dir));
      } catch (const YamlValueError& e) {
        r.add(e.mark, ipath + "." + dim.members[m], e.what());
        ok = false;
      }
    }
  }
  if (ok && !report_repeat(r, dim, body.Mark(), path)) p.job.dims.push_back(std::move(dim));
}

void read_sweep(Reader& r, Parsed& p, const YAML::Node& sweep) {
  if (sweep.IsNull()) return;
  if (!sweep.IsSequence()) {
    r.add(sweep.Mark(), "sweep",
          "expected a list of blocks (- grid: ..., - zip: ..., - list: ...), got " +
              detail::node_kind(sweep));
    return;
  }
  if (sweep.size() == 0) {
    r.add(sweep.Mark(), "sweep", "empty list: give at least one block, or remove sweep");
    return;
  }
  int zips = 0, lists = 0;
  for (std::size_t b = 0; b < sweep.size(); ++b) {
    const YAML::Node block = sweep[b];
    const std::string path = "sweep[" + std::to_string(b) + "]";
    if (!block.IsMap() || block.size() != 1) {
      r.add(block.Mark(), path, "each block is one of grid:, zip: or list:, got " +
                                    (block.IsMap() ? std::to_string(block.size()) + " keys"
                                                   : detail::node_kind(block)));
      continue;
    }
    const auto kv = *block.begin();
    const std::string kind = kv.first.Scalar();
    if (kind == "grid") {
      read_block_keys(r, p, kv.second, path + ".grid", false, 0);
    } else if (kind == "zip") {
      read_block_keys(r, p, kv.second, path + ".zip", true, ++zips);
    } else if (kind == "list") {
      read_list_block(r, p, kv.second, path + ".list", ++lists);
    } else {
      std::string message = "unknown block " + quote(kind) + "; expected grid, zip or list";
      const std::string guess = detail::closest_match(kind, {"grid", "zip", "list"});
      if (!guess.empty()) message += " (did you mean " + quote(guess) + "?)";
      r.add(kv.first.Mark(), path + "." + kind, message);
    }
  }
}

void read_outputs(Reader& r, Parsed& p, const YAML::Node& outputs) {
  if (!outputs.IsSequence() && !outputs.IsScalar()) {
    r.add(outputs.Mark(), "outputs", "expected a list of output names, got " + detail::node_kind(outputs));
    return;
  }
  if (outputs.IsSequence() && outputs.size() == 0) {
    r.add(outputs.Mark(), "outputs", "empty list: name at least one output, or remove outputs");
    return;
  }
  std::vector<std::string> known{"histories"};
  if (p.study_ok)
    for (const auto& o : outputs_for(p.job.study)) known.push_back(o.name);
  std::vector<YAML::Node> items;
  if (outputs.IsScalar())
    items.push_back(outputs);
  else
    for (const auto& o : outputs) items.push_back(o);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const YAML::Node& o = items[i];
    const std::string path = "outputs[" + std::to_string(i) + "]";
    if (!o.IsScalar()) {
      r.add(o.Mark(), path, "expected an output name, got " + detail::node_kind(o));
      continue;
    }
    const std::string& name = o.Scalar();
    if (p.study_ok && std::find(known.begin(), known.end(), name) == known.end()) {
      std::string message = "unknown output " + quote(name) + " of a " + p.job.study + " study";
      const std::string guess = detail::closest_match(name, known);
      if (!guess.empty()) message += "; did you mean " + quote(guess) + "?";
      r.add(o.Mark(), path, message);
      continue;
    }
    if (name == "histories") {
      p.job.histories = true;
      continue;
    }
    if (std::find(p.job.outputs.begin(), p.job.outputs.end(), name) != p.job.outputs.end()) {
      r.add(o.Mark(), path, "output " + quote(name) + " is listed twice");
      continue;
    }
    p.job.outputs.push_back(name);
  }
}

void read_top(Reader& r, Parsed& p, const YAML::Node& root) {
  const YAML::Mark top;
  for (const auto& kv : root) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("?");
    if (std::find(kTopKeys.begin(), kTopKeys.end(), key) != kTopKeys.end()) continue;
    std::string message = "unknown key " + quote(key) +
                          "; a job file has guideway, name, study, solver, units, fixed, sweep, "
                          "outputs and description";
    std::string guess = detail::closest_match(key, kTopKeys);
    if (!guess.empty()) {
      message += " (did you mean " + quote(guess) + "?)";
    } else if (find_parameter(key) != nullptr) {
      message += " (parameters go under fixed: or sweep:)";
    }
    r.add(kv.first.Mark(), key, message);
  }
  const YAML::Node version = root["guideway"];
  if (!version)
    r.add(top, "guideway", "missing: the format version line `guideway: 1` is required");
  else if (!version.IsScalar() || version.Scalar() != "1")
    r.add(version.Mark(), "guideway",
          "expected format version 1, got " + detail::node_kind(version));

  const YAML::Node name = root["name"];
  if (!name)
    r.add(top, "name", "missing: a job needs a name (letters, digits, _ . -), which names results/<name>.h5");
  else if (!name.IsScalar() || !valid_name(name.Scalar()))
    r.add(name.Mark(), "name",
          "expected a name of letters, digits, _ . and - (it names results/<name>.h5), got " +
              detail::node_kind(name));
  else
    p.job.name = name.Scalar();

  p.job.study = "response";
  if (const YAML::Node study = root["study"]) {
    if (!scalar_is(study, {"response", "design"})) {
      r.add(study.Mark(), "study", "expected response or design, got " + detail::node_kind(study));
      p.study_ok = false;
    } else {
      p.job.study = study.Scalar();
    }
  }
  p.job.solver = "partial";
  if (const YAML::Node solver = root["solver"]) {
    if (!scalar_is(solver, {"partial", "coupled", "auto"}))
      r.add(solver.Mark(), "solver",
            "expected partial, coupled or auto, got " + detail::node_kind(solver));
    else
      p.job.solver = solver.Scalar();
  }
  if (const YAML::Node description = root["description"]) {
    if (!description.IsScalar() || description.Scalar().find('\n') != std::string::npos) {
      r.add(description.Mark(), "description", "expected one line of text, got " +
                                                   (description.IsScalar() ? std::string("several lines")
                                                                           : detail::node_kind(description)));
    } else {
      // An escape such as "\0" or "\x07" puts a control character into the text (a NUL would cut the
      // description stored in the cube): one line of printable text only.
      const std::string& text = description.Scalar();
      for (const char c : text) {
        const auto u = static_cast<unsigned char>(c);
        if ((u < 0x20 && c != '\t') || u == 0x7F) {
          char buf[96];
          std::snprintf(buf, sizeof buf, "control character 0x%02X in the text: expected one line of printable text", u);
          r.add(description.Mark(), "description", buf);
          break;
        }
      }
    }
  }
  if (const YAML::Node units = root["units"]) {
    if (!scalar_is(units, {"si", "us"})) {
      r.add(units.Mark(), "units",
            "expected si (bare numbers are SI; output in SI) or us (output in US customary "
            "units), got " + detail::node_kind(units));
    } else {
      p.job.units = units.Scalar();
      if (p.job.units == "si") r.bare = BareNumbers::SI;
    }
  }
  if (const YAML::Node fixed = root["fixed"]) {
    p.fixed_mark = fixed.Mark();
    read_fixed(r, p, fixed);
  }
  if (const YAML::Node sweep = root["sweep"]) read_sweep(r, p, sweep);
  if (const YAML::Node outputs = root["outputs"]) read_outputs(r, p, outputs);
}

// Completes the cases (defaults, required keys, conflicts) and reports each distinct problem
// once, at the line of the key it names (or of fixed: for a missing key).
void check_cases(Reader& r, const Parsed& p) {
  const Job& job = p.job;
  const std::size_t n = job.case_count();
  const std::size_t checked = n <= kMaxCasesChecked ? n : 1;
  struct Seen {
    std::size_t first = 0;
    std::size_t count = 0;
    std::string key;
  };
  std::map<std::string, Seen> seen;  // by key + message
  std::vector<std::string> order;
  for (std::size_t i = 0; i < checked; ++i) {
    const CaseSpec spec = job.case_spec(i);
    for (const auto& e : parameter_problems(spec.study, spec.solver, spec.params)) {
      const std::string id = e.key() + "\n" + e.what();
      auto [it, fresh] = seen.emplace(id, Seen{i, 0, e.key()});
      if (fresh) order.push_back(id);
      ++it->second.count;
    }
  }
  for (const auto& id : order) {
    const Seen& s = seen.at(id);
    std::string message = id.substr(id.find('\n') + 1);
    if (checked > 1 && s.count < checked)
      message += " (in " + std::to_string(s.count) + " of " + std::to_string(checked) +
                 " cases, the first being case " + std::to_string(s.first) + ")";
    const auto origin = p.origins.find(s.key);
    if (origin != p.origins.end()) {
      r.add(origin->second.mark, origin->second.path, message);
    } else {
      const bool missing = message.rfind("missing", 0) == 0;
      r.add(p.fixed_mark, s.key, message + (missing ? "; add it under fixed: or sweep:" : ""));
    }
  }
}

std::string hash_number(double x) {
  // 15 significant digits: the same physical value however it was typed ("100 ft" or 30.48,
  // a range's accumulated steps) hashes the same.
  if (x == 0.0) x = 0.0;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.15g", x);
  return buf;
}

}  // namespace

std::size_t Job::case_count() const {
  std::size_t n = 1;
  for (const auto& d : dims) n *= d.size();
  return n;
}

std::vector<std::size_t> Job::shape() const {
  std::vector<std::size_t> s;
  for (const auto& d : dims) s.push_back(d.size());
  return s;
}

std::vector<std::size_t> Job::unravel(std::size_t flat) const {
  std::vector<std::size_t> index(dims.size());
  for (std::size_t i = dims.size(); i-- > 0;) {
    const std::size_t n = dims[i].size();
    index[i] = n == 0 ? 0 : flat % n;
    flat = n == 0 ? 0 : flat / n;
  }
  return index;
}

CaseSpec Job::case_spec(std::size_t flat) const {
  CaseSpec spec;
  spec.study = study;
  spec.solver = solver;
  spec.params = fixed;
  spec.histories = histories;
  spec.outputs = outputs;
  const std::vector<std::size_t> index = unravel(flat);
  for (std::size_t d = 0; d < dims.size(); ++d)
    for (std::size_t m = 0; m < dims[d].members.size(); ++m)
      spec.params[dims[d].members[m]] = dims[d].values[m][index[d]];
  return spec;
}

std::string Job::case_id(std::size_t flat) const { return case_id_of(case_spec(flat)); }

std::string case_id_of(const CaseSpec& spec) {
  const ParamSet done = complete_parameters(spec.study, spec.solver, spec.params);
  std::string text = "guideway case 1\nstudy=" + spec.study + "\nsolver=" + spec.solver + "\n";
  for (const auto& [key, value] : done) {
    text += key;
    text += '=';
    if (const auto* d = std::get_if<double>(&value))
      text += hash_number(*d);
    else
      text += canonical_text(value);
    text += '\n';
  }
  return sha256_hex(text).substr(0, 16);
}

namespace {

// Product of the dimension sizes, or nullopt when it does not fit in 64 bits.
std::optional<std::uint64_t> checked_case_count(const std::vector<SweepDim>& dims, std::string& shape) {
  std::uint64_t n = 1;
  bool overflow = false;
  for (const auto& d : dims) {
    if (!shape.empty()) shape += " x ";
    shape += std::to_string(d.size());
    std::uint64_t next = 0;
    if (__builtin_mul_overflow(n, static_cast<std::uint64_t>(d.size()), &next)) overflow = true;
    n = next;
  }
  if (overflow) return std::nullopt;
  return n;
}

std::string count_text(const std::vector<SweepDim>& dims) {
  double log2 = 0;
  for (const auto& d : dims) log2 += std::log2(static_cast<double>(std::max<std::size_t>(d.size(), 1)));
  char buf[64];
  std::snprintf(buf, sizeof buf, "about 2^%.0f", log2);
  return buf;
}

}  // namespace

std::string format_bytes(double bytes) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (bytes >= 1000 && u < 6) {
    bytes /= 1000;
    ++u;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, bytes < 10 && u > 0 ? "%.1f %s" : "%.0f %s", bytes, units[u]);
  return buf;
}

JobEstimate estimate_job(const Job& job) {
  // Largest value of a key over the fixed parameters and every swept value (an upper bound for
  // the largest case: dimensions are bounded independently).
  auto largest = [&job](const char* key, double fallback) {
    double best = -1;
    if (const auto v = find_number(job.fixed, key)) best = *v;
    for (const auto& d : job.dims)
      for (std::size_t m = 0; m < d.members.size(); ++m)
        if (d.members[m] == key)
          for (const auto& v : d.values[m])
            if (const double* x = std::get_if<double>(&v)) best = std::max(best, *x);
    return best < 0 ? fallback : best;
  };
  const double k = largest("k", 1);
  const double modes = largest("modes", k);
  const double harmonics = largest("harmonics", 2 * k);
  const double steps = largest("steps_per_span", 256);
  const double la = largest("La", 0), lp = largest("Lp", 0);
  // Per case: the record in the journal and the writer's queue, its id and index (~1 kB), and
  // the outputs: about 30 scalars, 8 harmonic series and 2 per-span series, twice (record and
  // cube cell).
  double doubles = 2 * (30 + 8 * harmonics + 2 * k);
  if (job.histories) {
    // Histories: one period of the pad deflections and accelerations (5 series of k * steps
    // samples) and the passage (steps * (k + La + Lp + 1) samples of s and of every span).
    const double period = steps * k;
    const double passage = steps * (k + la + lp + 1);
    doubles += 2 * (5 * period + passage * (k + 1));
  }
  JobEstimate e;
  e.bytes_per_case = 1024 + 8 * doubles;
  const double n = static_cast<double>(job.case_count());
  e.bytes = n * e.bytes_per_case;
  // Time: the reference partial case (k = 3, 3 modes, 256 steps, 6 harmonics) takes ~134 us; the
  // cost grows with steps * k * modes. Coupled cases cost ~50 times more, designs ~30 partial
  // solves. Rough by design: it says minutes or days, not seconds.
  double t = 134e-6 * (steps / 256) * (k * modes / 9) * std::max(1.0, harmonics / 6);
  if (job.solver == "coupled" || job.solver == "auto") t *= 50;
  if (job.study == "design") t *= 30;
  e.seconds_per_case = t;
  e.seconds = n * t;
  return e;
}

namespace {
// Runs a yaml-cpp step; its errors become the job's diagnostic (malformed text, or a document the
// library cannot read), thrown as a JobError.
template <class Step>
void with_yaml_errors(Reader& r, Step&& step) {
  try {
    step();
  } catch (const YAML::ParserException& e) {
    r.add(e.mark, "", "malformed YAML: " + e.msg);
    throw JobError(std::move(r.diags));
  } catch (const YAML::Exception& e) {
    r.add(e.mark, "", "cannot read YAML: " + e.msg);
    throw JobError(std::move(r.diags));
  }
}
}  // namespace

Job parse_job(const std::string& yaml_text, const std::string& file_label, const JobLimits& limits,
              BareNumbers bare) {
  Reader r{file_label, {}, {}, {}, {}};
  r.bare = bare;
  r.base_dir = std::filesystem::path(file_label).parent_path();
  // Bytes first: a job file is UTF-8 text without NUL (a NUL would cut the job text stored in
  // the cube; other bytes would break every reader of it).
  if (const std::size_t nul = yaml_text.find('\0'); nul != std::string::npos) {
    r.add(mark_at(yaml_text, nul), "", "NUL byte in the job file: a job file is UTF-8 text");
    throw JobError(std::move(r.diags));
  }
  if (const std::size_t bad = invalid_utf8(yaml_text); bad != std::string::npos) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "byte 0x%02X is not UTF-8: a job file is UTF-8 text",
                  static_cast<unsigned>(static_cast<unsigned char>(yaml_text[bad])));
    r.add(mark_at(yaml_text, bad), "", buf);
    throw JobError(std::move(r.diags));
  }
  // Then the YAML events, before any node is built: one document, bounded alias expansion.
  {
    std::istringstream in(yaml_text);
    ExpansionCounter counter(kMaxYamlNodes);
    try {
      with_yaml_errors(r, [&] {
        YAML::Parser parser(in);
        while (parser.HandleNextDocument(counter)) {
        }
      });
    } catch (const ExpansionCounter::TooLarge&) {
      r.add(YAML::Mark(), "",
            "the YAML would expand to more than " + std::to_string(kMaxYamlNodes) +
                " nodes (anchors and aliases repeated); a job file this large is refused");
      throw JobError(std::move(r.diags));
    } catch (const ExpansionCounter::LongList& e) {
      r.add(e.mark, e.key, "a list of more than " + std::to_string(e.limit) +
                            " entries; lists are capped at " + std::to_string(e.limit) +
                            " values, as ranges are");
      throw JobError(std::move(r.diags));
    } catch (const ExpansionCounter::SecondDocument& e) {
      r.add(e.mark, "", "a second YAML document: a job file holds one document (remove the --- "
                        "line and what follows, or split the file)");
      throw JobError(std::move(r.diags));
    }
  }
  YAML::Node root;
  with_yaml_errors(r, [&] { root = YAML::Load(yaml_text); });
  if (!root.IsMap()) {
    r.add(root.IsNull() ? YAML::Mark() : root.Mark(), "",
          root.IsNull() ? "empty job file: expected guideway: 1, name, study, fixed, sweep ..."
                        : "a job file is a mapping (guideway: 1, name: ..., ...), got " +
                              detail::node_kind(root));
    throw JobError(std::move(r.diags));
  }
  r.find_duplicates(root, "");
  Parsed p;
  p.fixed_mark = YAML::Mark();
  read_top(r, p, root);
  if (r.diags.empty()) {
    // The number of cases, with overflow checks, and the work limits, before any case is built.
    std::string shape;
    const auto count = checked_case_count(p.job.dims, shape);
    const YAML::Node sweep = root["sweep"];
    const YAML::Mark where = sweep ? sweep.Mark() : YAML::Mark();
    if (!count) {
      r.add(where, "sweep", "the sweep gives " + count_text(p.job.dims) + " cases (" + shape +
                                "): more than 2^64; at most " + std::to_string(limits.max_cases) +
                                " (--max-cases raises the limit)");
    } else if (*count > limits.max_cases) {
      r.add(where, "sweep", "the sweep gives " + std::to_string(*count) + " cases (" + shape +
                                "); at most " + std::to_string(limits.max_cases) +
                                " (--max-cases raises the limit)");
    } else {
      const JobEstimate e = estimate_job(p.job);
      if (e.bytes > limits.max_memory)
        r.add(where, "sweep", "the job would need about " + format_bytes(e.bytes) + " (" +
                                  std::to_string(*count) + " cases of " +
                                  format_bytes(e.bytes_per_case) +
                                  (p.job.histories ? ", histories included" : "") + "); at most " +
                                  format_bytes(limits.max_memory) +
                                  " (--max-memory raises the limit)");
    }
  }
  if (r.diags.empty()) check_cases(r, p);
  if (!r.diags.empty()) {
    std::stable_sort(r.diags.begin(), r.diags.end(), [](const auto& a, const auto& b) {
      return a.line != b.line ? a.line < b.line : a.column < b.column;
    });
    throw JobError(std::move(r.diags));
  }
  p.job.path = file_label;
  p.job.yaml_text = yaml_text;
  p.job.sha256 = sha256_hex(yaml_text);
  return std::move(p.job);
}

Job load_job(const std::filesystem::path& path, const JobLimits& limits, BareNumbers bare) {
  const std::string name = path.string();
  // /dev/zero, a FIFO, a socket or a directory are refused at once (bounded_file.h).
  detail::BoundedFile f = detail::read_bounded_file(name.c_str(), kMaxJobFileBytes);
  using detail::FileProblem;
  switch (f.problem) {
    case FileProblem::None: break;
    case FileProblem::Open:
      throw IoError("cannot read job file " + name + ": " +
                    (f.error == ENOENT ? std::string("no such file") : std::strerror(f.error)));
    case FileProblem::Stat:
    case FileProblem::Read: throw IoError("cannot read job file " + name + ": " + std::strerror(f.error));
    case FileProblem::Directory: throw IoError("cannot read job file " + name + ": it is a directory");
    case FileProblem::NotRegular:
      throw IoError("cannot read job file " + name + ": not a regular file (a device, FIFO or "
                    "socket); give the path of a YAML file");
    case FileProblem::TooLarge:  // the job's problem (exit 2), not an input/output failure
      throw UsageError("job file " + name + " is " + std::to_string(f.size) +
                       " bytes; a job file is at most " + std::to_string(kMaxJobFileBytes) +
                       " bytes (8 MiB): sweep with ranges or grids instead of long lists");
  }
  const std::string& text = f.text;
  return parse_job(text, name, limits, bare);
}

}  // namespace guideway
