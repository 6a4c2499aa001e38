// `guideway status OUT.h5`: done / failed / pending counts and the failures with their messages,
// from the journal when present (a run may be in progress), else from the cube.
#include <filesystem>
#include <iostream>
#include <map>

#include "commands.h"
#include "guideway/cube.h"
#include "guideway/errors.h"
#include "guideway/journal.h"

namespace guideway::cli {

namespace {

int status_of(const std::filesystem::path& output) {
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
      // Latest record of each failed id, in file order.
      journal->for_each_record([&](const CaseRecord& r) {
        const auto* e = journal->find(r.case_id);
        if (r.status == CaseStatus::Failed && e != nullptr && e->status == CaseStatus::Failed)
          std::cout << "  failed " << r.case_id << ": " << r.error << "\n";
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
  for (std::size_t i = 0; i < cube.cells(); ++i)
    if (cube.status[i] == 2) std::cout << "  failed " << cube.case_id[i] << ": " << cube.error[i] << "\n";
  return kExitOk;
}

}  // namespace

CLI::App* add_status_command(CLI::App& app, Action& action) {
  auto output = std::make_shared<std::string>();
  auto* sub = app.add_subcommand(
      "status", "Done / failed / pending counts of a run (its journal, else its cube), and failures");
  sub->add_option("output", *output, "result cube (OUT.h5; its OUT.h5.journal is read if present)")
      ->required();
  action = [output] { return status_of(*output); };
  return sub;
}

}  // namespace guideway::cli
