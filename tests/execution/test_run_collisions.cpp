// The collision verdict of an executed run holds at every control tick, not only at the 20 Hz checks: a run
// whose EE grazes a post between two checked ticks is reported as a collision, at the tick of contact.
#include <gtest/gtest.h>

#include <cmath>

#include "emma/kernel/metrics.hpp"
#include "emma/kernel/scenario.hpp"

namespace emma {
namespace run_collisions_test {

const std::string kSource = EMMA_SOURCE_DIR;

struct Sweep {
  std::unique_ptr<Robot> robot;
  RunResult run;
  // Where the EE passes at tick 25, halfway between the ticks a 20 Hz check sees, and the way out from the
  // chassis there (horizontal).
  Eigen::Vector3d ee_halfway, outward;
};

// 101 ticks at 1 kHz with the chassis at the origin and the shoulder pan sweeping -0.25 .. 0.25 rad: the EE
// (about 0.6 m out) moves 0.3 m over the 100 ms, 0.15 m between the ticks a 20 Hz check sees.
Sweep sweep() {
  Sweep s;
  s.robot = load_robot(load_scenario(kSource + "/tests/data/good/run_sensor_fault.yaml"));
  const RobotModel& model = s.robot->model();
  JointVector q = (JointVector(6) << 0.0, -1.2, 1.6, -0.4, 1.5708, 0.0).finished();
  for (int k = 0; k <= 100; ++k) {
    q[0] = -0.25 + 0.005 * k;
    RunSample& x = s.run.samples.emplace_back();
    x.t = 0.001 * k;
    x.q = q;
    x.chassis = Eigen::Isometry3d::Identity();
    x.ee = model.ee_pose_world(x.chassis, q);
    x.ee_reference = x.ee;
    x.qdot_command = JointVector::Zero(6);
  }
  s.ee_halfway = s.run.samples[25].ee.translation();
  s.outward = Eigen::Vector3d(s.ee_halfway.x(), s.ee_halfway.y(), 0.0).normalized();
  return s;
}

// A thin post (2 cm square, 2 m tall) standing at p.
World post_at(const Eigen::Vector3d& p) {
  World world;
  world.bounds.min = Eigen::Vector3d(-2.0, -2.0, -0.1);
  world.bounds.max = Eigen::Vector3d(2.0, 2.0, 2.0);
  WorldShape post;
  post.name = "post";
  post.size = Eigen::Vector3d(0.02, 0.02, 2.0);
  post.pose.translation() = Eigen::Vector3d(p.x(), p.y(), 1.0);
  world.shapes.push_back(post);
  return world;
}

TEST(RunCollisions, AGrazeBetweenTwoCheckedTicksIsACollision) {
  const Sweep s = sweep();
  const World world = post_at(s.ee_halfway);
  const CollisionValidator validator(s.robot->model(), world, s.robot->manifest().clearances);
  ExecutionSettings settings;
  settings.collision_check_rate = 20.0;  // checks at 0, 50 and 100 ms
  std::vector<Eigen::Isometry3d> chassis;
  std::vector<JointVector> q;
  for (const int k : {0, 50, 100}) {
    chassis.push_back(s.run.samples[k].chassis);
    q.push_back(s.run.samples[k].q);
  }
  ASSERT_TRUE(validator.validate_states(chassis, q).collision_free)
      << "the checked ticks themselves touch nothing: move the post";
  const RunMetrics m = compute_metrics(s.run, settings, &validator);
  EXPECT_FALSE(m.collision_free);
  EXPECT_GT(m.first_collision_t, 0.0);
  EXPECT_LT(m.first_collision_t, 0.025 + 1e-9);  // the contact starts before the post's tick
  EXPECT_NE(m.first_collision.find("post"), std::string::npos) << m.first_collision;
  EXPECT_EQ(m.min_clearance[static_cast<int>(BodyPart::kEndEffector)], 0.0);
  EXPECT_FALSE(m.success);
}

// The EE's clearance at the tick-25 pose with the post `offset` beyond the EE along `outward`.
double ee_clearance(const Sweep& s, double offset) {
  const World world = post_at(s.ee_halfway + offset * s.outward);
  const CollisionValidator validator(s.robot->model(), world, s.robot->manifest().clearances);
  const RunSample& x = s.run.samples[25];
  return validator.check(x.chassis, x.q).part_clearance[static_cast<int>(BodyPart::kEndEffector)];
}

// A robot that stands still cannot come nearer anything between two checks: only the checked ticks cost FCL,
// even with the post just beyond the EE's Table I clearance, where any motion bound above zero would send
// the ticks between to FCL.
TEST(RunCollisions, ARobotStandingStillIsCheckedOnlyAtTheSampledTicks) {
  Sweep s = sweep();
  for (RunSample& x : s.run.samples) x.q = s.run.samples[25].q;
  // The gripper points along `outward`: its clearance grows as the post moves out. Put it 1 cm beyond.
  const double required = s.robot->manifest().clearances.end_effector, far = 0.3;
  const double offset = far + required + 0.01 - ee_clearance(s, far);
  const double clearance = ee_clearance(s, offset);
  ASSERT_GT(clearance, required) << "the post must stand outside the EE's clearance";
  ASSERT_LT(clearance, required + 0.02) << "the post must stand near the EE";
  const World world = post_at(s.ee_halfway + offset * s.outward);
  const CollisionValidator validator(s.robot->model(), world, s.robot->manifest().clearances);
  ExecutionSettings settings;
  settings.collision_check_rate = 20.0;
  const RunMetrics m = compute_metrics(s.run, settings, &validator);
  EXPECT_TRUE(m.collision_free);
  EXPECT_TRUE(m.clearances_respected);
  EXPECT_NEAR(m.min_clearance[static_cast<int>(BodyPart::kEndEffector)], clearance, 1e-9);
  EXPECT_EQ(m.collision_states_checked, 2 * 3);  // ticks 0, 50 and 100, exactly and then bounded
}

// Near an obstacle the ticks between the checks are checked themselves: the minimum is every tick's. The
// post stands outside the EE's clearance at the checked ticks and inside it at tick 25, between them.
TEST(RunCollisions, TheMinimumClearanceIsEveryTicksMinimum) {
  const Sweep s = sweep();
  const World world = post_at(s.ee_halfway + 0.2 * s.outward);  // beside the EE's arc, outside
  const CollisionValidator validator(s.robot->model(), world, s.robot->manifest().clearances);
  const double required = s.robot->manifest().clearances.end_effector;
  for (const int k : {0, 50, 100})
    ASSERT_GT(validator.check(s.run.samples[k].chassis, s.run.samples[k].q)
                  .part_clearance[static_cast<int>(BodyPart::kEndEffector)],
              required)
        << "tick " << k;
  ExecutionSettings settings;
  settings.collision_check_rate = 20.0;
  const RunMetrics m = compute_metrics(s.run, settings, &validator);
  std::array<double, 3> every_tick;
  every_tick.fill(HUGE_VAL);
  for (const RunSample& x : s.run.samples) {
    const CollisionReport r = validator.check(x.chassis, x.q);
    for (int p = 0; p < 3; ++p) every_tick[p] = std::min(every_tick[p], r.part_clearance[p]);
  }
  for (int p = 0; p < 3; ++p) EXPECT_NEAR(m.min_clearance[p], every_tick[p], 1e-9) << p;
  EXPECT_LT(every_tick[static_cast<int>(BodyPart::kEndEffector)], required);
  EXPECT_FALSE(m.clearances_respected);
  EXPECT_TRUE(m.collision_free);
}

}  // namespace run_collisions_test
}  // namespace emma
