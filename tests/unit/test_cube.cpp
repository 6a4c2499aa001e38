// The result cube (cube.h): layout of contract.md "Result cube", exact round trips, NaN padding of
// trailing dimensions, 0-d jobs, atomic writing and merging of shard parts.
#include <hdf5.h>
#include <hdf5_hl.h>

#include <bit>
#include <cmath>
#include <fstream>
#include <sstream>

#include "guideway/cube.h"
#include "guideway/errors.h"
#include "guideway/hdf5.h"
#include "guideway/journal.h"
#include "guideway/sweep.h"
#include "sweep_fixtures.h"
// gtest after the engine headers: <signal.h> defines a macro `si_value` that units.h uses.
#include <gtest/gtest.h>

using namespace guideway;
using guideway::testing::ScratchDir;

namespace {

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  return true;
}

void expect_same_cube(const Cube& a, const Cube& b) {
  EXPECT_TRUE(a.dims == b.dims);
  EXPECT_EQ(a.harmonic, b.harmonic);
  EXPECT_EQ(a.span, b.span);
  EXPECT_EQ(a.sample, b.sample);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.case_id, b.case_id);
  EXPECT_EQ(a.error, b.error);
  EXPECT_EQ(a.solver_used, b.solver_used);
  ASSERT_EQ(a.outputs.size(), b.outputs.size());
  for (std::size_t i = 0; i < a.outputs.size(); ++i) {
    EXPECT_EQ(a.outputs[i].name, b.outputs[i].name);
    EXPECT_EQ(a.outputs[i].units, b.outputs[i].units);
    EXPECT_EQ(a.outputs[i].long_name, b.outputs[i].long_name);
    EXPECT_TRUE(same_bits(a.outputs[i].data, b.outputs[i].data)) << a.outputs[i].name;
  }
  ASSERT_EQ(a.histories.size(), b.histories.size());
  for (std::size_t i = 0; i < a.histories.size(); ++i)
    EXPECT_TRUE(same_bits(a.histories[i].data, b.histories[i].data)) << a.histories[i].name;
}

// A journal with every case of `job` computed by cheap_case.
void fill_journal(const Job& job, const Plan& plan, const std::filesystem::path& journal_path) {
  std::ostringstream w;
  JournalHeader h{job.sha256, plan_fingerprint(plan), plan.owned_cells()};
  auto j = Journal::open_for_append(journal_path, h, w);
  for (std::size_t i = 0; i < plan.ids.size(); ++i) {
    if (!plan.shard.owns(i)) continue;
    CaseResult r = guideway::testing::cheap_case(job.case_spec(i));
    CaseRecord rec{plan.ids[i], r.status, r.solver_used, r.error, r.outputs, r.histories};
    j->append(rec);
  }
}

}  // namespace

TEST(Cube, AssemblesInPlanOrderWithNaNPadding) {
  ScratchDir dir("cube");
  Job job = guideway::testing::make_test_job(5);
  const Plan plan = make_plan(job);
  fill_journal(job, plan, dir / "j");
  auto journal = Journal::open_read(dir / "j");
  const Cube cube = assemble_cube(job, plan, *journal, guideway::testing::test_catalogue());
  EXPECT_EQ(cube.shape(), (std::vector<std::size_t>{5, 3}));
  // cheap_case: 2 + round(10 Vc) % 3 harmonics -> max 4 over Vc = 0.1..0.5.
  EXPECT_EQ(cube.harmonic, 4u);
  EXPECT_EQ(cube.span, 2u);
  ASSERT_EQ(cube.outputs.size(), 3u);  // Yof_max is coupled-only: absent for solver: partial
  EXPECT_EQ(cube.outputs[1].name, "af");
  // Cell (Vc = 0.1, zip 0): 3 harmonics 0.1/n, the fourth padded with NaN.
  const auto& af = cube.outputs[1].data;
  EXPECT_NEAR(af[0], 0.1, 1e-15);
  EXPECT_NEAR(af[2], 0.1 / 3, 1e-15);
  EXPECT_TRUE(std::isnan(af[3]));
  // The failing corner (Vc = 0.3, camber = 0.2) -> cell (2, 2).
  const std::size_t bad = 2 * 3 + 2;
  EXPECT_EQ(cube.status[bad], 2);
  EXPECT_EQ(cube.error[bad], "test: this corner fails on purpose");
  EXPECT_TRUE(std::isnan(cube.outputs[0].data[bad]));
  EXPECT_EQ(cube.status[0], 1);
  EXPECT_EQ(cube.solver_used[0], "partial");
  EXPECT_EQ(cube.case_id[bad], job.case_id(bad));
  EXPECT_EQ(cube.attrs.at("job_sha256"), job.sha256);
  EXPECT_EQ(cube.attrs.at("job_yaml"), job.yaml_text);
  EXPECT_EQ(cube.attrs.at("created").size(), 20u);  // 2026-01-01T00:00:00Z
  EXPECT_EQ(cube.attrs.at("created").back(), 'Z');
}

TEST(Cube, OnlyRequestedOutputs) {
  ScratchDir dir("cube");
  Job job = guideway::testing::make_test_job(2);
  job.outputs = {"Ym"};
  const Plan plan = make_plan(job);
  fill_journal(job, plan, dir / "j");
  const Cube cube = assemble_cube(job, plan, *Journal::open_read(dir / "j"), guideway::testing::test_catalogue());
  ASSERT_EQ(cube.outputs.size(), 1u);
  EXPECT_EQ(cube.outputs[0].name, "Ym");
  EXPECT_EQ(cube.harmonic, 0u);  // no harmonic output, no harmonic dimension
}

TEST(Cube, WritesAndReadsBackExactly) {
  ScratchDir dir("cube");
  Job job = guideway::testing::make_test_job(4);
  job.histories = true;
  const Plan plan = make_plan(job);
  fill_journal(job, plan, dir / "j");
  const Cube cube = assemble_cube(job, plan, *Journal::open_read(dir / "j"), guideway::testing::test_catalogue());
  EXPECT_EQ(cube.sample, 3u);
  write_cube(cube, dir / "out.h5");
  EXPECT_FALSE(std::filesystem::exists(dir / ("out.h5.tmp-" + std::to_string(::getpid()))));
  const Cube back = read_cube(dir / "out.h5");
  expect_same_cube(cube, back);
  EXPECT_EQ(back.attrs.at("job_yaml"), job.yaml_text);
  EXPECT_EQ(back.attrs.at("study"), "response");

  // Layout details of contract.md: status flags, units, dimension scales.
  h5::Node f = h5::open_file_read(dir / "out.h5");
  EXPECT_EQ(f.attr_int("guideway_format"), 1);
  EXPECT_EQ(f.open_dataset("status").attr_string("flag_meanings"), "pending done failed");
  EXPECT_EQ(f.open_dataset("af").shape(), (std::vector<std::size_t>{4, 3, 4}));
  EXPECT_EQ(f.open_dataset("Vc").attr_string("units"), "1");
  EXPECT_EQ(f.open_dataset("af").attr_string("long_name"), "front pad acceleration, cosine coefficient");
  EXPECT_EQ(H5DSis_scale(f.open_dataset("Vc").id()), 1);
  EXPECT_EQ(H5DSis_scale(f.open_dataset("zip1").id()), 1);
  EXPECT_EQ(H5DSis_scale(f.open_dataset("harmonic").id()), 1);
  EXPECT_EQ(H5DSis_attached(f.open_dataset("xi_m").id(), f.open_dataset("zip1").id(), 0), 1);
  EXPECT_EQ(H5DSis_attached(f.open_dataset("af").id(), f.open_dataset("harmonic").id(), 2), 1);
  EXPECT_EQ(f.open_dataset("harmonic").read_int64(), (std::vector<std::int64_t>{1, 2, 3, 4}));
  EXPECT_EQ(f.open_dataset("zip1").read_int64(), (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(f.open_group("histories").open_dataset("y_front").shape(),
            (std::vector<std::size_t>{4, 3, 3}));
}

// A text-valued grid key (a swept section name) is a vlen string dimension scale.
TEST(Cube, TextDimensionRoundTrips) {
  ScratchDir dir("cube");
  Cube cube;
  CubeDim d;
  d.name = "section";
  d.size = 2;
  d.coords.push_back(CubeCoordinate{"section", "", true, {}, {"twin_i_beam", "box"}});
  cube.dims.push_back(d);
  cube.outputs.push_back(CubeVariable{"EI", "N m^2", "flexural rigidity", TrailingDim::None, {1e9, 2e9}});
  cube.status = {1, 1};
  cube.case_id = {"a", "b"};
  cube.error = {"", ""};
  cube.solver_used = {"", ""};
  write_cube(cube, dir / "t.h5");
  const Cube back = read_cube(dir / "t.h5");
  expect_same_cube(cube, back);
  EXPECT_EQ(back.dims[0].coords[0].texts[1], "box");
}

// A job without sweep dimensions gives 0-d (scalar) datasets.
TEST(Cube, ZeroDimensionalJob) {
  ScratchDir dir("cube");
  Job job = guideway::testing::make_test_job(1);
  job.fixed["Vc"] = 0.2;
  job.fixed["xi_m"] = 0.0;
  job.fixed["camber"] = 0.0;
  job.dims.clear();
  const Plan plan = make_plan(job);
  ASSERT_EQ(plan.ids.size(), 1u);
  fill_journal(job, plan, dir / "j");
  const Cube cube = assemble_cube(job, plan, *Journal::open_read(dir / "j"), guideway::testing::test_catalogue());
  write_cube(cube, dir / "z.h5");
  h5::Node f = h5::open_file_read(dir / "z.h5");
  EXPECT_TRUE(f.open_dataset("Ym").shape().empty());
  EXPECT_EQ(f.open_dataset("af").shape(), (std::vector<std::size_t>{4}));  // 2 + round(2) % 3
  EXPECT_NEAR(f.open_dataset("Ym").read_doubles().at(0), std::sin(0.2), 1e-15);
  expect_same_cube(cube, read_cube(dir / "z.h5"));
}

TEST(Cube, UnwritablePlaceIsAnIoErrorNamingTheFile) {
  ScratchDir dir("cube");
  Cube cube;
  cube.status = {0};
  cube.case_id = cube.error = cube.solver_used = {""};
  const auto out = dir / "no-such-dir" / "c.h5";
  try {
    write_cube(cube, out);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create HDF5 file"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no-such-dir"), std::string::npos);
  }
}

TEST(Cube, ReadingSomethingElseIsAnIoError) {
  ScratchDir dir("cube");
  std::ofstream(dir / "x.h5") << "not hdf5";
  EXPECT_THROW(read_cube(dir / "x.h5"), IoError);
}

// Shards 1/2 and 2/2 merged give exactly the single-machine cube (issue 6).
TEST(Merge, ShardsGiveTheSingleRunCube) {
  ScratchDir dir("merge");
  Job job = guideway::testing::make_test_job(5);
  const auto cat = guideway::testing::test_catalogue();
  const Plan full = make_plan(job);
  fill_journal(job, full, dir / "full.j");
  const Cube whole = assemble_cube(job, full, *Journal::open_read(dir / "full.j"), cat);
  std::vector<Cube> parts;
  for (std::size_t s = 1; s <= 2; ++s) {
    const Plan p = make_plan(job, Shard{s, 2});
    fill_journal(job, p, dir / ("p" + std::to_string(s)));
    write_cube(assemble_cube(job, p, *Journal::open_read(dir / ("p" + std::to_string(s))), cat),
               dir / ("p" + std::to_string(s) + ".h5"));
    parts.push_back(read_cube(dir / ("p" + std::to_string(s) + ".h5")));
  }
  EXPECT_EQ(parts[0].attrs.at("shard"), "1/2");
  const CubeCounts c1 = count_cells(parts[0]);
  EXPECT_EQ(c1.done + c1.failed + c1.pending, 8u);  // cells 0, 2, ..., 14 of 15
  MergeReport report;
  const Cube merged = merge_cubes(parts, {"p1.h5", "p2.h5"}, report);
  EXPECT_TRUE(report.missing.empty());
  EXPECT_TRUE(report.duplicated.empty());
  expect_same_cube(whole, merged);
  EXPECT_EQ(merged.attrs.count("shard"), 0u);

  // One part alone: the other half is reported missing; the same part twice: duplicated.
  MergeReport half;
  merge_cubes({parts[0]}, {"p1.h5"}, half);
  EXPECT_EQ(half.missing.size(), 7u);
  MergeReport twice;
  merge_cubes({parts[0], parts[0]}, {"p1.h5", "again.h5"}, twice);
  EXPECT_EQ(twice.duplicated.size(), 8u);
}

TEST(Merge, RefusesPartsOfDifferentJobsNamingThem) {
  Cube a, b;
  a.attrs = {{"job_sha256", std::string(64, 'a')}, {"job_name", "one"}};
  b.attrs = {{"job_sha256", std::string(64, 'b')}, {"job_name", "two"}};
  MergeReport r;
  try {
    merge_cubes({a, b}, {"one.part-1-of-2.h5", "two.part-2-of-2.h5"}, r);
    FAIL();
  } catch (const UsageError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("different jobs"), std::string::npos) << m;
    EXPECT_NE(m.find("one.part-1-of-2.h5"), std::string::npos) << m;
    EXPECT_NE(m.find("two.part-2-of-2.h5"), std::string::npos) << m;
  }
}

namespace {
// A written cube of the 4 x 3 test job, its path.
std::filesystem::path written_cube(const ScratchDir& dir, Job& job) {
  job = guideway::testing::make_test_job(4);
  const Plan plan = make_plan(job);
  fill_journal(job, plan, dir / "j");
  write_cube(assemble_cube(job, plan, *Journal::open_read(dir / "j"), guideway::testing::test_catalogue()),
             dir / "out.h5");
  return dir / "out.h5";
}

}  // namespace

// Integrity (docs/cube-format.md): the seal names the job and matches; one bit changed anywhere
// after the user block is refused with the file's name, before HDF5 parses it.
TEST(Cube, SealDetectsOneChangedBitAnywhere) {
  ScratchDir dir("cube");
  Job job;
  const auto out = written_cube(dir, job);
  const h5::Seal seal = h5::read_seal(out, true);
  EXPECT_TRUE(seal.present && seal.intact);
  EXPECT_EQ(seal.job_name, job.name);
  const auto size = std::filesystem::file_size(out);
  for (std::uintmax_t at : {std::uintmax_t{600}, size / 2, size - 1}) {
    std::filesystem::copy_file(out, dir / "d.h5", std::filesystem::copy_options::overwrite_existing);
    guideway::testing::xor_byte(dir / "d.h5", at, 0x01);  // one bit
    try {
      (void)read_cube(dir / "d.h5");
      FAIL() << "damage at byte " << at << " not detected";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("damaged"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("d.h5"), std::string::npos) << e.what();
    }
  }
}

// The per-dataset digest catches what the seal cannot see: values changed and resealed.
TEST(Cube, DatasetDigestDetectsChangedValues) {
  ScratchDir dir("cube");
  Job job;
  const auto out = written_cube(dir, job);
  {
    h5::Handle f(H5Fopen(out.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    h5::Handle d(H5Dopen2(f.id(), "Ym", H5P_DEFAULT), H5Dclose);
    std::vector<double> v(12, 0.125);
    ASSERT_GE(H5Dwrite(d.id(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
  }
  h5::seal_file(out, job.name);  // a consistent seal over changed data
  try {
    (void)read_cube(out);
    FAIL() << "changed values not detected";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/Ym: damaged data"), std::string::npos) << e.what();
  }
}

// Output safety: what is at the path decides, and the message names the path and --force.
TEST(Cube, OutputTargetRule) {
  ScratchDir dir("cube");
  Job job;
  const auto cube = written_cube(dir, job);
  EXPECT_NO_THROW(check_output_target(dir / "absent.h5", job.name, false, "run"));
  EXPECT_NO_THROW(check_output_target(cube, job.name, false, "run"));
  std::ofstream(dir / "notes.txt") << "x";
  try {
    check_output_target(dir / "notes.txt", job.name, false, "run");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("notes.txt exists and is not an HDF5 file"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos);
  }
  EXPECT_NO_THROW(check_output_target(dir / "notes.txt", job.name, true, "run"));
  EXPECT_THROW(check_output_target(cube, "another-job", false, "merge"), UsageError);
  EXPECT_THROW(check_output_target(dir / ".", job.name, true, "run"), UsageError);  // a directory, even forced
}

// A cube embeds the latest journal record of each case, in plan order: a journal rebuilt from
// it holds every case the original did.
TEST(Cube, EmbedsItsJournalRecords) {
  ScratchDir dir("cube");
  Job job;
  const auto out = written_cube(dir, job);
  const Cube back = read_cube(out);
  std::vector<std::string> ids;
  Journal::for_each_encoded(back.journal_records, out.string(),
                            [&](std::string_view id, std::string_view) { ids.emplace_back(id); });
  const Plan plan = make_plan(job);
  EXPECT_EQ(ids, plan.ids);
  Journal::create_from_records(dir / "rebuilt.journal", JournalHeader{job.sha256, "x", 12},
                               back.journal_records);
  auto rebuilt = Journal::open_read(dir / "rebuilt.journal");
  auto original = Journal::open_read(dir / "j");
  EXPECT_EQ(rebuilt->record_count(), original->index().size());
  for (const auto& id : plan.ids)
    EXPECT_EQ(rebuilt->read_at(rebuilt->find(id)->offset).outputs,
              original->read_at(original->find(id)->offset).outputs);
}
