// Faults in the closed loop (docs/closed_loop.md, "Faults"): on the glass-holding swing (the EE held while
// the chassis swings its yaw), each injected fault ends in a safe state: the run goes on within the task's
// tolerance where the fault allows, or the arm and the chassis are commanded to rest within one tick of the
// loop noticing; the run's record says what the loop saw, when and what it did.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "emma/kernel/metrics.hpp"
#include "emma/kernel/scenario.hpp"

namespace emma {
namespace faults_test {

const std::string kSource = EMMA_SOURCE_DIR;

struct Swing {
  Scenario scenario;
  std::unique_ptr<Robot> robot;
  ExecutionSettings settings;
  Path reference;
};

Swing swing(const Scenario& scenario) {
  Swing s{scenario, load_robot(scenario), *scenario.execution, {}};
  s.settings.faults.clear();
  s.reference = swing_reference_path(*s.robot, s.settings.swing_reference);
  return s;
}

Swing glass_holding() {
  return swing(load_scenario(kSource + "/scenarios/ablation_glass_holding.yaml"));
}

InjectedFault fault(InjectedFault::Kind kind, double at, double duration = 0.0, int joint = 0) {
  InjectedFault f;
  f.kind = kind;
  f.at = at;
  f.duration = duration;
  f.joint = joint;
  return f;
}

struct Outcome {
  RunResult run;
  RunMetrics metrics;
};

Outcome run(const Swing& s, const std::vector<InjectedFault>& faults, const std::string& arm = "f3b") {
  ExecutionSettings settings = s.settings;
  settings.faults = faults;
  Outcome o;
  o.run = run_closed_loop(*s.robot, s.reference, settings, arm, s.scenario.seed);
  const CollisionValidator validator(s.robot->model(), *s.robot->world(), s.robot->manifest().clearances);
  o.metrics = compute_metrics(o.run, settings, &validator);
  return o;
}

// The run stopped at the tick the loop noticed the fault, with that tick logged at rest.
void expect_stopped_at_rest(const RunResult& r, const std::string& kind) {
  ASSERT_FALSE(r.faults.empty());
  const FaultEvent& e = r.faults.back();
  EXPECT_EQ(e.kind, kind);
  EXPECT_DOUBLE_EQ(r.stop_time, e.t);
  ASSERT_FALSE(r.samples.empty());
  const RunSample& last = r.samples.back();
  EXPECT_DOUBLE_EQ(last.t, e.t);  // logged up to and including that tick
  EXPECT_EQ(static_cast<long>(r.samples.size()) - 1, e.tick);
  EXPECT_EQ(last.mode, LoopMode::kRest);
  EXPECT_EQ(last.qdot_command.norm(), 0.0);
  EXPECT_EQ(last.v_command, 0.0);
  EXPECT_EQ(last.omega_command, 0.0);
  EXPECT_EQ(last.fault, static_cast<int>(r.faults.size()) - 1);
  EXPECT_NE(e.action.find("commanded to rest"), std::string::npos) << e.action;
}

TEST(Faults, AMotionCaptureDropoutIsBridgedAndTheGlassStaysHeld) {
  const Swing s = glass_holding();
  const Outcome healthy = run(s, {});
  const Outcome o = run(s, {fault(InjectedFault::Kind::kMocapDropout, 5.0, 0.2)});
  EXPECT_EQ(o.run.status, Status::kOk) << o.run.stop_reason;
  ASSERT_EQ(o.run.faults.size(), 1u);
  const FaultEvent& e = o.run.faults[0];
  EXPECT_EQ(e.kind, "stale_base_pose");
  EXPECT_NEAR(e.t, 5.0, 1e-9);  // the first tick without a pose
  EXPECT_NEAR(e.end_t, 5.2, 1e-9);
  EXPECT_NE(e.action.find("bridged 200 ticks"), std::string::npos) << e.action;
  for (const RunSample& x : o.run.samples)
    EXPECT_EQ(x.mode, x.t >= 5.0 - 1e-9 && x.t < 5.2 - 1e-9 ? LoopMode::kBridge : LoopMode::kTrack) << x.t;
  EXPECT_TRUE(o.metrics.success);
  for (const std::string& f : o.metrics.failures) ADD_FAILURE() << f;
  // The pose carried on with the IMU's twist: the EE moves little more than without the dropout.
  EXPECT_LT(o.metrics.fixed_position_error_max, healthy.metrics.fixed_position_error_max + 0.002);
}

TEST(Faults, ADelayedBurstOfMeasurementsIsReplayedAndTheGlassStaysHeld) {
  const Swing s = glass_holding();
  const Outcome o = run(s, {fault(InjectedFault::Kind::kMeasurementBurst, 5.0, 0.1)});
  EXPECT_EQ(o.run.status, Status::kOk) << o.run.stop_reason;
  ASSERT_EQ(o.run.faults.size(), 1u);
  const FaultEvent& e = o.run.faults[0];
  EXPECT_EQ(e.kind, "stale_measurements");
  EXPECT_NEAR(e.t, 5.0, 1e-9);
  EXPECT_NEAR(e.end_t, 5.1, 1e-9);
  EXPECT_NE(e.action.find("100 late measurements replayed"), std::string::npos) << e.action;
  EXPECT_TRUE(o.metrics.success);
  for (const std::string& f : o.metrics.failures) ADD_FAILURE() << f;
}

TEST(Faults, AMeasurementGapBeyondTheTimeoutStopsTheRobot) {
  const Swing s = glass_holding();
  const Outcome o = run(s, {fault(InjectedFault::Kind::kMeasurementBurst, 5.0, 1.0)});
  EXPECT_EQ(o.run.status, Status::kInvalidInput);
  expect_stopped_at_rest(o.run, "measurement_timeout");
  // The first tick whose newest measurement (4.999 s) is older than the timeout.
  EXPECT_NEAR(o.run.stop_time, 4.999 + s.settings.measurement_timeout + 0.001, 1e-9);
  ASSERT_EQ(o.run.faults.size(), 2u);
  EXPECT_EQ(o.run.faults[0].kind, "stale_measurements");
  EXPECT_LT(o.run.faults[0].end_t, 0.0) << "not over when the run stopped";
}

// The shoulder pan carries the swing's yaw: stuck, the loop finds its travel falling behind the command.
TEST(Faults, AServoThatStopsFollowingIsDetectedAndTheRobotBroughtToRest) {
  const Swing s = glass_holding();
  const Outcome o = run(s, {fault(InjectedFault::Kind::kServoStuck, 5.0, 0.0, 0)});
  EXPECT_EQ(o.run.status, Status::kDiverged);
  expect_stopped_at_rest(o.run, "servo_fault");
  EXPECT_GT(o.run.stop_time, 5.0);
  EXPECT_LT(o.run.stop_time, 5.5);
  EXPECT_NE(o.run.faults.back().action.find("joint 1 "), std::string::npos) << o.run.faults.back().action;
}

TEST(Faults, HealthyRunsRaiseNoFault) {
  const Swing s = glass_holding();
  const Outcome o = run(s, {});
  EXPECT_EQ(o.run.status, Status::kOk);
  EXPECT_TRUE(o.run.faults.empty());
}

// A manifest of the default robot with one more arm controller: F3B behind throwing_controller.
std::string manifest_with_throwing_controller(const std::string& dir, double throw_at) {
  std::ifstream in(kSource + "/robots/raigor_ur5e/manifest.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string manifest = text.str();
  const std::string urdf = "urdf: raigor_ur5e.urdf";
  manifest.replace(manifest.find(urdf), urdf.size(),
                   "urdf: " + kSource + "/robots/raigor_ur5e/raigor_ur5e.urdf");
  manifest =
      "plugin_paths: [" + std::string(EMMA_TEST_PLUGIN_DIR) + "]\n" + manifest +
      "\n  - name: throwing\n    plugin: throwing_controller\n    kind: controller\n    params: {inner: f3b, "
      "throw_at_s: " +
      std::to_string(throw_at) + "}\n";
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/manifest.yaml";
  std::ofstream(file) << manifest;
  return file;
}

TEST(Faults, AnExceptionOutOfAControllersTickIsCaughtAndTheRobotBroughtToRest) {
  const std::string dir = (std::filesystem::temp_directory_path() / "emma_faults_throwing").string();
  Scenario scenario = load_scenario(kSource + "/scenarios/ablation_glass_holding.yaml");
  scenario.robot_manifest = manifest_with_throwing_controller(dir, 5.0);
  const Swing s = swing(scenario);
  const Outcome o = run(s, {}, "throwing");
  EXPECT_EQ(o.run.status, Status::kInternalError);
  expect_stopped_at_rest(o.run, "controller_exception");
  EXPECT_NEAR(o.run.stop_time, 5.0, 1e-9);  // the tick it threw
  EXPECT_NE(o.run.stop_reason.find("'throwing' threw: throwing_controller: index 7"), std::string::npos)
      << o.run.stop_reason;
  std::filesystem::remove_all(dir);
}

}  // namespace faults_test
}  // namespace emma
