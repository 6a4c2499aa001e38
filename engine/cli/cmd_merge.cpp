// `guideway merge PART... -o OUT.h5`: combines the shard parts of one job into the cube a single
// machine would have written (cube.h merge_cubes); refuses parts of different jobs.
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "guideway/cube.h"
#include "guideway/errors.h"

namespace guideway::cli {

namespace {

struct MergeArgs {
  std::vector<std::string> parts;
  std::string output;
};

int merge(const MergeArgs& args) {
  std::vector<Cube> parts;
  for (const auto& p : args.parts) parts.push_back(read_cube(p));
  MergeReport report;
  const Cube merged = merge_cubes(parts, args.parts, report);
  const std::filesystem::path out = args.output;
  if (!out.parent_path().empty()) {
    std::error_code ec;
    std::filesystem::create_directories(out.parent_path(), ec);
    if (ec) throw IoError("cannot create output directory " + out.parent_path().string() + ": " + ec.message());
  }
  write_cube(merged, out);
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
      "Exit: 0 every case done, 1 some failed or missing (cube written), 2 parts of different jobs.");
  sub->add_option("parts", args->parts, "part cubes")->required();
  sub->add_option("-o,--output", args->output, "merged cube")->required();
  action = [args] { return merge(*args); };
  return sub;
}

}  // namespace guideway::cli
