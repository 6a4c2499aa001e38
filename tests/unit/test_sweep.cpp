// The sweep runner (sweep.h): results identical for any -j, resumable after an interruption
// without recomputing, failures recorded not fatal, --retry-failed, --fresh, sharding, and
// output-directory errors. Contract: contract.md "guideway run", helper brief item 3.

#include <atomic>
#include <bit>
#include <cmath>
#include <mutex>
#include <set>
#include <sstream>

#include "guideway/cube.h"
#include "guideway/errors.h"
#include "guideway/journal.h"
#include "guideway/params.h"
#include "guideway/progress.h"
#include "guideway/sweep.h"
#include "guideway/units.h"
#include "sweep_fixtures.h"
// gtest after the engine headers: <signal.h> defines a macro `si_value` that units.h uses.
#include <gtest/gtest.h>

using namespace guideway;
using guideway::testing::ScratchDir;
using guideway::testing::cheap_case;
using guideway::testing::make_test_job;
using guideway::testing::test_catalogue;



namespace {

std::string spec_key(const CaseSpec& spec) {
  std::string key;
  for (const auto& [k, v] : spec.params) key += k + "=" + canonical_text(v) + ";";
  return key;
}

SweepOptions options_for(const std::filesystem::path& out, int jobs, std::ostream& log) {
  SweepOptions o;
  o.output = out;
  o.jobs = jobs;
  o.log = &log;
  o.catalogue = test_catalogue();
  return o;
}

// Every dataset of two cube files, bit for bit (attributes other than `created` too).
void expect_identical_files(const std::filesystem::path& a, const std::filesystem::path& b) {
  const Cube x = read_cube(a), y = read_cube(b);
  EXPECT_TRUE(x.dims == y.dims);
  EXPECT_EQ(x.status, y.status);
  EXPECT_EQ(x.case_id, y.case_id);
  EXPECT_EQ(x.error, y.error);
  EXPECT_EQ(x.solver_used, y.solver_used);
  EXPECT_EQ(x.harmonic, y.harmonic);
  ASSERT_EQ(x.outputs.size(), y.outputs.size());
  for (std::size_t i = 0; i < x.outputs.size(); ++i) {
    ASSERT_EQ(x.outputs[i].data.size(), y.outputs[i].data.size());
    for (std::size_t k = 0; k < x.outputs[i].data.size(); ++k)
      ASSERT_EQ(std::bit_cast<std::uint64_t>(x.outputs[i].data[k]),
                std::bit_cast<std::uint64_t>(y.outputs[i].data[k]))
          << x.outputs[i].name << "[" << k << "]";
  }
  auto ax = x.attrs, ay = y.attrs;
  for (const char* volatile_key : {"created", "history"}) {  // when and how it was written
    ax.erase(volatile_key);
    ay.erase(volatile_key);
  }
  EXPECT_EQ(ax, ay);
  EXPECT_EQ(x.journal_records, y.journal_records);  // resumable alike
}

}  // namespace

TEST(Shard, ParsesAndRejects) {
  const Shard s = parse_shard("2/4");
  EXPECT_EQ(s.index, 2u);
  EXPECT_EQ(s.count, 4u);
  EXPECT_TRUE(s.owns(1));
  EXPECT_TRUE(s.owns(5));
  EXPECT_FALSE(s.owns(2));
  for (const char* bad : {"0/4", "5/4", "2", "a/b", "2/", "/2", "-1/3", "1/0"}) {
    try {
      parse_shard(bad);
      FAIL() << bad;
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("expected I/N with 1 <= I <= N"), std::string::npos);
    }
  }
}

// Shards partition the plan: every cell in exactly one shard.
TEST(Shard, PartitionCoversEveryCellOnce) {
  const Job job = make_test_job(7);
  const Plan plan = make_plan(job);
  std::size_t total = 0;
  for (std::size_t s = 1; s <= 4; ++s) {
    const Plan p = make_plan(job, Shard{s, 4});
    total += p.owned_cells();
  }
  EXPECT_EQ(total, plan.ids.size());
  EXPECT_EQ(default_output(job, Shard{3, 4}), std::filesystem::path("results/test-sweep.part-3-of-4.h5"));
  EXPECT_EQ(default_output(job), std::filesystem::path("results/test-sweep.h5"));
  EXPECT_NE(plan_fingerprint(plan), plan_fingerprint(make_plan(job, Shard{1, 2})));
}

// Contract: "Results must be bit-for-bit identical for any -j" (cube assembled in plan order).
TEST(Sweep, OneAndTwoWorkersGiveIdenticalCubes) {
  ScratchDir dir("sweep");
  const Job job = make_test_job(20);
  std::ostringstream log;
  const SweepSummary s1 = run_sweep(job, options_for(dir / "j1.h5", 1, log), cheap_case);
  const SweepSummary s2 = run_sweep(job, options_for(dir / "j2.h5", 2, log), cheap_case);
  EXPECT_EQ(s1.planned, 60u);
  EXPECT_EQ(s1.done, 59u);
  EXPECT_EQ(s1.failed, 1u);  // the failing corner, recorded, the rest went on
  EXPECT_EQ(s1.exit_code(), kExitCasesFailed);
  EXPECT_EQ(s2.done, 59u);
  expect_identical_files(dir / "j1.h5", dir / "j2.h5");
  EXPECT_TRUE(std::filesystem::exists(dir / "j1.h5.journal"));
}

// Stopped after some cases (as by SIGINT): exit 130, resumable; the rerun computes only the rest
// and the cube equals an uninterrupted run's.
TEST(Sweep, InterruptedRunResumesWithoutRecomputing) {
  ScratchDir dir("sweep");
  const Job job = make_test_job(30);
  std::ostringstream log;
  std::atomic<bool> stop{false};
  std::mutex m;
  std::multiset<std::string> computed;
  auto counting = [&](const CaseSpec& spec) {
    CaseResult r = cheap_case(spec);
    std::lock_guard lock(m);
    computed.insert(spec_key(spec));
    if (computed.size() == 25) stop = true;
    return r;
  };
  SweepOptions o = options_for(dir / "r.h5", 2, log);
  o.stop = &stop;
  const SweepSummary first = run_sweep(job, o, counting);
  EXPECT_TRUE(first.interrupted);
  EXPECT_EQ(first.exit_code(), kExitInterrupted);
  EXPECT_FALSE(std::filesystem::exists(dir / "r.h5"));  // no half cube
  EXPECT_GE(first.computed, 25u);
  EXPECT_LT(first.computed, 90u);
  stop = false;
  o.stop = nullptr;
  const SweepSummary second = run_sweep(job, o, counting);
  EXPECT_FALSE(second.interrupted);
  EXPECT_EQ(first.computed + second.computed, 90u);
  EXPECT_EQ(computed.size(), 90u);
  for (const auto& id : computed) EXPECT_EQ(computed.count(id), 1u) << "recomputed " << id;
  run_sweep(job, options_for(dir / "whole.h5", 1, log), cheap_case);
  expect_identical_files(dir / "r.h5", dir / "whole.h5");
  // A third run has nothing to do.
  EXPECT_EQ(run_sweep(job, o, counting).computed, 0u);
}

TEST(Sweep, FailedCasesKeptUnlessRetried) {
  ScratchDir dir("sweep");
  const Job job = make_test_job(4);
  std::ostringstream log;
  SweepOptions o = options_for(dir / "f.h5", 2, log);
  EXPECT_EQ(run_sweep(job, o, cheap_case).failed, 1u);
  EXPECT_EQ(run_sweep(job, o, cheap_case).computed, 0u);
  o.retry_failed = true;
  const SweepSummary retried = run_sweep(job, o, cheap_case);
  EXPECT_EQ(retried.computed, 1u);  // only the failed one
  EXPECT_EQ(retried.failed, 1u);    // and it fails again
  o.retry_failed = false;
  o.fresh = true;
  EXPECT_EQ(run_sweep(job, o, cheap_case).computed, 12u);  // --fresh starts over
}

TEST(Sweep, ThrowingCaseIsRecordedFailedWithItsMessage) {
  ScratchDir dir("sweep");
  const Job job = make_test_job(3);
  std::ostringstream log;
  auto throwing = [](const CaseSpec& spec) -> CaseResult {
    if (guideway::testing::number(spec, "Vc") > 0.25) throw std::runtime_error("integration diverged");
    return cheap_case(spec);
  };
  const SweepSummary s = run_sweep(job, options_for(dir / "t.h5", 2, log), throwing);
  EXPECT_EQ(s.failed, 3u);
  EXPECT_EQ(s.done, 6u);
  const Cube c = read_cube(dir / "t.h5");
  EXPECT_EQ(c.status[6], 2);
  EXPECT_EQ(c.error[6], "integration diverged");
}

TEST(Sweep, ShardedRunsMergeIntoTheSingleRunCube) {
  ScratchDir dir("sweep");
  const Job job = make_test_job(11);
  std::ostringstream log;
  run_sweep(job, options_for(dir / "all.h5", 2, log), cheap_case);
  std::vector<Cube> parts;
  for (std::size_t s = 1; s <= 3; ++s) {
    SweepOptions o = options_for(dir / ("part" + std::to_string(s) + ".h5"), 1, log);
    o.shard = Shard{s, 3};
    const SweepSummary sum = run_sweep(job, o, cheap_case);
    EXPECT_EQ(sum.planned, 11u);  // 33 cells / 3
    parts.push_back(read_cube(o.output));
  }
  MergeReport report;
  write_cube(merge_cubes(parts, {"1", "2", "3"}, report), dir / "merged.h5");
  EXPECT_TRUE(report.missing.empty());
  expect_identical_files(dir / "all.h5", dir / "merged.h5");
}

// Issue 5: an edited job (a range extended) reuses every finished case and computes only the
// new ones; the cube equals a fresh run of the edited job.
TEST(Sweep, AnEditedJobReusesFinishedCases) {
  ScratchDir dir("sweep");
  std::ostringstream log;
  Job small = make_test_job(3);
  Job extended = make_test_job(5);
  extended.sha256 = std::string(64, 'e');
  SweepOptions o = options_for(dir / "x.h5", 2, log);
  EXPECT_EQ(run_sweep(small, o, cheap_case).computed, 9u);  // 3 Vc x 3 zip
  const SweepSummary s = run_sweep(extended, o, cheap_case);
  EXPECT_EQ(s.computed, 6u);  // only the 2 new Vc values x 3
  EXPECT_EQ(s.done + s.failed, 15u);  // cheap_case fails one corner on purpose
  SweepOptions fresh = options_for(dir / "fresh.h5", 2, log);
  run_sweep(extended, fresh, cheap_case);
  const Cube a = read_cube(dir / "x.h5"), b = read_cube(dir / "fresh.h5");
  ASSERT_EQ(a.outputs.size(), b.outputs.size());
  for (std::size_t v = 0; v < a.outputs.size(); ++v) {
    ASSERT_EQ(a.outputs[v].data.size(), b.outputs[v].data.size());
    for (std::size_t i = 0; i < a.outputs[v].data.size(); ++i) {
      const double x = a.outputs[v].data[i], y = b.outputs[v].data[i];
      EXPECT_TRUE((std::isnan(x) && std::isnan(y)) || x == y) << a.outputs[v].name << " " << i;
    }
  }
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.case_id, b.case_id);
}

// An output directory that cannot be created: IoError (exit 3), nothing else touched.
TEST(Sweep, UncreatableOutputDirectoryIsAnIoError) {
  ScratchDir dir("sweep");
  std::ofstream(dir / "blocker") << "a file where a directory should be";
  const Job job = make_test_job(2);
  std::ostringstream log;
  try {
    run_sweep(job, options_for(dir / "blocker" / "sub" / "o.h5", 1, log), cheap_case);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create output directory"), std::string::npos) << e.what();
  }
  EXPECT_EQ(std::filesystem::file_size(dir / "blocker"), 34u);
}

TEST(Sweep, CountFinishedForPlan) {
  ScratchDir dir("sweep");
  const Job job = make_test_job(4);
  std::ostringstream log;
  EXPECT_EQ(count_finished(job, dir / "c.h5"), 0u);
  run_sweep(job, options_for(dir / "c.h5", 2, log), cheap_case);
  EXPECT_EQ(count_finished(job, dir / "c.h5"), 12u);  // done and failed alike
  std::filesystem::remove(dir / "c.h5.journal");
  EXPECT_EQ(count_finished(job, dir / "c.h5"), 12u);  // from the cube
}

TEST(Progress, FormatsCountsRateAndEta) {
  EXPECT_EQ(Progress::format(1200, 5000, 3, 410.0, 9.3), "  1200/5000 done, 3 failed, 410.0 cases/s, ETA 9s");
  EXPECT_EQ(Progress::format(1, 10, 0, 0.5, 125), "  1/10 done, 0 failed, 0.5 cases/s, ETA 2m05s");
  EXPECT_EQ(Progress::format(0, 10, 0, 0, NAN), "  0/10 done, 0 failed, 0.0 cases/s, ETA --");
}
