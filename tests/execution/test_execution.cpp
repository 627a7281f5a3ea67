// The closed loop on the real plugins (tracked_plant, base_mpc, f3b): the paper's ablation ordering
// (Sec. V-C, Table IV), the feedforward against a step in base velocity, the sensor-fault stop, and planned
// scenarios executed within their success criteria.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "planned_run.hpp"

namespace emma {
namespace {

using testing_loop::kScenarios;
using testing_loop::plan_and_run;
using testing_loop::PlannedRun;

// One variant of a scenario's execution section, run and measured as `emma run` does.
struct Outcome {
  RunResult run;
  RunMetrics metrics;
};

Outcome run_variant(const Scenario& scenario, const Path& reference, const ExecutionSettings& settings,
                    const ExecutionVariant& variant) {
  Scenario s = scenario;
  for (const RawParameter& p : variant.overrides)
    s.robot_options.overrides.emplace_back(variant.arm_controller, p);
  const std::unique_ptr<Robot> robot = load_robot(s);
  Outcome o;
  o.run = run_closed_loop(*robot, reference, settings, variant.arm_controller, scenario.seed);
  const CollisionValidator validator(robot->model(), *robot->world(), robot->manifest().clearances);
  o.metrics = compute_metrics(o.run, settings, &validator);
  return o;
}

TEST(Execution, AblationOrderingAsInThePaper) {
  const Scenario scenario = load_scenario(kScenarios + "ablation_glass_holding.yaml");
  ASSERT_TRUE(scenario.execution);
  const ExecutionSettings& settings = *scenario.execution;
  ASSERT_GE(settings.variants.size(), 4u);
  const std::unique_ptr<Robot> robot = load_robot(scenario);
  const Path reference = swing_reference_path(*robot, settings.swing_reference);
  std::map<std::string, RunMetrics> m;
  for (const ExecutionVariant& v : settings.variants) {
    const Outcome o = run_variant(scenario, reference, settings, v);
    EXPECT_EQ(o.run.status, Status::kOk) << v.name << ": " << o.run.stop_reason;
    EXPECT_TRUE(o.metrics.collision_free) << v.name;
    m[v.name] = o.metrics;
  }
  // Table IV: p_max of F3B-P3 < F3B-P1 < FB-P3 < FB-P1, F3B-P3 at least 2x below FB-P3.
  EXPECT_LT(m["F3B-P3"].p_max, m["F3B-P1"].p_max);
  EXPECT_LT(m["F3B-P1"].p_max, m["FB-P3"].p_max);
  EXPECT_LT(m["FB-P3"].p_max, m["FB-P1"].p_max);
  EXPECT_LT(2.0 * m["F3B-P3"].p_max, m["FB-P3"].p_max);
  // The glass is held within the scenario's 2 cm and 0.05 rad by the default F3B, whose Eq. (26) lead is
  // this platform's delay; Table I's N0 = -0.3 s leads by six times that and holds it worse (docs/eq26.md).
  EXPECT_TRUE(m["F3B-P3"].success);
  for (const std::string& f : m["F3B-P3"].failures) ADD_FAILURE() << f;
  EXPECT_LT(m["F3B-P3"].p_max, m["F3B-P3-N0-0.3"].p_max);
}

// A reference with the EE held in the world while the chassis stands for 1 s, then drives straight at
// 0.1 m/s (a step in base velocity through the plant's lag).
Path step_reference(const Robot& robot, const JointVector& q0) {
  std::vector<double> times;
  for (int k = 0; k <= 300; ++k) times.push_back(0.01 * k);
  return held_ee_path(
      robot, std::vector<double>(q0.data(), q0.data() + q0.size()), times,
      [](double t) {
        return Pose2{0.1 * std::max(0.0, t - 1.0), 0.0, 0.0};
      },
      "step reference");
}

TEST(Execution, FeedforwardRejectsABaseVelocityStepFasterThanFeedback) {
  const Scenario scenario = load_scenario(kScenarios + "ablation_glass_holding.yaml");
  const std::unique_ptr<Robot> robot = load_robot(scenario);
  ExecutionSettings settings = *scenario.execution;
  settings.settle = 0.0;
  const JointVector q0 = (JointVector(6) << 0.0, -1.2, 1.6, -0.4, 1.5708, 0.0).finished();
  const Path reference = step_reference(*robot, q0);
  std::map<std::string, std::vector<double>> error;  // |EE - reference| per tick
  for (const char* arm : {"f3b", "fb"}) {
    const RunResult run = run_closed_loop(*robot, reference, settings, arm, scenario.seed);
    ASSERT_EQ(run.status, Status::kOk) << run.stop_reason;
    for (const RunSample& s : run.samples)
      error[arm].push_back((s.ee.translation() - s.ee_reference.translation()).norm());
  }
  const auto peak_after = [&](const char* arm, double from) {
    double peak = 0.0;
    for (std::size_t k = static_cast<std::size_t>(from * 1000); k < error[arm].size(); ++k)
      peak = std::max(peak, error[arm][k]);
    return peak;
  };
  // After the step (t = 1 s) the chassis accelerates; feedback alone settles at v / Kp ~ 3 cm of lag.
  EXPECT_LT(peak_after("f3b", 1.0), 0.5 * peak_after("fb", 1.0));
  // Decay: from 1 s after the step the feedforward has the error under 1 cm (11 mm peak, 7 mm after 1 s, the
  // rest from the Eq. 26 lead); feedback alone stays at its 34 mm lag.
  EXPECT_LT(peak_after("f3b", 2.0), 0.01);
  EXPECT_GT(peak_after("fb", 2.0), 3.0 * peak_after("f3b", 2.0));
}

TEST(Execution, SensorNanStopsTheArmWithinOneTickAndKeepsTheLog) {
  const Scenario scenario = load_scenario(kScenarios + "ablation_glass_holding.yaml");
  const std::unique_ptr<Robot> robot = load_robot(scenario);
  ExecutionSettings settings = *scenario.execution;
  const Path reference = swing_reference_path(*robot, settings.swing_reference);
  for (const InjectedFault::Signal signal :
       {InjectedFault::Signal::kBasePose, InjectedFault::Signal::kJoints}) {
    InjectedFault fault;
    fault.signal = signal;
    fault.at = 2.0;
    settings.faults = {fault};
    const RunResult run = run_closed_loop(*robot, reference, settings, "f3b", scenario.seed);
    EXPECT_EQ(run.status, Status::kDiverged);
    EXPECT_NEAR(run.stop_time, 2.0, 1.5e-3);  // the first tick that sees the fault
    ASSERT_FALSE(run.samples.empty());
    EXPECT_NEAR(run.samples.back().t, run.stop_time, 1e-12);  // logged up to and including that tick
    EXPECT_EQ(run.samples.back().qdot_command.norm(), 0.0);
    EXPECT_EQ(run.samples.back().v_command, 0.0);
    EXPECT_NE(
        run.stop_reason.find(signal == InjectedFault::Signal::kBasePose ? "base pose" : "joint encoder"),
        std::string::npos)
        << run.stop_reason;
    for (const RunSample& s : run.samples) ASSERT_TRUE(s.ee.matrix().allFinite());
  }
}

// The payload scenario (paper Sec. IV-D) planned and executed over its rugged terrain: collision-free under
// FCL at the executed SE(3) poses, the EE within a few cm of its reference throughout, and repeatable.
TEST(Execution, PayloadTransportRunsCollisionFreeAndRepeats) {
  const PlannedRun r = plan_and_run("payload_transport.yaml");
  ASSERT_TRUE(r.plan.feasible);
  ASSERT_EQ(r.run.status, Status::kOk) << r.run.stop_reason;
  EXPECT_NEAR(r.run.samples.back().t, r.plan.path.back().t + r.settings.settle, 1e-3);  // to the last tick
  const RunMetrics& m = r.metrics;
  EXPECT_TRUE(m.collision_free) << m.first_collision;
  EXPECT_LT(m.position_error_max, 0.1);
  EXPECT_LT(m.position_error_mean, 0.03);
  EXPECT_TRUE(m.success);
  for (const std::string& f : m.failures) ADD_FAILURE() << f;
  // Same seed, same run, to the bit.
  const RunResult again =
      run_closed_loop(*r.robot, r.plan.path, r.settings, r.settings.arm_controller, r.scenario.seed);
  ASSERT_EQ(again.samples.size(), r.run.samples.size());
  for (std::size_t k = 0; k < r.run.samples.size(); ++k)
    ASSERT_TRUE(again.samples[k].ee.matrix() == r.run.samples[k].ee.matrix()) << k;
}

// Paper Sec. IV-A closed loop: F3B carries the arm through the planned elbow flip at full extension (where
// its pseudo-inverse needs the singularity damping) and holds the grasp window within the scenario's 2 cm.
TEST(Execution, ObstacleAwareGraspingFlipsTheElbowAndHoldsTheGrasp) {
  const PlannedRun r = plan_and_run("obstacle_aware_grasping.yaml");
  ASSERT_TRUE(r.plan.feasible);
  ASSERT_EQ(r.run.status, Status::kOk) << r.run.stop_reason;
  EXPECT_LT(r.run.samples.back().q[2], 0.0) << "the arm ends elbow-up";
  const RunMetrics& m = r.metrics;
  EXPECT_TRUE(m.collision_free) << m.first_collision;
  EXPECT_GE(m.fixed_position_error_max, 0.0) << "the run passes the grasp window";
  EXPECT_LT(m.fixed_position_error_max, r.settings.position_tolerance);
  EXPECT_TRUE(m.success);
  for (const std::string& f : m.failures) ADD_FAILURE() << f;
}

}  // namespace
}  // namespace emma
