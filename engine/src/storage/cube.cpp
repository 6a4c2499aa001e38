// The result cube (cube.h): assembly from the journal in plan order, atomic HDF5 writing with
// dimension scales, reading back, and merging of shard parts.
#include "guideway/cube.h"

#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <ctime>
#include <limits>
#include <set>
#include <sstream>
#include <unordered_map>

#include "guideway/errors.h"
#include "guideway/hdf5.h"
#include "guideway/job.h"
#include "guideway/journal.h"
#include "guideway/params.h"
#include "guideway/sweep.h"
#include "guideway/units.h"
#include "guideway/version.h"

namespace guideway {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const char* trailing_name(TrailingDim t) {
  switch (t) {
    case TrailingDim::Harmonic:
      return "harmonic";
    case TrailingDim::Span:
      return "span";
    case TrailingDim::Sample:
      return "sample";
    case TrailingDim::Station:
      return "station";
    case TrailingDim::Support:
      return "support";
    case TrailingDim::None:
      break;
  }
  return "";
}

TrailingDim trailing_from_name(const std::string& s) {
  if (s == "harmonic") return TrailingDim::Harmonic;
  if (s == "span") return TrailingDim::Span;
  if (s == "sample") return TrailingDim::Sample;
  if (s == "station") return TrailingDim::Station;
  if (s == "support") return TrailingDim::Support;
  return TrailingDim::None;
}

std::string join(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) {
    if (!out.empty()) out += ' ';
    out += w;
  }
  return out;
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::string iso8601_utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string units_of_parameter(const std::string& name) {
  const ParamInfo* info = find_parameter(name);
  if (info == nullptr) return "1";
  return std::string(si_unit(info->quantity));
}

CubeCoordinate coordinate_of(const std::string& name, const std::vector<ParamValue>& values) {
  CubeCoordinate c;
  c.name = name;
  c.text = !values.empty() && std::holds_alternative<std::string>(values.front());
  for (const auto& v : values) {
    if (c.text)
      c.texts.push_back(std::holds_alternative<std::string>(v) ? std::get<std::string>(v)
                                                               : canonical_text(v));
    else
      c.numbers.push_back(std::holds_alternative<double>(v) ? std::get<double>(v) : kNaN);
  }
  if (!c.text) c.units = units_of_parameter(name);
  return c;
}

TrailingDim trailing_of(Trailing t) {
  switch (t) {
    case Trailing::Harmonic:
      return TrailingDim::Harmonic;
    case Trailing::Span:
      return TrailingDim::Span;
    case Trailing::Station:
      return TrailingDim::Station;
    case Trailing::Support:
      return TrailingDim::Support;
    case Trailing::None:
      break;
  }
  return TrailingDim::None;
}

}  // namespace

std::vector<std::size_t> Cube::shape() const {
  std::vector<std::size_t> s;
  for (const auto& d : dims) s.push_back(d.size);
  return s;
}

std::size_t Cube::trailing_length(TrailingDim t) const {
  switch (t) {
    case TrailingDim::Harmonic:
      return harmonic;
    case TrailingDim::Span:
      return span;
    case TrailingDim::Sample:
      return sample;
    case TrailingDim::Station:
      return station;
    case TrailingDim::Support:
      return support;
    case TrailingDim::None:
      break;
  }
  return 1;
}

// ---------------------------------------------------------------- assembly

namespace {
void copy_le_doubles(std::vector<double>& data, std::size_t at, std::size_t n,
                     const unsigned char* bytes) {
  for (std::size_t k = 0; k < n; ++k) {
    std::uint64_t u = 0;
    for (int b = 0; b < 8; ++b) u |= static_cast<std::uint64_t>(bytes[8 * k + b]) << (8 * b);
    data[at + k] = std::bit_cast<double>(u);
  }
}
}  // namespace

CubeBuilder::CubeBuilder(const Job& job, const Plan& plan, const std::vector<OutputInfo>& catalogue)
    : job_(&job), plan_(&plan) {
  Cube& cube = cube_;
  for (const auto& d : job.dims) {
    CubeDim cd;
    cd.name = d.name;
    cd.size = d.size();
    cd.indexed = !(d.members.size() == 1 && d.members.front() == d.name);
    for (std::size_t m = 0; m < d.members.size(); ++m)
      cd.coords.push_back(coordinate_of(d.members[m], d.values.at(m)));
    cube.dims.push_back(std::move(cd));
  }
  cells_ = plan.ids.size();

  // Which outputs: the requested ones, else the study's (coupled-only ones only when the
  // coupled solver may run).
  std::vector<const OutputInfo*> chosen;
  std::vector<std::string> requested;
  for (const auto& name : job.outputs)
    if (name != "histories") requested.push_back(name);
  for (const auto& info : catalogue) {
    const bool wanted = requested.empty()
                            ? !(info.coupled_only && job.solver == "partial")
                            : std::find(requested.begin(), requested.end(), info.name) !=
                                  requested.end();
    if (wanted) chosen.push_back(&info);
  }
  for (const auto& name : requested) {
    bool known = false;
    for (const auto* c : chosen) known = known || c->name == name;
    if (!known) throw UsageError("output '" + name + "' is not an output of a " + job.study + " study");
  }

  bool any_harmonic = false, any_span = false, any_station = false, any_support = false;
  for (const auto* info : chosen) {
    any_harmonic = any_harmonic || info->trailing == Trailing::Harmonic;
    any_span = any_span || info->trailing == Trailing::Span;
    any_station = any_station || info->trailing == Trailing::Station;
    any_support = any_support || info->trailing == Trailing::Support;
  }
  // Trailing lengths start at 1 and grow (re-striding the arrays) when a longer case appears:
  // the result is max over cases, whatever the order records arrive in.
  cube.harmonic = any_harmonic ? 1 : 0;
  cube.span = any_span ? 1 : 0;
  cube.station = any_station ? 1 : 0;
  cube.support = any_support ? 1 : 0;
  cube.sample = 0;
  for (const auto* info : chosen) {
    CubeVariable v;
    v.name = info->name;
    v.units = info->units;
    v.long_name = info->long_name;
    v.trailing = trailing_of(info->trailing);
    v.data.assign(cells_ * cube.trailing_length(v.trailing), kNaN);
    output_index_.emplace(v.name, cube.outputs.size());
    cube.outputs.push_back(std::move(v));
  }
  cube.status.assign(cells_, 0);
  cube.case_id = plan.ids;
  cube.error.assign(cells_, "");
  cube.solver_used.assign(cells_, "");

  // Cells of each id (an id may fill several cells), owned by this shard.
  next_cell_.assign(cells_, cells_);
  std::unordered_map<std::string_view, std::size_t> last_cell;
  for (std::size_t i = 0; i < cells_; ++i) {
    if (!plan.shard.owns(i)) continue;
    auto [it, inserted] = last_cell.try_emplace(plan.ids[i], i);
    if (inserted) {
      first_cell_.emplace(plan.ids[i], i);
    } else {
      next_cell_[it->second] = i;
      it->second = i;
    }
  }
}

void CubeBuilder::restride(CubeVariable& v, std::size_t old_t, std::size_t new_t) {
  std::vector<double> data(cells_ * new_t, kNaN);
  for (std::size_t i = 0; i < cells_; ++i)
    std::copy_n(v.data.begin() + static_cast<std::ptrdiff_t>(i * old_t), old_t,
                data.begin() + static_cast<std::ptrdiff_t>(i * new_t));
  v.data = std::move(data);
}

void CubeBuilder::grow(TrailingDim t, std::size_t needed) {
  std::size_t& current = t == TrailingDim::Harmonic  ? cube_.harmonic
                         : t == TrailingDim::Span    ? cube_.span
                         : t == TrailingDim::Station ? cube_.station
                         : t == TrailingDim::Support ? cube_.support
                                                     : cube_.sample;
  if (needed <= current) return;
  for (auto& v : cube_.outputs)
    if (v.trailing == t) restride(v, current, needed);
  if (t == TrailingDim::Sample)
    for (auto& [name, v] : histories_) restride(v, current, needed);
  current = needed;
}

CubeVariable& CubeBuilder::history(std::string_view name) {
  auto it = histories_.find(name);
  if (it == histories_.end()) {
    CubeVariable v;
    v.name = std::string(name);
    v.units = "1";  // the engine's histories are in the report's nondimensional units
    v.long_name = "time history: " + v.name;
    v.trailing = TrailingDim::Sample;
    v.data.assign(cells_ * cube_.sample, kNaN);
    it = histories_.emplace(v.name, std::move(v)).first;
  }
  return it->second;
}

// The one fill routine behind both kinds of record: `outputs(visit)` / `histories(visit)` call
// visit(name, count, copy) where copy(data, at, n) writes the first n values at data[at...].
template <class Outputs, class Histories>
void CubeBuilder::fill(std::string_view case_id, CaseStatus status, std::string_view solver_used,
                       std::string_view error, Outputs&& outputs, Histories&& histories) {
  const auto cell = first_cell_.find(case_id);
  if (cell == first_cell_.end()) return;  // not in this plan (or another shard's)
  outputs([&](std::string_view name, std::size_t n, const auto&) {
    const auto it = output_index_.find(name);
    if (it != output_index_.end() && cube_.outputs[it->second].trailing != TrailingDim::None)
      grow(cube_.outputs[it->second].trailing, n);
  });
  if (job_->histories)
    histories([&](std::string_view name, std::size_t n, const auto&) {
      grow(TrailingDim::Sample, std::max<std::size_t>(n, 1));
      history(name);
    });
  for (std::size_t i = cell->second; i < cells_; i = next_cell_[i]) {
    cube_.status[i] = static_cast<std::uint8_t>(status);
    cube_.error[i] = error;
    cube_.solver_used[i] = solver_used;
    outputs([&](std::string_view name, std::size_t n, const auto& copy) {
      const auto it = output_index_.find(name);
      if (it == output_index_.end()) return;
      CubeVariable& v = cube_.outputs[it->second];
      const std::size_t t = cube_.trailing_length(v.trailing);
      copy(v.data, i * t, std::min(t, n));
    });
    if (job_->histories)
      histories([&](std::string_view name, std::size_t n, const auto& copy) {
        copy(history(name).data, i * cube_.sample, std::min(cube_.sample, n));
      });
  }
}

void CubeBuilder::add(const CaseRecord& r) {
  auto series = [](const std::map<std::string, std::vector<double>>& m) {
    return [&m](const auto& visit) {
      for (const auto& [name, values] : m) {
        const auto copy = [&values](std::vector<double>& data, std::size_t at, std::size_t n) {
          std::copy_n(values.begin(), n, data.begin() + static_cast<std::ptrdiff_t>(at));
        };
        visit(std::string_view(name), values.size(), copy);
      }
    };
  };
  fill(r.case_id, r.status, r.solver_used, r.error, series(r.outputs), series(r.histories));
}

void CubeBuilder::add(const Journal::RecordView& r) {
  auto series = [](const Journal::RecordView& view, bool histories) {
    return [&view, histories](const auto& visit) {
      const auto each = [&visit](std::string_view name, std::size_t n, const unsigned char* bytes) {
        const auto copy = [bytes](std::vector<double>& data, std::size_t at, std::size_t m) {
          copy_le_doubles(data, at, m, bytes);
        };
        visit(name, n, copy);
      };
      if (histories) view.for_each_history(each);
      else view.for_each_output(each);
    };
  };
  fill(r.case_id, r.status, r.solver_used, r.error, series(r, false), series(r, true));
}

void CubeBuilder::add_journal(const Journal& journal) {
  journal.for_each_latest_view([&](const Journal::RecordView& r) { add(r); });
}

Cube CubeBuilder::finish(const Journal& journal) {
  Cube cube = std::move(cube_);
  for (auto& [name, v] : histories_) cube.histories.push_back(std::move(v));
  histories_.clear();
  const Job& job = *job_;
  cube.attrs["engine_version"] = engine_version();
  cube.attrs["git_commit"] = git_commit();
  cube.attrs["job_sha256"] = job.sha256;
  cube.attrs["job_yaml"] = job.yaml_text;
  cube.attrs["job_name"] = job.name;
  cube.attrs["created"] = iso8601_utc_now();
  cube.attrs["study"] = job.study;
  cube.attrs["solver"] = job.solver;
  cube.attrs["journal_end"] = std::to_string(journal.end_offset());
  if (plan_->shard.partial())
    cube.attrs["shard"] = std::to_string(plan_->shard.index) + "/" + std::to_string(plan_->shard.count);
  return cube;
}

Cube assemble_cube(const Job& job, const Plan& plan, const Journal& journal,
                   const std::vector<OutputInfo>& catalogue) {
  CubeBuilder builder(job, plan, catalogue);
  builder.add_journal(journal);
  return builder.finish(journal);
}

// ---------------------------------------------------------------- writing

namespace {

std::vector<std::int64_t> iota64(std::size_t n, std::int64_t first) {
  std::vector<std::int64_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = first + static_cast<std::int64_t>(i);
  return v;
}

void write_cube_file(const Cube& cube, const std::filesystem::path& path) {
  h5::Node file = h5::create_file(path);
  const std::vector<std::size_t> shape = cube.shape();

  std::vector<h5::Node> scales;
  std::vector<std::string> dim_names;
  for (const auto& d : cube.dims) {
    dim_names.push_back(d.name);
    if (!d.indexed) {
      const CubeCoordinate& c = d.coords.front();
      h5::Node s = c.text ? file.write_strings(d.name, {d.size}, c.texts)
                          : file.write_doubles(d.name, {d.size}, c.numbers);
      s.make_scale(d.name);
      if (!c.text) s.set_attr("units", c.units);
      s.set_attr("long_name", d.name);
      scales.push_back(std::move(s));
      continue;
    }
    h5::Node s = file.write_int64(d.name, {d.size}, iota64(d.size, 0));
    s.make_scale(d.name);
    s.set_attr("units", std::string("1"));
    std::vector<std::string> members;
    for (const auto& c : d.coords) members.push_back(c.name);
    s.set_attr("long_name", "index of " + d.name + " (" + join(members) + ")");
    s.set_attr("guideway_members", join(members));
    for (const auto& c : d.coords) {
      h5::Node m = c.text ? file.write_strings(c.name, {d.size}, c.texts)
                          : file.write_doubles(c.name, {d.size}, c.numbers);
      if (!c.text) m.set_attr("units", c.units);
      m.set_attr("long_name", c.name);
      m.attach_scale(s, 0);
    }
    scales.push_back(std::move(s));
  }
  auto trailing_scale = [&](const h5::Node& where, TrailingDim t, std::size_t n,
                            std::int64_t first) -> h5::Node {
    h5::Node s = where.write_int64(trailing_name(t), {n}, iota64(n, first));
    s.make_scale(trailing_name(t));
    s.set_attr("units", std::string("1"));
    return s;
  };
  h5::Node harmonic_scale, span_scale;
  if (cube.harmonic > 0) harmonic_scale = trailing_scale(file, TrailingDim::Harmonic, cube.harmonic, 1);
  if (cube.span > 0) span_scale = trailing_scale(file, TrailingDim::Span, cube.span, 1);
  h5::Node station_scale, support_scale;  // 0-based indices (x_station gives the positions)
  if (cube.station > 0) station_scale = trailing_scale(file, TrailingDim::Station, cube.station, 0);
  if (cube.support > 0) support_scale = trailing_scale(file, TrailingDim::Support, cube.support, 0);

  // Zip/list members as CF auxiliary coordinates, so xarray lists them under coords.
  std::vector<std::string> aux;
  for (const auto& d : cube.dims)
    if (d.indexed)
      for (const auto& c : d.coords) aux.push_back(c.name);
  const std::string coordinates = join(aux);
  auto attach_sweep = [&](const h5::Node& d) {
    for (unsigned a = 0; a < scales.size(); ++a) d.attach_scale(scales[a], a);
    if (!coordinates.empty()) d.set_attr("coordinates", coordinates);
  };

  std::vector<std::string> output_names;
  for (const auto& v : cube.outputs) {
    output_names.push_back(v.name);
    std::vector<std::size_t> dims = shape;
    if (v.trailing != TrailingDim::None) dims.push_back(cube.trailing_length(v.trailing));
    h5::Node d = file.write_doubles(v.name, dims, v.data);
    d.set_attr("units", v.units);
    d.set_attr("long_name", v.long_name);
    if (v.trailing != TrailingDim::None) d.set_attr("guideway_trailing", std::string(trailing_name(v.trailing)));
    attach_sweep(d);
    if (v.trailing == TrailingDim::Harmonic) d.attach_scale(harmonic_scale, static_cast<unsigned>(shape.size()));
    if (v.trailing == TrailingDim::Span) d.attach_scale(span_scale, static_cast<unsigned>(shape.size()));
    if (v.trailing == TrailingDim::Station) d.attach_scale(station_scale, static_cast<unsigned>(shape.size()));
    if (v.trailing == TrailingDim::Support) d.attach_scale(support_scale, static_cast<unsigned>(shape.size()));
  }

  {
    h5::Node st = file.write_uint8("status", shape, cube.status);
    st.set_attr("long_name", std::string("case status"));
    st.set_attr("flag_values", std::vector<std::uint8_t>{0, 1, 2});
    st.set_attr("flag_meanings", std::string("pending done failed"));
    attach_sweep(st);
  }
  {
    h5::Node d = file.write_strings("case_id", shape, cube.case_id);
    d.set_attr("long_name", std::string("case id (hash of the canonical parameters)"));
    attach_sweep(d);
  }
  {
    h5::Node d = file.write_strings("error", shape, cube.error);
    d.set_attr("long_name", std::string("error message of a failed case"));
    attach_sweep(d);
  }
  {
    h5::Node d = file.write_strings("solver_used", shape, cube.solver_used);
    d.set_attr("long_name", std::string("solver that ran the case"));
    attach_sweep(d);
  }

  if (!cube.histories.empty()) {
    h5::Node group = file.create_group("histories");
    h5::Node sample_scale = trailing_scale(group, TrailingDim::Sample, cube.sample, 0);
    std::vector<std::size_t> dims = shape;
    dims.push_back(cube.sample);
    for (const auto& v : cube.histories) {
      h5::Node d = group.write_doubles(v.name, dims, v.data);
      d.set_attr("units", v.units);
      d.set_attr("long_name", v.long_name);
      attach_sweep(d);
      d.attach_scale(sample_scale, static_cast<unsigned>(shape.size()));
    }
  }

  file.set_attr("guideway_format", std::int64_t{1});
  for (const auto& [k, v] : cube.attrs) file.set_attr(k, v);
  file.set_attr("guideway_dims", join(dim_names));
  file.set_attr("guideway_outputs", join(output_names));
}

}  // namespace

void write_cube(const Cube& cube, const std::filesystem::path& path) {
  const std::filesystem::path tmp = path.string() + ".tmp-" + std::to_string(::getpid());
  try {
    write_cube_file(cube, tmp);  // every handle is closed when this returns
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw IoError(path.string() + ": cannot move the finished cube into place: " + ec.message());
  }
}

// ---------------------------------------------------------------- reading

Cube read_cube(const std::filesystem::path& path) {
  h5::Node file = h5::open_file_read(path);
  if (!file.has_attr("guideway_format") || !file.has_attr("guideway_dims"))
    throw IoError(path.string() + ": not a guideway result cube");
  if (file.attr_int("guideway_format") != 1)
    throw IoError(path.string() + ": cube format " + std::to_string(file.attr_int("guideway_format")) +
                  " is not supported (this engine reads format 1)");
  Cube cube;
  for (const char* key : {"engine_version", "git_commit", "job_sha256", "job_yaml", "job_name",
                          "created", "study", "solver", "shard"})
    if (file.has_attr(key)) cube.attrs[key] = file.attr_string(key);

  auto read_coord = [&](const std::string& name) {
    h5::Node d = file.open_dataset(name);
    CubeCoordinate c;
    c.name = name;
    c.text = d.element_kind() == h5::ElementKind::String;
    if (c.text)
      c.texts = d.read_strings();
    else
      c.numbers = d.read_doubles();
    if (d.has_attr("units") && !c.text) c.units = d.attr_string("units");
    return c;
  };
  for (const auto& name : split(file.attr_string("guideway_dims"))) {
    h5::Node s = file.open_dataset(name);
    CubeDim d;
    d.name = name;
    d.size = s.shape().empty() ? 1 : s.shape().front();
    d.indexed = s.has_attr("guideway_members");
    if (d.indexed)
      for (const auto& m : split(s.attr_string("guideway_members"))) d.coords.push_back(read_coord(m));
    else
      d.coords.push_back(read_coord(name));
    cube.dims.push_back(std::move(d));
  }
  if (file.has_child("harmonic")) cube.harmonic = file.open_dataset("harmonic").shape().front();
  if (file.has_child("span")) cube.span = file.open_dataset("span").shape().front();
  if (file.has_child("station")) cube.station = file.open_dataset("station").shape().front();
  if (file.has_child("support")) cube.support = file.open_dataset("support").shape().front();
  auto read_var = [&](const h5::Node& where, const std::string& name) {
    h5::Node d = where.open_dataset(name);
    CubeVariable v;
    v.name = name;
    if (d.has_attr("units")) v.units = d.attr_string("units");
    if (d.has_attr("long_name")) v.long_name = d.attr_string("long_name");
    if (d.has_attr("guideway_trailing")) v.trailing = trailing_from_name(d.attr_string("guideway_trailing"));
    v.data = d.read_doubles();
    return v;
  };
  for (const auto& name : split(file.attr_string("guideway_outputs")))
    cube.outputs.push_back(read_var(file, name));
  cube.status = file.open_dataset("status").read_uint8();
  cube.case_id = file.open_dataset("case_id").read_strings();
  cube.error = file.open_dataset("error").read_strings();
  cube.solver_used = file.open_dataset("solver_used").read_strings();
  if (file.has_child("histories")) {
    h5::Node group = file.open_group("histories");
    cube.sample = group.open_dataset("sample").shape().front();
    for (const auto& name : group.children()) {
      if (name == "sample") continue;
      CubeVariable v = read_var(group, name);
      v.trailing = TrailingDim::Sample;
      cube.histories.push_back(std::move(v));
    }
  }
  return cube;
}

CubeCounts count_cells(const Cube& cube) {
  Shard shard;
  if (auto it = cube.attrs.find("shard"); it != cube.attrs.end()) shard = parse_shard(it->second);
  CubeCounts c;
  for (std::size_t i = 0; i < cube.status.size(); ++i) {
    if (!shard.owns(i)) continue;
    if (cube.status[i] == 1)
      ++c.done;
    else if (cube.status[i] == 2)
      ++c.failed;
    else
      ++c.pending;
  }
  return c;
}

// ---------------------------------------------------------------- merging

namespace {

void merge_variables(std::vector<CubeVariable>& into, const Cube& merged, const Cube& part,
                     const std::vector<CubeVariable>& from, std::size_t cell) {
  for (const auto& pv : from) {
    auto it = std::find_if(into.begin(), into.end(),
                           [&](const CubeVariable& v) { return v.name == pv.name; });
    if (it == into.end()) continue;
    const std::size_t tm = merged.trailing_length(it->trailing);
    const std::size_t tp = part.trailing_length(pv.trailing);
    const std::size_t n = std::min(tm, tp);
    std::copy_n(pv.data.begin() + static_cast<std::ptrdiff_t>(cell * tp), n,
                it->data.begin() + static_cast<std::ptrdiff_t>(cell * tm));
  }
}

}  // namespace

Cube merge_cubes(const std::vector<Cube>& parts, const std::vector<std::string>& part_names,
                 MergeReport& report) {
  if (parts.empty()) throw UsageError("merge needs at least one part");
  const Cube& first = parts.front();
  auto attr = [](const Cube& c, const char* k) {
    auto it = c.attrs.find(k);
    return it == c.attrs.end() ? std::string() : it->second;
  };
  for (std::size_t p = 1; p < parts.size(); ++p) {
    if (attr(parts[p], "job_sha256") != attr(first, "job_sha256"))
      throw UsageError("cannot merge parts of different jobs: " + part_names[0] + " is job '" +
                       attr(first, "job_name") + "' (sha256 " +
                       attr(first, "job_sha256").substr(0, 12) + "...), " + part_names[p] +
                       " is job '" + attr(parts[p], "job_name") + "' (sha256 " +
                       attr(parts[p], "job_sha256").substr(0, 12) + "...)");
    if (!(parts[p].dims == first.dims) || parts[p].case_id != first.case_id)
      throw UsageError("cannot merge: " + part_names[p] + " has other dimensions or cases than " +
                       part_names[0] + " (written by another engine version?)");
  }

  Cube merged;
  merged.dims = first.dims;
  merged.attrs = first.attrs;
  merged.attrs.erase("shard");
  merged.attrs["created"] = iso8601_utc_now();
  merged.case_id = first.case_id;
  const std::size_t cells = first.cells();
  std::set<std::string> history_names;
  for (const auto& part : parts) {
    merged.harmonic = std::max(merged.harmonic, part.harmonic);
    merged.span = std::max(merged.span, part.span);
    merged.station = std::max(merged.station, part.station);
    merged.support = std::max(merged.support, part.support);
    merged.sample = std::max(merged.sample, part.sample);
    for (const auto& h : part.histories) history_names.insert(h.name);
  }
  for (const auto& v : first.outputs) {
    CubeVariable m = v;
    m.data.assign(cells * merged.trailing_length(m.trailing), kNaN);
    merged.outputs.push_back(std::move(m));
  }
  for (const auto& name : history_names) {
    CubeVariable m;
    for (const auto& part : parts)
      for (const auto& h : part.histories)
        if (h.name == name && m.name.empty()) m = h;
    m.data.assign(cells * merged.sample, kNaN);
    merged.histories.push_back(std::move(m));
  }
  merged.status.assign(cells, 0);
  merged.error.assign(cells, "");
  merged.solver_used.assign(cells, "");

  std::set<std::string> missing, duplicated;
  for (std::size_t i = 0; i < cells; ++i) {
    std::size_t owners = 0;
    for (const auto& part : parts) {
      if (part.status[i] == 0) continue;
      if (owners++ > 0) continue;  // first part that finished the cell wins
      merged.status[i] = part.status[i];
      merged.error[i] = part.error[i];
      merged.solver_used[i] = part.solver_used[i];
      merge_variables(merged.outputs, merged, part, part.outputs, i);
      merge_variables(merged.histories, merged, part, part.histories, i);
    }
    if (owners == 0) missing.insert(merged.case_id[i]);
    if (owners > 1) duplicated.insert(merged.case_id[i]);
  }
  report.missing.assign(missing.begin(), missing.end());
  report.duplicated.assign(duplicated.begin(), duplicated.end());
  return merged;
}

}  // namespace guideway
