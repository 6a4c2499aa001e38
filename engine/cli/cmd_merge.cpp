// `guideway merge PART... -o OUT.h5`: combines the shard parts of one job into the cube a single
// machine would have written (cube.h merge_cubes); refuses parts of different jobs.
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "guideway/cube.h"
#include "guideway/errors.h"
#include "guideway/journal.h"

namespace guideway::cli {

namespace {

struct MergeArgs {
  std::vector<std::string> parts;
  std::string output;
  bool force = false;
};

bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code ec;
  if (std::filesystem::equivalent(a, b, ec)) return true;
  return std::filesystem::weakly_canonical(a, ec) == std::filesystem::weakly_canonical(b, ec) && !ec;
}

int merge(const MergeArgs& args) {
  const std::filesystem::path out = args.output;
  for (const auto& p : args.parts)
    if (same_file(out, p))
      throw UsageError("merge: output " + out.string() + " is one of the parts (" + p +
                       "); write the merged cube to another file");
  std::vector<Cube> parts;
  for (const auto& p : args.parts) parts.push_back(read_cube(p));  // each verified
  MergeReport report;
  const Cube merged = merge_cubes(parts, args.parts, report);
  const auto name = merged.attrs.count("job_name") ? merged.attrs.at("job_name") : std::string();
  check_output_target(out, name, args.force, "merge");
  if (!out.parent_path().empty()) {
    std::error_code ec;
    std::filesystem::create_directories(out.parent_path(), ec);
    if (ec) throw IoError("cannot create output directory " + out.parent_path().string() + ": " + ec.message());
  }
  {
    OutputLock lock(out);
    check_output_target(out, name, args.force, "merge");  // again under the lock
    // Leftovers of a killed merge or run (OUT.h5.tmp-<pid>): the lock says no one owns them.
    const auto dir = out.parent_path().empty() ? std::filesystem::path(".") : out.parent_path();
    const std::string prefix = out.filename().string() + ".tmp-";
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
      const std::string file = entry.path().filename().string();
      if (file.rfind(prefix, 0) == 0 && file.size() > prefix.size() &&
          file.find_first_not_of("0123456789", prefix.size()) == std::string::npos)
        std::filesystem::remove(entry.path(), ec);
    }
    write_cube(merged, out);
  }
  const CubeCounts c = count_cells(merged);
  for (const auto& id : report.duplicated)
    std::cerr << "warning: case " << id << " is finished in more than one part (first kept)\n";
  constexpr std::size_t kListed = 20;
  for (std::size_t i = 0; i < report.missing.size() && i < kListed; ++i)
    std::cerr << "missing: case " << report.missing[i] << " is in no part\n";
  if (report.missing.size() > kListed)
    std::cerr << "missing: ... and " << report.missing.size() - kListed << " more\n";
  std::cerr << "guideway merge: " << parts.size() << " parts, " << c.done << " done, " << c.failed
            << " failed, " << c.pending << " pending (" << report.missing.size() << " missing, "
            << report.duplicated.size() << " duplicated case ids) -> " << out.string() << "\n";
  return (c.failed > 0 || c.pending > 0) ? kExitCasesFailed : kExitOk;
}

}  // namespace

CLI::App* add_merge_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<MergeArgs>();
  auto* sub = app.add_subcommand(
      "merge",
      "Combine the shard parts (--shard I/N outputs) of one job into one cube.\n"
      "Exit: 0 every case done, 1 some failed or missing (cube written), 2 parts of different jobs\n"
      "or an output that is not a cube of the job, 3 a damaged or unreadable part.");
  sub->add_option("parts", args->parts, "part cubes")->required();
  sub->add_option("-o,--output", args->output, "merged cube (absent, or a cube of the same job)")->required();
  sub->add_flag("--force", args->force, "replace an output that is not a cube of this job");
  action = [args] { return merge(*args); };
  return sub;
}

}  // namespace guideway::cli
