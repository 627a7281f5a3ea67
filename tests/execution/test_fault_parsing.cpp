// The execution section's faults: the `faults:` list and the older keys as entries of it, and `emma run`'s
// files on a run through three faults: trajectory.csv has every tick up to the stop with what the loop did,
// metrics.json the faults injected and the faults the loop saw.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "emma/kernel/scenario.hpp"

namespace emma {
namespace fault_parsing_test {

const std::string kSource = EMMA_SOURCE_DIR;

TEST(FaultParsing, TheListAndTheOlderKeysGiveOneListOfFaults) {
  const Scenario s = load_scenario(kSource + "/tests/data/good/run_faults.yaml");
  const std::vector<InjectedFault>& f = s.execution->faults;
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f[0].kind, InjectedFault::Kind::kMocapDropout);
  EXPECT_DOUBLE_EQ(f[0].at, 0.5);
  EXPECT_DOUBLE_EQ(f[0].duration, 0.2);
  EXPECT_EQ(f[1].kind, InjectedFault::Kind::kMeasurementBurst);
  EXPECT_EQ(f[2].kind, InjectedFault::Kind::kServoStuck);
  EXPECT_EQ(f[2].joint, 0);  // joints count from 1 in the file
  EXPECT_EQ(f[3].kind, InjectedFault::Kind::kChassisStall);
  EXPECT_DOUBLE_EQ(f[3].duration, 0.1);
  EXPECT_DOUBLE_EQ(s.execution->measurement_timeout, 0.4);
}

std::vector<std::string> read_lines(const std::string& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(FaultParsing, EmmaRunWritesWhatTheLoopDidAboutEachFault) {
  const std::string dir = (std::filesystem::temp_directory_path() / "emma_fault_files").string();
  std::filesystem::remove_all(dir);
  const std::string command = std::string(EMMA_BINARY) + " run " + kSource +
                              "/robots/raigor_ur5e/manifest.yaml " + kSource +
                              "/tests/data/good/run_faults.yaml -o " + dir + " > /dev/null";
  EXPECT_NE(std::system(command.c_str()), 0) << "the run stops at the servo fault";
  const std::vector<std::string> lines = read_lines(dir + "/trajectory.csv");
  ASSERT_GT(lines.size(), 1502u);  // header, then every tick from 0 past the servo fault at 1.5 s
  EXPECT_NE(lines[0].find(",fixed,loop,fault"), std::string::npos) << lines[0];
  EXPECT_EQ(lines[1].substr(lines[1].size() - 7), ",track,");
  EXPECT_EQ(lines[501].rfind("0.5000,", 0), 0u);
  EXPECT_EQ(lines[501].substr(lines[501].size() - 23), ",bridge,stale_base_pose");
  EXPECT_EQ(lines[1001].substr(lines[1001].size() - 26), ",bridge,stale_measurements");
  EXPECT_EQ(lines.back().substr(lines.back().size() - 17), ",rest,servo_fault");
  std::ifstream json(dir + "/metrics.json");
  const nlohmann::json m = nlohmann::json::parse(json);
  EXPECT_EQ(m["run"]["status"], "diverged");
  ASSERT_EQ(m["faults"]["injected"].size(), 4u);
  EXPECT_EQ(m["faults"]["injected"][0]["kind"], "mocap_dropout");
  const nlohmann::json& seen = m["faults"]["detected"];
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(seen[0]["kind"], "stale_base_pose");
  EXPECT_NEAR(seen[0]["detected_t_s"].get<double>(), 0.5, 1e-9);
  EXPECT_NEAR(seen[0]["end_t_s"].get<double>(), 0.7, 1e-9);
  EXPECT_EQ(seen[1]["kind"], "stale_measurements");
  EXPECT_EQ(seen[2]["kind"], "servo_fault");
  EXPECT_EQ(seen[2]["detected_tick"].get<long>() + 2, static_cast<long>(lines.size()));  // the last row
  EXPECT_NEAR(m["run"]["stop_time_s"].get<double>(), seen[2]["detected_t_s"].get<double>(), 1e-12);
  std::filesystem::remove_all(dir);
}

// The paper's IV-B with one fault per variant (docs/closed_loop.md's fault table): a variant's faults stand
// in place of the section's, and `emma run --variant` on the stuck shoulder stops the robot within the
// servo watch's window and patience of the joint sticking, with the injected joint in metrics.json.
TEST(FaultParsing, AVariantsFaultsStandInPlaceOfTheSections) {
  const Scenario s = load_scenario(kSource + "/scenarios/faults/faults_during_grasping.yaml");
  ASSERT_TRUE(s.execution);
  EXPECT_TRUE(s.execution->faults.empty());
  const std::vector<ExecutionVariant>& v = s.execution->variants;
  ASSERT_EQ(v.size(), 9u);
  ASSERT_TRUE(v[0].faults);
  EXPECT_TRUE(v[0].faults->empty());  // healthy
  ASSERT_TRUE(v[5].faults);
  ASSERT_EQ(v[5].faults->size(), 1u);
  EXPECT_EQ(v[5].faults->front().kind, InjectedFault::Kind::kServoStuck);
  EXPECT_EQ(v[5].faults->front().joint, 0);
  EXPECT_DOUBLE_EQ(v[5].faults->front().at, 28.5);
}

TEST(FaultParsing, AStuckShoulderDuringTheGraspApproachStopsTheRobotWithinTheWatchsWindow) {
  const std::string dir = (std::filesystem::temp_directory_path() / "emma_fault_variant").string();
  std::filesystem::remove_all(dir);
  const std::string command =
      std::string(EMMA_BINARY) + " run " + kSource + "/robots/raigor_ur5e/manifest.yaml " + kSource +
      "/scenarios/faults/faults_during_grasping.yaml --variant servo_stuck_shoulder -o " + dir +
      " > /dev/null";
  EXPECT_NE(std::system(command.c_str()), 0) << "the run stops at the servo fault";
  std::ifstream json(dir + "/servo_stuck_shoulder/metrics.json");
  const nlohmann::json m = nlohmann::json::parse(json);
  ASSERT_EQ(m["faults"]["injected"].size(), 1u);
  EXPECT_EQ(m["faults"]["injected"][0]["kind"], "servo_stuck");
  EXPECT_EQ(m["faults"]["injected"][0]["joint"], 1);
  const nlohmann::json& seen = m["faults"]["detected"];
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0]["kind"], "servo_fault");
  const long after = seen[0]["detected_tick"].get<long>() - 28500;  // 1 kHz
  const double window = m["settings"]["servo_window_s"], patience = m["settings"]["servo_still_time_s"];
  EXPECT_GE(after, std::lround((window + patience) * 1000.0) - 1);  // the joint must stand that long
  EXPECT_LE(after, std::lround((window + patience) * 1000.0) + 100);
  EXPECT_EQ(m["faults"]["servo_watch"]["joint"], 1);
  const std::vector<std::string> lines = read_lines(dir + "/servo_stuck_shoulder/trajectory.csv");
  EXPECT_EQ(static_cast<long>(lines.size()), seen[0]["detected_tick"].get<long>() + 2);
  EXPECT_EQ(lines.back().substr(lines.back().size() - 17), ",rest,servo_fault");
  std::filesystem::remove_all(dir);
}

}  // namespace fault_parsing_test
}  // namespace emma
