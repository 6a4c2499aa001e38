// The result cube (cube.h): assembly from the journal in plan order, atomic HDF5 writing with
// dimension scales, reading back, and merging of shard parts.
#include "guideway/cube.h"

#include <sys/stat.h>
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

// Integer quantities: written as int64 when every finite value is a whole number.
bool integer_quantity(const std::string& name) {
  static const std::set<std::string, std::less<>> names = {
      "k", "modes", "harmonics", "iterations", "converged", "limiting_harmonic",
      "comfort_ok", "deck_accel_ok", "cars"};
  if (names.count(name) > 0) return true;
  const ParamInfo* info = find_parameter(name);
  return info != nullptr && info->quantity == Quantity::Integer;
}

constexpr std::int64_t kIntFill = -1;

// The int64 form of `v` when it is an integer quantity of whole numbers (NaN -> fill), else empty.
bool as_integers(const std::string& name, const std::vector<double>& v, std::vector<std::int64_t>& out,
                 bool& any_missing) {
  if (!integer_quantity(name)) return false;
  out.clear();
  any_missing = false;
  out.reserve(v.size());
  for (double x : v) {
    if (std::isnan(x)) {
      out.push_back(kIntFill);
      any_missing = true;
      continue;
    }
    if (!std::isfinite(x) || x != std::floor(x) || x < 0 || x > 9.0e15) return false;
    out.push_back(static_cast<std::int64_t>(x));
  }
  return true;
}

std::string long_name_of_parameter(const std::string& name) {
  const ParamInfo* info = find_parameter(name);
  return info != nullptr && !info->description.empty() ? info->description : name;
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

std::string iso8601_utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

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
  {
    std::set<std::string> taken;
    for (const auto& d : cube.dims) {
      taken.insert(d.name);
      for (const auto& c : d.coords) taken.insert(c.name);
    }
    for (const auto& info : catalogue) taken.insert(info.name);
    for (const auto& [key, value] : job.fixed)
      if (taken.count(key) == 0) cube.fixed.push_back(coordinate_of(key, {value}));
  }

  // A job with a train gives per-car outputs a car dimension (jobs without one keep their layout).
  bool train_job = false;
  for (const char* key : {"train", "cars", "car_spacing"}) {
    train_job = train_job || job.fixed.count(key) > 0;
    for (const auto& d : job.dims)
      train_job = train_job || std::find(d.members.begin(), d.members.end(), key) != d.members.end();
  }
  // Which outputs: the requested ones, else the study's (coupled-only ones only when the
  // coupled solver may run).
  // Train-only ones only in jobs with a train.
  std::vector<const OutputInfo*> chosen;
  std::vector<std::string> requested;
  for (const auto& name : job.outputs)
    if (name != "histories") requested.push_back(name);
  for (const auto& info : catalogue) {
    const bool wanted = requested.empty()
                            ? !(info.coupled_only && job.solver == "partial") &&
                                  !(info.train_only && !train_job)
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
  for (const auto* info : chosen)
    if (train_job && info->per_car) cube.car = 1;  // grows with the longest train
  for (const auto* info : chosen) {
    CubeVariable v;
    v.name = info->name;
    v.units = info->units;
    v.long_name = info->long_name;
    v.trailing = trailing_of(info->trailing);
    v.per_car = train_job && info->per_car;
    v.data.assign(cells_ * cube.cell_length(v), kNaN);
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
  const std::size_t rows = cells_ * (v.per_car ? cube_.car : 1);  // (cell, car) rows of a per-car output
  std::vector<double> data(rows * new_t, kNaN);
  for (std::size_t i = 0; i < rows; ++i)
    std::copy_n(v.data.begin() + static_cast<std::ptrdiff_t>(i * old_t), old_t,
                data.begin() + static_cast<std::ptrdiff_t>(i * new_t));
  v.data = std::move(data);
}

void CubeBuilder::restride_cars(CubeVariable& v, std::size_t old_cars, std::size_t new_cars) {
  const std::size_t t = cube_.trailing_length(v.trailing);
  std::vector<double> data(cells_ * new_cars * t, kNaN);
  for (std::size_t i = 0; i < cells_; ++i)
    std::copy_n(v.data.begin() + static_cast<std::ptrdiff_t>(i * old_cars * t), old_cars * t,
                data.begin() + static_cast<std::ptrdiff_t>(i * new_cars * t));
  v.data = std::move(data);
}

void CubeBuilder::grow_cars(std::size_t needed) {
  if (cube_.car == 0 || needed <= cube_.car) return;
  for (auto& v : cube_.outputs)
    if (v.per_car) restride_cars(v, cube_.car, needed);
  cube_.car = needed;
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
  // Cars of this case's train (per-car outputs are car-major vectors of train_cars rows).
  std::size_t cars = 1;
  if (cube_.car > 0)
    outputs([&](std::string_view name, std::size_t n, const auto& copy) {
      if (name != "train_cars" || n != 1) return;
      std::vector<double> v(1);
      copy(v, 0, 1, 0);
      if (v[0] >= 1 && v[0] < 1e6) cars = static_cast<std::size_t>(v[0]);
    });
  grow_cars(cars);
  outputs([&](std::string_view name, std::size_t n, const auto&) {
    const auto it = output_index_.find(name);
    if (it == output_index_.end()) return;
    const CubeVariable& v = cube_.outputs[it->second];
    if (v.trailing != TrailingDim::None) grow(v.trailing, v.per_car ? n / cars : n);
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
      if (!v.per_car) {
        copy(v.data, i * t, std::min(t, n), 0);
        return;
      }
      const std::size_t per = n / cars;  // this case's values per car
      for (std::size_t c = 0; c < cars; ++c)
        copy(v.data, (i * cube_.car + c) * t, std::min(t, per), c * per);
    });
    if (job_->histories)
      histories([&](std::string_view name, std::size_t n, const auto& copy) {
        copy(history(name).data, i * cube_.sample, std::min(cube_.sample, n), 0);
      });
  }
}

void CubeBuilder::add(const CaseRecord& r) {
  auto series = [](const std::map<std::string, std::vector<double>>& m) {
    return [&m](const auto& visit) {
      for (const auto& [name, values] : m) {
        const auto copy = [&values](std::vector<double>& data, std::size_t at, std::size_t n,
                                    std::size_t from) {
          std::copy_n(values.begin() + static_cast<std::ptrdiff_t>(from), n,
                      data.begin() + static_cast<std::ptrdiff_t>(at));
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
        const auto copy = [bytes](std::vector<double>& data, std::size_t at, std::size_t m,
                                  std::size_t from) {
          copy_le_doubles(data, at, m, bytes + 8 * from);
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
  cube.attrs["Conventions"] = "CF-1.8";
  cube.attrs["title"] = "guideway " + job.study + " study '" + job.name + "'";
  cube.attrs["history"] = cube.attrs["created"] + " guideway " + engine_version() + " run " + job.path;
  cube.attrs["study"] = job.study;
  cube.attrs["solver"] = job.solver;
  // The job's `units:` (si | us) for readers that display values: data stay SI.
  cube.attrs["display_units"] = job.units.empty() ? "si" : job.units;
  cube.attrs["journal_end"] = std::to_string(journal.end_offset());
  // The latest record of every id in plan order (deterministic for any -j or merge).
  {
    std::unordered_map<std::string_view, bool> seen;
    for (std::size_t i = 0; i < cells_; ++i) {
      if (!plan_->shard.owns(i)) continue;
      const std::string& id = plan_->ids[i];
      if (!seen.emplace(id, true).second) continue;
      if (const Journal::Entry* e = journal.find(id)) cube.journal_records += journal.read_raw_at(e->offset);
    }
  }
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

// A numeric dataset: int64 for integer quantities of whole numbers (with _FillValue when some
// cell has none), else float64.
h5::Node write_numbers(const h5::Node& where, const std::string& name, const std::vector<std::size_t>& dims,
                       const std::vector<double>& data) {
  std::vector<std::int64_t> ints;
  bool missing = false;
  if (!as_integers(name, data, ints, missing)) return where.write_doubles(name, dims, data);
  h5::Node d = where.write_int64(name, dims, ints);
  if (missing) d.set_attr("_FillValue", kIntFill);
  return d;
}

void write_cube_contents(const h5::Node& file, const Cube& cube) {
  const std::vector<std::size_t> shape = cube.shape();

  std::vector<h5::Node> scales;
  std::vector<std::string> dim_names;
  for (const auto& d : cube.dims) {
    dim_names.push_back(d.name);
    if (!d.indexed) {
      const CubeCoordinate& c = d.coords.front();
      h5::Node s = c.text ? file.write_strings(d.name, {d.size}, c.texts)
                          : write_numbers(file, d.name, {d.size}, c.numbers);
      s.make_scale(d.name);
      if (!c.text) s.set_attr("units", c.units);
      s.set_attr("long_name", long_name_of_parameter(d.name));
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
                          : write_numbers(file, c.name, {d.size}, c.numbers);
      if (!c.text) m.set_attr("units", c.units);
      m.set_attr("long_name", long_name_of_parameter(c.name));
      m.attach_scale(s, 0);
    }
    scales.push_back(std::move(s));
  }
  auto trailing_scale = [&](const h5::Node& where, TrailingDim t, std::size_t n,
                            std::int64_t first) -> h5::Node {
    h5::Node s = where.write_int64(trailing_name(t), {n}, iota64(n, first));
    s.make_scale(trailing_name(t));
    s.set_attr("units", std::string("1"));
    s.set_attr("long_name", std::string(t == TrailingDim::Harmonic ? "harmonic number (Fourier term)"
                                        : t == TrailingDim::Span   ? "span number within the unit"
                                                                   : "sample index of the time history"));
    return s;
  };
  h5::Node car_scale;  // car number 1..n in the train (issue 13)
  if (cube.car > 0) {
    car_scale = file.write_int64("car", {cube.car}, iota64(cube.car, 1));
    car_scale.make_scale("car");
    car_scale.set_attr("units", std::string("1"));
    car_scale.set_attr("long_name", std::string("car number in the train (1 = the leading car)"));
  }
  h5::Node harmonic_scale, span_scale;
  if (cube.harmonic > 0) harmonic_scale = trailing_scale(file, TrailingDim::Harmonic, cube.harmonic, 1);
  if (cube.span > 0) span_scale = trailing_scale(file, TrailingDim::Span, cube.span, 1);
  h5::Node station_scale, support_scale;  // 0-based indices (x_station gives the positions)
  if (cube.station > 0) station_scale = trailing_scale(file, TrailingDim::Station, cube.station, 0);
  if (cube.support > 0) support_scale = trailing_scale(file, TrailingDim::Support, cube.support, 0);

  // Zip/list members and fixed parameters as CF auxiliary coordinates, so xarray lists them
  // under coords (and to_dataframe() has a column for each).
  std::vector<std::string> aux;
  for (const auto& d : cube.dims)
    if (d.indexed)
      for (const auto& c : d.coords) aux.push_back(c.name);
  std::vector<std::string> fixed_names;
  for (const auto& c : cube.fixed) {
    h5::Node f = c.text ? file.write_strings(c.name, {}, c.texts) : write_numbers(file, c.name, {}, c.numbers);
    if (!c.text) f.set_attr("units", c.units);
    f.set_attr("long_name", long_name_of_parameter(c.name) + " (fixed)");
    aux.push_back(c.name);
    fixed_names.push_back(c.name);
  }
  const std::string coordinates = join(aux);
  auto attach_sweep = [&](const h5::Node& d) {
    for (unsigned a = 0; a < scales.size(); ++a) d.attach_scale(scales[a], a);
    if (!coordinates.empty()) d.set_attr("coordinates", coordinates);
  };

  std::vector<std::string> output_names;
  for (const auto& v : cube.outputs) {
    output_names.push_back(v.name);
    std::vector<std::size_t> dims = shape;
    if (v.per_car) dims.push_back(cube.car);
    if (v.trailing != TrailingDim::None) dims.push_back(cube.trailing_length(v.trailing));
    h5::Node d = write_numbers(file, v.name, dims, v.data);
    d.set_attr("units", v.units);
    d.set_attr("long_name", v.long_name);
    if (v.trailing != TrailingDim::None) d.set_attr("guideway_trailing", std::string(trailing_name(v.trailing)));
    if (v.per_car) d.set_attr("guideway_per_car", std::string("car"));
    attach_sweep(d);
    const auto at = static_cast<unsigned>(shape.size() + (v.per_car ? 1 : 0));
    if (v.per_car) d.attach_scale(car_scale, static_cast<unsigned>(shape.size()));
    if (v.trailing == TrailingDim::Harmonic) d.attach_scale(harmonic_scale, at);
    if (v.trailing == TrailingDim::Span) d.attach_scale(span_scale, at);
    if (v.trailing == TrailingDim::Station) d.attach_scale(station_scale, at);
    if (v.trailing == TrailingDim::Support) d.attach_scale(support_scale, at);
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

  if (!cube.journal_records.empty()) {
    h5::Node group = file.create_group("guideway");
    const std::vector<std::uint8_t> bytes(cube.journal_records.begin(), cube.journal_records.end());
    h5::Node d = group.write_uint8("journal_records", {bytes.size()}, bytes);
    d.make_scale("journal_records");
    d.set_attr("long_name", std::string("journal records of the cube's cases (docs/cube-format.md)"));
    d.set_attr("units", std::string("1"));
  }

  file.set_attr("guideway_format", std::int64_t{1});
  for (const auto& [k, v] : cube.attrs) file.set_attr(k, v);
  file.set_attr("guideway_dims", join(dim_names));
  file.set_attr("guideway_outputs", join(output_names));
  if (!fixed_names.empty()) file.set_attr("guideway_fixed", join(fixed_names));
}

void write_cube_file(const Cube& cube, const std::filesystem::path& path) {
  h5::Node file = h5::create_file(path);
  write_cube_contents(file, cube);  // every dataset and group handle is closed when this returns
  h5::close_file(file);             // flush and close, checked (disk full is reported here)
  const auto name = cube.attrs.find("job_name");
  h5::seal_file(path, name == cube.attrs.end() ? std::string() : name->second);
}

}  // namespace

void write_cube(const Cube& cube, const std::filesystem::path& path) {
  const std::filesystem::path tmp = path.string() + ".tmp-" + std::to_string(::getpid());
  // A leftover of a dead process that had our pid (or a planted link): removed, never followed;
  // the file is then created with O_EXCL semantics (h5::create_file).
  ::unlink(tmp.c_str());
  try {
    write_cube_file(cube, tmp);
  } catch (...) {
    h5::close_all_open_objects();  // no HDF5 file open at library shutdown
    ::unlink(tmp.c_str());
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    ::unlink(tmp.c_str());
    throw IoError(path.string() + ": cannot move the finished cube into place: " + ec.message());
  }
}

// ---------------------------------------------------------------- output safety

std::string describe_existing_output(const std::filesystem::path& path, const std::string& job_name,
                                     bool& same_job) {
  same_job = false;
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return "";
  if (S_ISLNK(st.st_mode)) return "a symbolic link";
  if (S_ISDIR(st.st_mode)) return "a directory";
  if (!S_ISREG(st.st_mode)) return "not a regular file";
  h5::silence_library_errors();
  // A sealed cube names its job in the seal, readable even when the rest is damaged (so a
  // damaged cube of this job is rebuilt from its journal, not refused as foreign).
  if (const h5::Seal seal = h5::read_seal(path, false); seal.present) {
    same_job = seal.job_name == job_name;
    return same_job ? "a cube of job '" + seal.job_name + "'"
                    : "a cube of another job ('" + seal.job_name + "')";
  }
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    return "not an HDF5 file";
  }
  try {
    const h5::Node file = h5::open_file_read(path);
    if (!file.has_attr("guideway_format") || !file.has_attr("job_name"))
      return "an HDF5 file that is not a guideway cube";
    const std::string name = file.attr_string("job_name");
    if (name == job_name) {
      same_job = true;
      return "a cube of job '" + name + "'";
    }
    return "a cube of another job ('" + name + "')";
  } catch (const IoError&) {
    return "an unreadable HDF5 file";
  }
}

void check_output_target(const std::filesystem::path& output, const std::string& job_name,
                         bool force, const std::string& command, const std::string& writing) {
  bool same_job = false;
  const std::string what = describe_existing_output(output, job_name, same_job);
  if (what.empty() || (same_job && writing.empty())) return;
  struct stat st {};
  ::lstat(output.c_str(), &st);
  if (S_ISDIR(st.st_mode))
    throw UsageError(command + ": output " + output.string() +
                     " is a directory; give the cube's file name (e.g. -o " +
                     (output / (job_name + ".h5")).string() + ")");
  if (!S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode))
    throw UsageError(command + ": output " + output.string() + " is " + what +
                     "; refusing to replace it");
  if (force) return;
  throw UsageError(command + ": output " + output.string() + " exists and is " + what +
                   "; refusing to replace it with " +
                   (writing.empty() ? "a cube of job '" + job_name + "'" : writing) +
                   " (choose another -o, or add --force to replace it)");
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
                          "created", "study", "solver", "shard", "display_units", "Conventions", "title", "history"})
    if (file.has_attr(key)) cube.attrs[key] = file.attr_string(key);

  // float64, or int64 with _FillValue -1 meaning NaN.
  auto read_numbers = [](const h5::Node& d) {
    std::vector<double> v = d.read_doubles();
    if (d.element_kind() == h5::ElementKind::Int64 && d.has_attr("_FillValue")) {
      const auto fill = static_cast<double>(d.attr_int("_FillValue"));
      for (double& x : v)
        if (x == fill) x = kNaN;
    }
    return v;
  };
  auto read_coord = [&](const std::string& name) {
    h5::Node d = file.open_dataset(name);
    CubeCoordinate c;
    c.name = name;
    c.text = d.element_kind() == h5::ElementKind::String;
    if (c.text)
      c.texts = d.read_strings();
    else
      c.numbers = read_numbers(d);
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
  if (file.has_attr("guideway_fixed"))
    for (const auto& name : split(file.attr_string("guideway_fixed"))) cube.fixed.push_back(read_coord(name));
  if (file.has_child("harmonic")) cube.harmonic = file.open_dataset("harmonic").shape().front();
  if (file.has_child("span")) cube.span = file.open_dataset("span").shape().front();
  if (file.has_child("station")) cube.station = file.open_dataset("station").shape().front();
  if (file.has_child("support")) cube.support = file.open_dataset("support").shape().front();
  if (file.has_child("car")) cube.car = file.open_dataset("car").shape().front();
  auto read_var = [&](const h5::Node& where, const std::string& name) {
    h5::Node d = where.open_dataset(name);
    CubeVariable v;
    v.name = name;
    if (d.has_attr("units")) v.units = d.attr_string("units");
    if (d.has_attr("long_name")) v.long_name = d.attr_string("long_name");
    if (d.has_attr("guideway_trailing")) v.trailing = trailing_from_name(d.attr_string("guideway_trailing"));
    v.per_car = d.has_attr("guideway_per_car");
    v.data = read_numbers(d);
    return v;
  };
  for (const auto& name : split(file.attr_string("guideway_outputs")))
    cube.outputs.push_back(read_var(file, name));
  cube.status = file.open_dataset("status").read_uint8();
  cube.case_id = file.open_dataset("case_id").read_strings();
  cube.error = file.open_dataset("error").read_strings();
  cube.solver_used = file.open_dataset("solver_used").read_strings();
  if (file.has_child("guideway")) {
    const std::vector<std::uint8_t> bytes = file.open_group("guideway").open_dataset("journal_records").read_uint8();
    cube.journal_records.assign(bytes.begin(), bytes.end());
  }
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
    const std::size_t cars_m = pv.per_car ? merged.car : 1, cars_p = pv.per_car ? part.car : 1;
    for (std::size_t c = 0; c < std::min(cars_m, cars_p); ++c)
      std::copy_n(pv.data.begin() + static_cast<std::ptrdiff_t>((cell * cars_p + c) * tp), n,
                  it->data.begin() + static_cast<std::ptrdiff_t>((cell * cars_m + c) * tm));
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
  merged.fixed = first.fixed;
  merged.attrs = first.attrs;
  merged.attrs.erase("shard");
  merged.attrs["created"] = iso8601_utc_now();
  merged.attrs["history"] = (merged.attrs.count("history") ? merged.attrs["history"] + "\n" : std::string()) +
                            merged.attrs["created"] + " guideway " + engine_version() + " merge of " +
                            std::to_string(parts.size()) + " parts";
  merged.case_id = first.case_id;
  const std::size_t cells = first.cells();
  std::set<std::string> history_names;
  for (const auto& part : parts) {
    merged.harmonic = std::max(merged.harmonic, part.harmonic);
    merged.span = std::max(merged.span, part.span);
    merged.station = std::max(merged.station, part.station);
    merged.support = std::max(merged.support, part.support);
    merged.car = std::max(merged.car, part.car);
    merged.sample = std::max(merged.sample, part.sample);
    for (const auto& h : part.histories) history_names.insert(h.name);
  }
  for (const auto& v : first.outputs) {
    CubeVariable m = v;
    m.data.assign(cells * merged.cell_length(m), kNaN);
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
  // The embedded journal: the winning part's record of each id, in plan order.
  {
    std::vector<std::unordered_map<std::string_view, std::string_view>> records(parts.size());
    for (std::size_t p = 0; p < parts.size(); ++p)
      Journal::for_each_encoded(parts[p].journal_records, part_names[p],
                                [&](std::string_view id, std::string_view bytes) { records[p][id] = bytes; });
    std::unordered_map<std::string_view, bool> seen;
    for (std::size_t i = 0; i < cells; ++i) {
      if (!seen.emplace(merged.case_id[i], true).second) continue;
      for (std::size_t p = 0; p < parts.size(); ++p) {
        if (parts[p].status[i] == 0) continue;
        if (auto it = records[p].find(merged.case_id[i]); it != records[p].end())
          merged.journal_records += it->second;
        break;
      }
    }
  }
  report.missing.assign(missing.begin(), missing.end());
  report.duplicated.assign(duplicated.begin(), duplicated.end());
  return merged;
}

}  // namespace guideway
