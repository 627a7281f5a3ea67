// `emma eval` split up: --shard K/N runs a shard's runs into a records file, --merge makes the tables from
// the shards' records, --jobs J runs J plans at a time; each writes exactly what one unsharded --jobs 1 run
// does.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "cli_helpers.hpp"

namespace {

using cli_test::read_file;
using cli_test::read_lines;
using cli_test::Result;
using cli_test::run;
using cli_test::ScratchDir;

// 14 runs of every kind: simulations, trials at two speeds, an ablation's variants, a run that replans.
const std::string kShardsSuite = cli_test::kSource + "/tests/data/good/suite_shards.yaml";
// 3 runs: shard 1/2 gets one, 2/2 two.
const std::string kShortSuite = cli_test::kSource + "/tests/data/good/suite_short.yaml";

// Every file under `dir`/runs, relative to `dir`.
std::set<std::string> run_files(const std::string& dir) {
  std::set<std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir + "/runs"))
    if (e.is_regular_file()) files.insert(std::filesystem::relative(e.path(), dir).string());
  return files;
}

// The reports an unsharded evaluation writes, byte for byte.
void expect_same_reports(const std::string& expected, const std::string& actual) {
  for (const char* file : {"/tables.md", "/runs.csv", "/reproduction.md", "/sigma_la.png"}) {
    const std::string want = read_file(expected + file);
    EXPECT_FALSE(want.empty()) << expected << file;
    EXPECT_TRUE(read_file(actual + file) == want) << actual << file << " differs from " << expected << file;
  }
}

void expect_refused(const std::string& args, int code, const std::string& text) {
  const Result r = run(args);
  EXPECT_EQ(r.exit_code, code) << args << "\n" << r.out << r.err;
  EXPECT_NE(r.err.find(text), std::string::npos) << args << "\n" << r.err;
}

TEST(CliShards, FourShardsMergedWriteTheUnshardedReports) {
  const ScratchDir scratch("emma_cli_shards");
  const std::string full = scratch.path + "/full", shards = scratch.path + "/shards";
  const std::string merged = scratch.path + "/merged";
  ASSERT_EQ(run("eval --jobs 1 --suite " + kShardsSuite + " -o " + full).exit_code, 0);
  std::size_t records = 0;
  for (int k = 1; k <= 4; ++k) {
    const Result r =
        run("eval --jobs 1 --suite " + kShardsSuite + " --shard " + std::to_string(k) + "/4 -o " + shards);
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    const std::vector<std::string> lines = read_lines(shards + "/shard-" + std::to_string(k) + "-of-4.jsonl");
    ASSERT_FALSE(lines.empty()) << k;
    EXPECT_EQ(lines[0].find("{\"format\":\"emma-eval-shard/1\""), 0u) << lines[0];
    EXPECT_GT(lines.size(), 1u) << "shard " << k << " of the 14 runs got none";
    records += lines.size() - 1;
  }
  EXPECT_EQ(records, 14u);
  EXPECT_FALSE(std::filesystem::exists(shards + "/tables.md"));  // a shard writes records, not tables

  // The merge into another folder copies each run's folder there too.
  const Result m = run("eval --merge " + shards + " -o " + merged);
  ASSERT_EQ(m.exit_code, 0) << m.out << m.err;
  expect_same_reports(full, merged);
  EXPECT_EQ(run_files(merged), run_files(full));
  const std::string replans = read_file(full + "/runs/stall_replan/emma/replans.csv");
  EXPECT_FALSE(replans.empty());  // the run that replans did
  EXPECT_EQ(read_file(merged + "/runs/stall_replan/emma/replans.csv"), replans);
}

TEST(CliShards, TwoJobsWriteWhatOneJobWrites) {
  const ScratchDir scratch("emma_cli_jobs");
  const std::string one = scratch.path + "/one", two = scratch.path + "/two";
  ASSERT_EQ(run("eval --jobs 1 --suite " + kShardsSuite + " -o " + one).exit_code, 0);
  const Result r = run("eval --jobs 2 --suite " + kShardsSuite + " -o " + two);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.err.find("[14/14]"), std::string::npos) << r.err;  // one progress line per run
  expect_same_reports(one, two);
  const std::set<std::string> files = run_files(one);
  EXPECT_EQ(run_files(two), files);
  for (const std::string& f : files) {  // metrics.json has wall-clock timings; the rest is seeded
    if (f.find("metrics.json") == std::string::npos) {
      EXPECT_TRUE(read_file(two + "/" + f) == read_file(one + "/" + f)) << f;
    }
  }
}

// The environment gives the shard (SLURM's array task, Kubernetes' completion index) and a rerun writes the
// same bytes; a merge short of a shard, or given one twice, says which and exits 7; shards of another build
// are refused (exit 1).
TEST(CliShards, MergeNamesMissingAndDuplicatedShards) {
  const ScratchDir scratch("emma_cli_merge");
  const std::string one = scratch.path + "/one", two = scratch.path + "/two";
  setenv("SLURM_ARRAY_TASK_ID", "1", 1);
  setenv("SLURM_ARRAY_TASK_COUNT", "2", 1);
  const Result slurm = run("eval --suite " + kShortSuite + " --shard env -o " + one);
  unsetenv("SLURM_ARRAY_TASK_ID");
  unsetenv("SLURM_ARRAY_TASK_COUNT");
  ASSERT_EQ(slurm.exit_code, 0) << slurm.out << slurm.err;
  setenv("JOB_COMPLETION_INDEX", "1", 1);  // counts from 0: shard 2
  const Result kubernetes = run("eval --suite " + kShortSuite + " --shard env/2 -o " + two);
  unsetenv("JOB_COMPLETION_INDEX");
  ASSERT_EQ(kubernetes.exit_code, 0) << kubernetes.out << kubernetes.err;
  const std::string shard1 = one + "/shard-1-of-2.jsonl", shard2 = two + "/shard-2-of-2.jsonl";
  ASSERT_TRUE(std::filesystem::exists(shard1) && std::filesystem::exists(shard2));
  // A rerun of a shard, given as K/N this time, rewrites the same bytes.
  const std::string first = read_file(shard1);
  ASSERT_EQ(run("eval --suite " + kShortSuite + " --shard 1/2 -o " + one).exit_code, 0);
  EXPECT_TRUE(read_file(shard1) == first);

  expect_refused(
      "eval --merge " + one + " -o " + scratch.path + "/m", 7,
      "shard 2/2 is missing (no shard-2-of-2.jsonl given): its 2 run(s) short_inspection/emma/trial_");
  expect_refused("eval --merge " + one + " " + two + " " + shard2 + " -o " + scratch.path + "/m", 7,
                 "shard 2/2 is given 2 times: " + shard2 + ", " + shard2);
  expect_refused("eval --merge " + one + " " + two + " " + shard2 + " -o " + scratch.path + "/m", 7,
                 "2 run(s) in more than one file");
  EXPECT_FALSE(std::filesystem::exists(scratch.path + "/m/tables.md"));
  ASSERT_EQ(run("eval --merge " + one + " " + two + " -o " + scratch.path + "/m").exit_code, 0);
  EXPECT_EQ(read_lines(scratch.path + "/m/runs.csv").size(), 1u + 3u);

  // Shard 2 as another build wrote it: its revision edited in the header and every record.
  std::string other = read_file(shard2);
  const std::string key = "\"git_revision\":\"";
  for (std::size_t at = other.find(key); at != std::string::npos; at = other.find(key, at + 1))
    other.insert(at + key.size(), "0ther");
  const std::string other_file = scratch.path + "/shard-2-of-2.jsonl";
  std::ofstream(other_file, std::ios::binary) << other;
  expect_refused("eval --merge " + shard1 + " " + other_file + " -o " + scratch.path + "/m", 1,
                 "rerun the shards with one build");
}

TEST(CliShards, BadShardsAndJobsAreUsageErrors) {
  const ScratchDir scratch("emma_cli_bad_shard");
  const std::string eval = "eval --suite " + kShortSuite + " -o " + scratch.path;
  expect_refused(eval + " --shard 5/4", 2, "K = 5 of N = 4; K must be 1 to N");
  expect_refused(eval + " --shard 0/0", 2, "N = 0 shards");
  expect_refused(eval + " --shard 0/4", 2, "K must be 1 to N (shards count from 1)");
  expect_refused(eval + " --shard 2", 2, "expected K/N");
  expect_refused(eval + " --shard env", 2, "neither SLURM_ARRAY_TASK_ID");
  setenv("SLURM_ARRAY_TASK_ID", "0", 1);
  expect_refused(eval + " --shard env/4", 2, "shards count from 1");
  unsetenv("SLURM_ARRAY_TASK_ID");
  setenv("JOB_COMPLETION_INDEX", "0", 1);
  expect_refused(eval + " --shard env", 2, "use --shard env/N");
  unsetenv("JOB_COMPLETION_INDEX");
  expect_refused(eval + " --jobs 0", 2, "--jobs");
  std::filesystem::create_directories(scratch.path + "/shards");
  expect_refused("eval --merge " + scratch.path + "/shards --shard 1/2 -o " + scratch.path, 2, "excludes");
  EXPECT_FALSE(std::filesystem::exists(scratch.path + "/runs"));  // nothing ran
}

}  // namespace
