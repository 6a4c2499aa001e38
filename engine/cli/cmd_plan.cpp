// `guideway plan JOB.yaml [--json] [--all]`: a dry run. Reads the job like `run` would and shows
// the dimensions (sizes, values in SI), the case count, how many cases are already done, and
// each case's id and swept parameters (text: a table; --json: everything, with the completed
// parameters of every case).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "commands.h"
#include "guideway/journal.h"
#include "guideway/sweep.h"
#include "guideway/errors.h"
#include "guideway/job.h"
#include "guideway/params.h"
#include "guideway/sha256.h"
#include "guideway/units.h"

namespace guideway::cli {

namespace {

// Cases of this job already finished in `output` (its journal, else its cube), so `plan` can say
// how many `run` would skip.
std::size_t count_done(const Job& job, const std::filesystem::path& output) {
  return count_finished(job, output);
}

constexpr std::size_t kTableLimit = 50;

std::string units_of(const std::string& key) {
  const ParamInfo* info = find_parameter(key);
  if (info == nullptr) return "";
  const std::string_view u = si_unit(info->quantity);
  return u == "1" ? std::string() : std::string(u);
}

// The display system of the text output: --units, else the job's `units:`, else SI.
std::string g_system = "si";

std::string display_units_of(const std::string& key) {
  const std::string u = units_of(key);
  return u.empty() ? u : to_display(1.0, u, g_system).unit;
}

std::string short_text(const ParamValue& v, const std::string& key = {}) {
  if (const auto* d = std::get_if<double>(&v)) {
    const std::string u = key.empty() ? std::string() : units_of(key);
    const double shown = u.empty() ? *d : to_display(*d, u, g_system).value;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", shown == 0.0 ? 0.0 : shown);
    return buf;
  }
  return std::get<std::string>(v);
}

std::string json_string(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

// Numbers as JSON numbers; structured values are canonical JSON already; names are strings.
std::string json_value(const ParamValue& v) {
  if (std::holds_alternative<double>(v)) return canonical_text(v);
  const std::string& s = std::get<std::string>(v);
  if (!s.empty() && (s.front() == '{' || s.front() == '[')) return s;
  return json_string(s);
}

// Per case, a structured value longer than this (a train file inlined: up to 4 MiB) is shown by
// its SHA-256 and size; the whole value is under "fixed" or "dimensions", once. Written out in
// every case, 2000 cases of a 2 MB train made a plan of 4 GB (hostile-input review).
constexpr std::size_t kLongValueBytes = 4096;

std::string json_params(const ParamSet& params, bool shorten = false) {
  thread_local std::string last_text, last_ref;
  std::string out = "{";
  bool first = true;
  for (const auto& [k, v] : params) {
    if (!first) out += ", ";
    first = false;
    const std::string* text = std::get_if<std::string>(&v);
    if (shorten && text && text->size() > kLongValueBytes) {
      if (*text != last_text) {
        last_text = *text;
        last_ref = "{\"sha256\": " + json_string(sha256_hex(*text)) +
                   ", \"bytes\": " + std::to_string(text->size()) + "}";
      }
      out += json_string(k) + ": " + last_ref;
      continue;
    }
    out += json_string(k) + ": " + json_value(v);
  }
  return out + "}";
}

void print_json(const Job& job, std::size_t done, std::ostream& out) {
  out << "{\n  \"file\": " << json_string(job.path) << ",\n  \"name\": " << json_string(job.name)
      << ",\n  \"study\": " << json_string(job.study) << ",\n  \"solver\": "
      << json_string(job.solver) << ",\n  \"job_sha256\": " << json_string(job.sha256)
      << ",\n  \"fixed\": " << json_params(job.fixed) << ",\n  \"outputs\": [";
  for (std::size_t i = 0; i < job.outputs.size(); ++i)
    out << (i ? ", " : "") << json_string(job.outputs[i]);
  out << "],\n  \"histories\": " << (job.histories ? "true" : "false") << ",\n  \"dimensions\": [";
  for (std::size_t d = 0; d < job.dims.size(); ++d) {
    const SweepDim& dim = job.dims[d];
    out << (d ? "," : "") << "\n    {\"name\": " << json_string(dim.name) << ", \"size\": " << dim.size()
        << ", \"members\": [";
    for (std::size_t m = 0; m < dim.members.size(); ++m) {
      out << (m ? ", " : "") << "{\"name\": " << json_string(dim.members[m])
          << ", \"units\": " << json_string(units_of(dim.members[m])) << ", \"values\": [";
      for (std::size_t i = 0; i < dim.values[m].size(); ++i)
        out << (i ? ", " : "") << json_value(dim.values[m][i]);
      out << "]}";
    }
    out << "]}";
  }
  const std::size_t n = job.case_count();
  out << "\n  ],\n  \"shape\": [";
  const auto shape = job.shape();
  for (std::size_t d = 0; d < shape.size(); ++d) out << (d ? ", " : "") << shape[d];
  out << "],\n  \"case_count\": " << n << ",\n  \"done\": " << done << ",\n  \"cases\": [";
  for (std::size_t i = 0; i < n; ++i) {
    const CaseSpec spec = job.case_spec(i);
    out << (i ? "," : "") << "\n    {\"index\": " << i << ", \"id\": " << json_string(case_id_of(spec))
        << ", \"params\": " << json_params(complete_parameters(spec.study, spec.solver, spec.params), true)
        << "}";
  }
  out << "\n  ]\n}\n";
}

void print_text(const Job& job, std::size_t done, bool all, std::ostream& out) {
  const std::size_t n = job.case_count();
  out << "job " << job.name << ": " << job.study << " study";
  if (job.study == "response") out << ", " << job.solver << " solver";
  out << "  (" << job.path << ", sha256 " << job.sha256.substr(0, 16) << ")\n";
  if (!job.fixed.empty()) {
    out << "fixed:\n";
    for (const auto& [k, v] : job.fixed) {
      const std::string u = display_units_of(k);
      out << "  " << k << " = " << short_text(v, k) << (u.empty() ? "" : " " + u) << "\n";
    }
  }
  out << "dimensions (" << job.dims.size() << "):\n";
  for (const SweepDim& dim : job.dims) {
    out << "  " << dim.name << " [" << dim.size() << "]";
    for (std::size_t m = 0; m < dim.members.size(); ++m) {
      const std::string& key = dim.members[m];
      const std::string u = display_units_of(key);
      out << (dim.members.size() > 1 || m > 0 ? "\n    " + key : std::string()) << ": ";
      const auto& vals = dim.values[m];
      const std::size_t shown = std::min<std::size_t>(vals.size(), 12);
      for (std::size_t i = 0; i < shown; ++i) out << (i ? ", " : "") << short_text(vals[i], key);
      if (shown < vals.size())
        out << ", ... " << short_text(vals.back(), key) << " (" << vals.size() << " values)";
      if (!u.empty()) out << "  [" << u << "]";
    }
    out << "\n";
  }
  out << "outputs: ";
  if (job.outputs.empty()) out << "all of the " << job.study << " study";
  for (std::size_t i = 0; i < job.outputs.size(); ++i) out << (i ? ", " : "") << job.outputs[i];
  if (job.histories) out << (job.outputs.empty() ? "" : ", ") << "histories";
  const JobEstimate e = estimate_job(job);
  out << "\ncases: " << n << "\ndone: " << done << " of " << n << "\n";
  out << "estimate: about " << format_bytes(e.bytes) << " (" << format_bytes(e.bytes_per_case)
      << " a case" << (job.histories ? ", histories included" : "") << "), about "
      << (e.seconds < 120 ? std::to_string(static_cast<long long>(std::ceil(e.seconds))) + " s"
          : e.seconds < 7200 ? std::to_string(static_cast<long long>(std::ceil(e.seconds / 60))) + " min"
                             : std::to_string(static_cast<long long>(std::ceil(e.seconds / 3600))) + " h")
      << " on one core\n\n";

  // Table: index, id, one column per swept key.
  std::vector<std::string> columns;
  for (const SweepDim& dim : job.dims)
    for (const auto& m : dim.members) columns.push_back(m);
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> header{"case", "id"};
  for (const auto& c : columns) {
    const std::string u = display_units_of(c);
    header.push_back(u.empty() ? c : c + " [" + u + "]");
  }
  rows.push_back(header);
  const std::size_t shown = all ? n : std::min(n, kTableLimit);
  for (std::size_t i = 0; i < shown; ++i) {
    const CaseSpec spec = job.case_spec(i);
    std::vector<std::string> row{std::to_string(i), case_id_of(spec)};
    for (const auto& c : columns) row.push_back(short_text(spec.params.at(c), c));
    rows.push_back(std::move(row));
  }
  std::vector<std::size_t> width(header.size(), 0);
  for (const auto& row : rows)
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      out << row[c];
      if (c + 1 < row.size()) out << std::string(width[c] - row[c].size() + 2, ' ');
    }
    out << "\n";
  }
  if (shown < n)
    out << "... " << (n - shown) << " more cases not listed (--all lists every case, --json gives "
        << "everything)\n";
}

}  // namespace

CLI::App* add_plan_command(CLI::App& app, Action& action) {
  auto* sub = app.add_subcommand(
      "plan", "Dry run: dimensions, case count, each case's id and parameters, how many are done");
  sub->footer(
      "Reads and checks JOB.yaml exactly as `guideway run` would (see `guideway validate`), then\n"
      "prints the fixed parameters, every sweep dimension with its size and values (in SI, or in\n"
      "US units with --units us or the job's units: us), an estimate of memory and time,\n"
      "the number of cases, how many are already done, and a table of cases: the flat index (C\n"
      "order, first dimension slowest, as in the cube), the case id (first 16 hex digits of the\n"
      "SHA-256 of the completed canonical parameters: the same physical case has the same id\n"
      "however the job spells it) and the swept values. The table stops after 50 cases unless\n"
      "--all. --json prints one JSON object with everything, including the completed parameters\n"
      "(defaults filled in) of every case.\n\n"
      "Example:\n"
      "  $ guideway plan sweeps/fig-3-1.yaml\n"
      "  job fig-3-1: response study, partial solver  (sweeps/fig-3-1.yaml, sha256 ...)\n"
      "  ...\n"
      "  cases: 476\n"
      "  ...\n"
      "  $ guideway plan sweeps/fig-3-1.yaml --json | python3 -m json.tool");
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto all = std::make_shared<bool>(false);
  auto opts = std::make_shared<JobOptions>();
  sub->add_option("JOB", *path, "job file (YAML)")->required();
  add_job_options(sub, *opts, true);
  sub->add_flag("--json", *json, "print everything as one JSON object");
  auto output = std::make_shared<std::string>();
  sub->add_flag("--all", *all, "list every case in the text table (default: the first 50)");
  sub->add_option("-o,--output", *output,
                  "output cube whose finished cases to count (default results/<name>.h5)");
  action = [path, json, all, output, opts] {
    const Job job = load_job(*path, opts->limits(), opts->bare());
    g_system = !opts->units.empty() ? opts->units : !job.units.empty() ? job.units : "si";
    const std::size_t done =
        count_done(job, output->empty() ? default_output(job) : std::filesystem::path(*output));
    if (*json)
      print_json(job, done, std::cout);
    else
      print_text(job, done, *all, std::cout);
    return kExitOk;
  };
  return sub;
}

}  // namespace guideway::cli
