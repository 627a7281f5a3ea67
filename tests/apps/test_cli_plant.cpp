// `--plant INSTANCE` of emma run and emma eval: the manifests' disabled `mujoco` plant taken for the runs,
// the same seed giving the same trajectory.csv byte for byte, metrics.json naming the plant, and an
// instance the manifest lacks refused before any run.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_helpers.hpp"

namespace {

using cli_test::kSource;
using cli_test::read_file;
using cli_test::run;
using cli_test::ScratchDir;

const std::string kUr5e = kSource + "/robots/raigor_ur5e/manifest.yaml";
const std::string kAblation = kSource + "/scenarios/ablation_glass_holding.yaml";

TEST(CliPlant, MujocoRunsRepeatByteForByteAndSayWhichPlant) {
  const ScratchDir scratch("emma_cli_plant");
  std::string trajectories[2];
  for (int k = 0; k < 2; ++k) {
    const std::string dir = scratch.path + "/" + std::to_string(k);
    const auto r = run("run " + kUr5e + " " + kAblation + " --variant F3B-P3 --plant mujoco -o " + dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    trajectories[k] = read_file(dir + "/F3B-P3/trajectory.csv");
    const nlohmann::json m = nlohmann::json::parse(read_file(dir + "/F3B-P3/metrics.json"));
    EXPECT_EQ(m["controllers"]["plant"], "mujoco");
  }
  EXPECT_GT(trajectories[0].size(), 100000u);
  EXPECT_EQ(trajectories[0], trajectories[1]);
}

TEST(CliPlant, AnInstanceTheManifestLacksIsRefusedBeforeAnyRun) {
  const ScratchDir scratch("emma_cli_plant_bad");
  const auto r = run("run " + kUr5e + " " + kAblation + " --plant nosuch -o " + scratch.path);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("'nosuch' is not an enabled plant instance"), std::string::npos) << r.err;
}

}  // namespace
