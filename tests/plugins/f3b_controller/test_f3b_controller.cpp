// f3b on ideal kinematics (the chassis moves exactly as given, the joints integrate the command exactly):
// what the feedforward of Eq. (22)-(23) buys over feedback alone, the moving-reference feedforward, and the
// guards. The closed loop on the real plant is in tests/execution.
#include <gtest/gtest.h>

#include <cmath>

#include "emma/controller.hpp"
#include "emma/kernel/robot.hpp"
#include "sensor_faults.hpp"

namespace emma {
namespace {

constexpr double kDt = 1e-3;

struct Fixture {
  std::unique_ptr<Robot> robot =
      Robot::load(std::string(EMMA_SOURCE_DIR) + "/robots/raigor_ur5e/manifest.yaml");
  const RobotModel& model = robot->model();
  JointVector q0 = (JointVector(6) << 0.0, -1.2, 1.6, -0.4, 1.5708, 0.0).finished();
};

// The chassis pose at t of a chassis that turns at omega about its origin and drives forward at v.
Eigen::Isometry3d chassis_at(double t, double v, double omega) {
  const double yaw = omega * t;
  const double x = std::abs(omega) > 0 ? v / omega * std::sin(yaw) : v * t;
  const double y = std::abs(omega) > 0 ? v / omega * (1.0 - std::cos(yaw)) : 0.0;
  return to_isometry(Pose2{x, y, yaw});
}

Twist chassis_twist(double t, double v, double omega) {
  Twist w = Twist::Zero();
  w[0] = v * std::cos(omega * t);
  w[1] = v * std::sin(omega * t);
  w[5] = omega;
  return w;
}

// Closed loop on ideal kinematics for `seconds`; returns the largest EE position error from `reference` (the
// path's EE at t) after the first `skip` seconds.
double run_ideal(const Fixture& f, const Controller& c, const Path& path, double v, double omega,
                 double seconds, double skip = 0.0) {
  std::unique_ptr<Workspace> ws = c.make_workspace();
  EXPECT_EQ(c.reset(view(path), *ws), Status::kOk);
  JointVector q = path.front().q;
  ControllerInput in;
  ControllerOutput out;
  double worst = 0.0;
  for (int k = 0; k * kDt <= seconds; ++k) {
    in.t = k * kDt;
    in.world_T_chassis = chassis_at(in.t, v, omega);
    in.chassis_twist = chassis_twist(in.t, v, omega);
    in.q = q;
    in.qdot = JointVector::Zero(6);
    EXPECT_EQ(c.tick(in, out, *ws), Status::kOk) << "t = " << in.t;
    // The reference EE at t: the path interpolated linearly (its EE moves at constant velocity here).
    const double u = std::min(1.0, in.t / path.back().t);
    const Eigen::Vector3d ref =
        path.front().ee.translation() + u * (path.back().ee.translation() - path.front().ee.translation());
    const Eigen::Vector3d ee = f.model.ee_pose_world(in.world_T_chassis, q).translation();
    if (in.t >= skip) worst = std::max(worst, (ee - ref).norm());
    q += kDt * out.qdot_command;
  }
  return worst;
}

// The EE held at its t = 0 pose for `seconds` (the ablation's reference, Sec. V-C).
Path hold_path(const Fixture& f, double seconds) {
  Path p(2);
  for (int i = 0; i < 2; ++i) {
    p[i].t = i * seconds;
    p[i].q = f.q0;
    p[i].ee = f.model.ee_pose_world(Eigen::Isometry3d::Identity(), f.q0);
    p[i].flags = kWaypointFixed;
  }
  return p;
}

TEST(F3b, FeedforwardHoldsTheEeWhileTheChassisTurnsAndFeedbackAloneLags) {
  Fixture f;
  const auto* f3b = f.robot->find<Controller>("f3b");
  const auto* fb = f.robot->find<Controller>("fb");
  ASSERT_NE(f3b, nullptr);
  ASSERT_NE(fb, nullptr);
  EXPECT_EQ(f3b->channels(), kChannelArm);
  const Path path = hold_path(f, 4.0);
  // 0.2 rad/s, the ablation's peak yaw rate: the EE 0.87 m from the turning axis is pushed at ~0.17 m/s.
  const double with_ff = run_ideal(f, *f3b, path, 0.0, 0.2, 4.0);
  const double without = run_ideal(f, *fb, path, 0.0, 0.2, 4.0, 2.0);
  EXPECT_LT(with_ff, 2e-3);  // only the first ticks' filter transients of the derivative terms
  // Feedback alone settles at the lag v_ind / Kp: 0.17 / 3 ~ 6 cm.
  EXPECT_GT(without, 0.03);
  EXPECT_GT(without, 10.0 * with_ff);
}

// The arm commands of an F3B whose manifest parameters are overridden, over the same inputs (the chassis
// turning at 0.2 rad/s, the joints held at q0, so the feedback part is the same for every variant).
std::vector<JointVector> commands(const Fixture& f, const std::string& instance,
                                  const std::vector<std::pair<std::string, std::string>>& params) {
  RobotLoadOptions options;
  for (const auto& [key, value] : params)
    options.overrides.push_back({instance, RawParameter{key, value, key, {}}});
  const std::unique_ptr<Robot> robot =
      Robot::load(std::string(EMMA_SOURCE_DIR) + "/robots/raigor_ur5e/manifest.yaml", options);
  const auto* c = robot->find<Controller>(instance);
  const Path path = hold_path(f, 1.0);
  std::unique_ptr<Workspace> ws = c->make_workspace();
  EXPECT_EQ(c->reset(view(path), *ws), Status::kOk);
  std::vector<JointVector> out;
  ControllerInput in;
  ControllerOutput o;
  for (int k = 0; k < 500; ++k) {
    in.t = k * kDt;
    in.world_T_chassis = chassis_at(in.t, 0.0, 0.2);
    in.chassis_twist = chassis_twist(in.t, 0.0, 0.2);
    in.q = f.q0;
    in.qdot = JointVector::Zero(6);
    EXPECT_EQ(c->tick(in, o, *ws), Status::kOk);
    out.push_back(o.qdot_command);
  }
  return out;
}

// Eq. (26)'s two readings: the gain reading scales Eq. (23)'s compensation by N0 (-1 is the lead reading
// without its lead, 0 is feedback alone); the lead reading adds N0 times the compensation's derivative.
TEST(F3b, TheTwoReadingsOfEq26) {
  Fixture f;
  const auto lead0 = commands(f, "f3b", {{"n0_reading", "lead"}, {"n0", "0"}});
  const auto gain1 = commands(f, "f3b", {{"n0_reading", "gain"}, {"n0", "-1"}});
  const auto gain0 = commands(f, "f3b", {{"n0_reading", "gain"}, {"n0", "0"}});
  const auto gain3 = commands(f, "f3b", {{"n0_reading", "gain"}, {"n0", "-0.3"}});
  const auto fb = commands(f, "fb", {});
  const auto lead3 = commands(f, "f3b", {{"n0_reading", "lead"}, {"n0", "-0.3"}});
  for (std::size_t k = 0; k < lead0.size(); ++k) {
    EXPECT_EQ(gain1[k], lead0[k]) << k;
    EXPECT_EQ(gain0[k], fb[k]) << k;
    EXPECT_LT((gain3[k] - fb[k] - 0.3 * (lead0[k] - fb[k])).cwiseAbs().maxCoeff(), 1e-12) << k;
  }
  // A steady turn induces a constant compensation in the chassis frame: the lead acts on its changes only.
  EXPECT_LT((lead3.back() - lead0.back()).norm(), 1e-6 * (lead0.back() - fb.back()).norm());
}

// At the straight elbow (an elbow flip through full extension, as Algorithm 2 plans for obstacle-aware
// grasping) the Jacobian's smallest singular value is ~3e-3: a pseudo-inverse damped only by pinv_damping
// maps a 0.1 m/s chassis motion to tens of rad/s. The singularity damping keeps the feedforward's command
// small there.
TEST(F3b, FeedforwardStaysBoundedAtTheStraightElbow) {
  Fixture f;
  const auto* f3b = f.robot->find<Controller>("f3b");
  f.q0[2] = 0.02;  // elbow almost straight
  const Path path = hold_path(f, 1.0);
  std::unique_ptr<Workspace> ws = f3b->make_workspace();
  ASSERT_EQ(f3b->reset(view(path), *ws), Status::kOk);
  ControllerInput in;
  ControllerOutput out;
  double largest = 0.0;
  for (int k = 0; k < 20; ++k) {  // 20 ms: the chassis drives 2 mm along its x axis, the arm stays put
    in.t = k * kDt;
    in.world_T_chassis = chassis_at(in.t, 0.1, 0.0);
    in.chassis_twist = chassis_twist(in.t, 0.1, 0.0);
    in.q = f.q0;
    in.qdot = JointVector::Zero(6);
    f3b->tick(in, out, *ws);
    largest = std::max(largest, out.qdot_command.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(largest, 1.0) << "rad/s";
}

TEST(F3b, MovingReferenceIsFollowedNotCancelled) {
  Fixture f;
  const auto* f3b = f.robot->find<Controller>("f3b");
  // The chassis drives straight at 0.3 m/s and the EE travels with it, arm fixed: the reference's own
  // velocity is fed forward, so the arm must not counter-steer the base-induced motion.
  Path p(2);
  for (int i = 0; i < 2; ++i) {
    p[i].t = 5.0 * i;
    p[i].base = Pose2{1.5 * i, 0.0, 0.0};
    p[i].q = f.q0;
    p[i].ee = f.model.ee_pose_world(to_isometry(p[i].base), f.q0);
  }
  EXPECT_LT(run_ideal(f, *f3b, p, 0.3, 0.0, 4.0), 1e-3);
}

// A replan mid-run hands F3B a new reference (switch_reference): it keeps q_des, its PID state and its
// twist filter, so on the same reference the command is the one it would have given. reset() loses them.
TEST(F3b, SwitchingTheReferenceKeepsItsFeedbackState) {
  Fixture f;
  const auto* f3b = f.robot->find<Controller>("f3b");
  const Path path = hold_path(f, 4.0);
  JointVector next[3];  // the command after 1 s: 0 carrying on, 1 after switch_reference, 2 after reset
  for (int how = 0; how < 3; ++how) {
    std::unique_ptr<Workspace> ws = f3b->make_workspace();
    ASSERT_EQ(f3b->reset(view(path), *ws), Status::kOk);
    JointVector q = f.q0;
    q[1] += 0.02;  // an initial error, so the integral and the error rate are not zero
    ControllerInput in;
    ControllerOutput out;
    const Path replanned = path;  // the same reference in a new buffer, as a replan hands it over
    for (int k = 0; k <= 1000; ++k) {
      in.t = k * kDt;
      in.world_T_chassis = chassis_at(in.t, 0.0, 0.2);
      in.chassis_twist = chassis_twist(in.t, 0.0, 0.2);
      in.q = q;
      in.qdot = JointVector::Zero(6);
      if (k == 1000 && how > 0) {
        ASSERT_EQ(how == 1 ? f3b->switch_reference(view(replanned), *ws) : f3b->reset(view(replanned), *ws),
                  Status::kOk);
      }
      ASSERT_EQ(f3b->tick(in, out, *ws), Status::kOk);
      q += kDt * out.qdot_command;
    }
    next[how] = out.qdot_command;
  }
  EXPECT_LT((next[1] - next[0]).norm(), 1e-12);
  EXPECT_GT((next[2] - next[0]).norm(), 1e-3) << "reset starts over: the test would not see a lost state";
}

TEST(F3b, AReferenceOutOfReachFollowsThePlannedJoints) {
  // The reference EE 2 m beyond reach of the measured chassis (as a chassis behind its plan leaves an arm
  // planned at full extension): no IK solution, so q_des is the plan's q*_r, which moves, not a frozen one.
  Fixture f;
  const auto* f3b = f.robot->find<Controller>("f3b");
  Path path(2);
  for (int i = 0; i < 2; ++i) {
    path[i].t = 2.0 * i;
    path[i].q = f.q0;
    path[i].q[0] += 0.4 * i;
    path[i].ee = f.model.ee_pose_world(Eigen::Isometry3d::Identity(), path[i].q);
  }
  std::unique_ptr<Workspace> ws = f3b->make_workspace();
  ASSERT_EQ(f3b->reset(view(path), *ws), Status::kOk);
  ControllerInput in;
  ControllerOutput out;
  in.world_T_chassis = Eigen::Isometry3d(Eigen::Translation3d(-2.0, 0.0, 0.0));
  in.chassis_twist = Twist::Zero();
  in.qdot = JointVector::Zero(6);
  in.q = f.q0;
  for (int k = 0; k * kDt <= 1.0; ++k) {
    in.t = k * kDt;
    EXPECT_EQ(f3b->tick(in, out, *ws), Status::kNotConverged) << "t = " << in.t;
    in.q += kDt * out.qdot_command;
  }
  EXPECT_NEAR(in.q[0], f.q0[0] + 0.2, 0.03);  // half-way along the plan's 0.4 rad, lagging as PID lags
}

TEST(F3b, NanInAnySensorStopsTheArmThisTick) {
  Fixture f;
  const auto* f3b = f.robot->find<Controller>("f3b");
  const Path path = hold_path(f, 2.0);
  std::unique_ptr<Workspace> ws = f3b->make_workspace();
  ASSERT_EQ(f3b->reset(view(path), *ws), Status::kOk);
  ControllerInput in;
  ControllerOutput out;
  in.q = f.q0;
  in.qdot = JointVector::Zero(6);
  in.q[1] += 0.05;  // an error, so the healthy command is not zero
  ASSERT_EQ(f3b->tick(in, out, *ws), Status::kOk);
  ASSERT_GT(out.qdot_command.norm(), 0.1);
  for (int which = 0; which < test_support::kSensorFaults; ++which) {
    EXPECT_EQ(f3b->tick(test_support::with_sensor_fault(in, which), out, *ws), Status::kDiverged) << which;
    EXPECT_EQ(out.qdot_command.size(), 6);
    EXPECT_EQ(out.qdot_command.norm(), 0.0) << which;
  }
}

TEST(F3b, RunawayErrorTripsTheGuardAndCommandsRespectSpeedLimits) {
  Fixture f;
  const auto* f3b = f.robot->find<Controller>("f3b");
  const Path path = hold_path(f, 2.0);
  std::unique_ptr<Workspace> ws = f3b->make_workspace();
  ASSERT_EQ(f3b->reset(view(path), *ws), Status::kOk);
  ControllerInput in;
  ControllerOutput out;
  in.qdot = JointVector::Zero(6);
  in.q = f.q0;
  in.q[0] += 0.45;            // within the 0.5 rad guard, and a command beyond the limits at any large gain
  in.chassis_twist[5] = 5.0;  // a wild yaw rate: the feedforward alone asks for > pi rad/s
  ASSERT_EQ(f3b->tick(in, out, *ws), Status::kOk);
  for (int j = 0; j < 6; ++j)
    EXPECT_LE(std::abs(out.qdot_command[j]), f.model.velocity_limits()[j] + 1e-12) << j;
  in.q[0] = f.q0[0] + 0.6;
  in.t = 0.001;
  EXPECT_EQ(f3b->tick(in, out, *ws), Status::kDiverged);
  EXPECT_EQ(out.qdot_command.norm(), 0.0);
}

}  // namespace
}  // namespace emma
