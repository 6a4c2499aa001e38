// `guideway status OUT.h5`: done / failed / pending counts and the failures with their messages,
// from the journal when present (a run may be in progress), else from the cube.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

#include "commands.h"
#include "guideway/cube.h"
#include "guideway/errors.h"
#include "guideway/job.h"
#include "guideway/journal.h"
#include "guideway/params.h"
#include "guideway/units.h"

namespace guideway::cli {

namespace {

// The swept parameters of each case id, as written (display units `system`), from the job text
// the cube stores; empty when there is no readable cube (a first run still in progress).
std::map<std::string, std::string> parameters_by_id(const std::filesystem::path& output,
                                                    std::string system) {
  std::map<std::string, std::string> out;
  std::error_code ec;
  if (!std::filesystem::exists(output, ec)) return out;
  try {
    const Cube cube = read_cube(output);
    const auto text = cube.attrs.find("job_yaml");
    if (text == cube.attrs.end()) return out;
    const Job job = parse_job(text->second, output.string() + ":job_yaml", {}, BareNumbers::Reject);
    if (system.empty()) system = job.units == "us" ? "us" : "si";
    for (std::size_t i = 0; i < job.case_count(); ++i) {
      const CaseSpec spec = job.case_spec(i);
      std::string line;
      for (const SweepDim& dim : job.dims) {
        for (const std::string& key : dim.members) {
          const auto v = spec.params.find(key);
          if (v == spec.params.end()) continue;
          if (!line.empty()) line += ", ";
          line += key + "=";
          if (const double* d = std::get_if<double>(&v->second)) {
            const ParamInfo* info = find_parameter(key);
            const std::string_view si = info ? si_unit(info->quantity) : std::string_view("1");
            const DisplayValue shown = si == "1" ? DisplayValue{*d, ""} : to_display(*d, si, system);
            char buf[32];
            std::snprintf(buf, sizeof buf, "%.6g", shown.value);
            line += buf;
            if (!shown.unit.empty()) line += " " + shown.unit;
          } else {
            line += std::get<std::string>(v->second);
          }
        }
      }
      out.emplace(job.case_id(i), line);
    }
  } catch (const std::exception&) {
    out.clear();  // the counts below still come out; a damaged cube is reported there
  }
  return out;
}

std::string failed_line(const std::string& id, const std::string& error,
                        const std::map<std::string, std::string>& params) {
  const auto p = params.find(id);
  std::string where = p != params.end() && !p->second.empty() ? " (" + p->second + ")" : "";
  return "  failed " + id + where + ": " + error + "\n";
}

int status_of(const std::filesystem::path& output, const std::string& units) {
  std::error_code ec;
  const auto jp = journal_path_for(output);
  if (std::filesystem::exists(jp, ec)) {
    auto journal = Journal::open_read(jp, &std::cerr);  // damage skipped is reported by byte
    std::size_t done = 0, failed = 0;
    for (const auto& [id, e] : journal->index()) (e.status == CaseStatus::Done ? done : failed)++;
    const std::size_t planned = journal->header().planned_cases;
    const std::size_t finished = done + failed;
    std::cout << output.string() << " (journal): " << done << " done, " << failed << " failed, "
              << (planned > finished ? planned - finished : 0) << " pending of " << planned << "\n";
    if (failed > 0) {
      const auto params = parameters_by_id(output, units);
      // Latest record of each failed id, in file order.
      journal->for_each_record([&](const CaseRecord& r) {
        const auto* e = journal->find(r.case_id);
        if (r.status == CaseStatus::Failed && e != nullptr && e->status == CaseStatus::Failed)
          std::cout << failed_line(r.case_id, r.error, params);
      });
    }
    if (std::filesystem::exists(output, ec)) {
      try {
        (void)read_cube(output);  // verifies every dataset
      } catch (const IoError& e) {
        std::cerr << "warning: " << e.what() << "; the next `guideway run` rebuilds it from the journal\n";
      }
    }
    return kExitOk;
  }
  if (!std::filesystem::exists(output, ec))
    throw IoError(output.string() + ": no such cube or journal");
  const Cube cube = read_cube(output);
  const CubeCounts c = count_cells(cube);
  std::cout << output.string() << " (cube): " << c.done << " done, " << c.failed << " failed, "
            << c.pending << " pending of " << (c.done + c.failed + c.pending) << "\n";
  const auto params = c.failed > 0 ? parameters_by_id(output, units)
                                    : std::map<std::string, std::string>{};
  for (std::size_t i = 0; i < cube.cells(); ++i)
    if (cube.status[i] == 2) std::cout << failed_line(cube.case_id[i], cube.error[i], params);
  return kExitOk;
}

}  // namespace

CLI::App* add_status_command(CLI::App& app, Action& action) {
  auto output = std::make_shared<std::string>();
  auto* sub = app.add_subcommand(
      "status", "Done / failed / pending counts of a run (its journal, else its cube), and failures");
  sub->add_option("output", *output, "result cube (OUT.h5; its OUT.h5.journal is read if present)")
      ->required();
  auto units = std::make_shared<std::string>();
  sub->add_option("--units", *units,
                  "units of the failed cases' parameters: us or si (default: the job's units:, else si)")
      ->check(CLI::IsMember({"us", "si"}));
  action = [output, units] { return status_of(*output, *units); };
  return sub;
}

}  // namespace guideway::cli
