// tracked_plant's arm and sensors: the joint servos within the URDF limits, their lag after the dead time,
// the position limits; motion capture's latency, the sensors' noise and quantisation, the IMU twist; and
// non-finite input refused without a change.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "tracked_plant_sim.hpp"

namespace emma {
namespace {

using namespace tracked_plant_test;  // the suite's helpers

TEST(TrackedPlant, JointVelocitiesStayWithinTheUrdfLimitsAndAcceleration) {
  Sim s = load();
  const JointVector& limit = s.robot->model().velocity_limits();
  const double a_max = parameter(s, "joint_acceleration_limit"), dt = s.plant->time_step();
  JointVector q = JointVector::Zero(s.dof());
  s.reset({}, q);
  for (int i = 0; i < s.dof(); ++i) s.command.qdot[i] = i % 2 == 0 ? 10.0 : -10.0;  // beyond 3.14 rad/s
  JointVector previous = s.state.qdot;
  bool reached = true;
  for (int k = 0; k < 1000; ++k) {
    ASSERT_EQ(s.step(), Status::kOk);
    for (int i = 0; i < s.dof(); ++i) {
      ASSERT_LE(std::abs(s.state.qdot[i]), limit[i]) << "joint " << i;
      ASSERT_LE(std::abs(s.state.qdot[i] - previous[i]), a_max * dt * (1 + 1e-9)) << "joint " << i;
    }
    previous = s.state.qdot;
  }
  for (int i = 0; i < s.dof(); ++i) reached = reached && std::abs(s.state.qdot[i]) == limit[i];
  EXPECT_TRUE(reached);
}

// A command reaches the servos after the dead time (nothing moves before), then the lag answers it.
TEST(TrackedPlant, JointServoLagReaches63PercentAtItsTimeConstantAfterTheDeadTime) {
  Sim s = load({{"joint_acceleration_limit", "1000"}});
  const double tau = parameter(s, "joint_time_constant"), dt = s.plant->time_step();
  const int dead = static_cast<int>(std::lround(parameter(s, "joint_command_delay") / dt));
  ASSERT_GT(dead, 0) << "the manifest's plant has the arm's measured dead time";
  s.command.qdot.setConstant(0.5);
  for (int k = 0; k < dead; ++k) ASSERT_EQ(s.step(), Status::kOk);
  EXPECT_EQ(s.state.qdot.cwiseAbs().maxCoeff(), 0.0);
  const int at_tau = static_cast<int>(std::lround(tau / dt));
  for (int k = 0; k < at_tau; ++k) ASSERT_EQ(s.step(), Status::kOk);
  const double per_tick = 0.5 / tau * std::exp(-1.0) * dt;
  for (int i = 0; i < s.dof(); ++i) EXPECT_NEAR(s.state.qdot[i], (1 - std::exp(-1.0)) * 0.5, 2 * per_tick);
}

TEST(TrackedPlant, AJointStopsAtItsPositionLimit) {
  Sim s = load();
  const JointVector& upper = s.robot->model().upper_limits();
  JointVector q = JointVector::Zero(s.dof());
  q[0] = upper[0] - 0.05;
  s.reset({}, q);
  s.command.qdot[0] = 1.0;
  s.command.qdot[1] = 0.5;
  s.run(1.0);
  EXPECT_EQ(s.state.q[0], upper[0]);
  EXPECT_EQ(s.state.qdot[0], 0.0);
  EXPECT_GT(s.state.qdot[1], 0.49);  // the others move on
}

TEST(TrackedPlant, MotionCaptureReportsThePoseFromLatencyEarlier) {
  for (const char* latency : {"0.01", "0.037", "0.0"}) {
    Sim s = load(kNoNoise + Params{{"mocap_latency", latency}});
    const int delay = static_cast<int>(std::lround(std::stod(latency) / s.plant->time_step()));
    s.reset({1.0, 2.0, 0.3});
    std::vector<Eigen::Isometry3d> truth{s.state.world_T_chassis};
    s.command.v = 0.4;
    s.command.omega = -0.6;
    for (int k = 1; k <= 1500; ++k) {
      ASSERT_EQ(s.step(), Status::kOk);
      truth.push_back(s.state.world_T_chassis);
      const Eigen::Isometry3d& expected = truth[static_cast<std::size_t>(std::max(0, k - delay))];
      ASSERT_TRUE(same_bytes(s.measurement.world_T_chassis, expected))
          << "latency " << latency << ", step " << k;
      ASSERT_DOUBLE_EQ(s.measurement.t, s.state.t);  // the time it arrives
    }
  }
}

TEST(TrackedPlant, SensorNoiseHasTheConfiguredSpreadAndEncodersAreQuantised) {
  Sim s = load();
  const double sigma_p = parameter(s, "mocap_position_noise"), sigma_a = parameter(s, "mocap_angle_noise");
  const double quantum = parameter(s, "encoder_resolution");
  ASSERT_GT(sigma_p, 0.0);
  ASSERT_GT(quantum, 0.0);
  JointVector q(6);
  q << 0.1234567, -1.2, 1.5, -0.3, 1.57, 0.01;
  s.reset({}, q);  // standing still: the true pose is the initial one throughout
  const Eigen::Isometry3d truth = s.state.world_T_chassis;
  double sum_p = 0.0, sum_a = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    ASSERT_EQ(s.step(), Status::kOk);
    sum_p += (s.measurement.world_T_chassis.translation() - truth.translation()).squaredNorm();
    sum_a += std::pow(
        Eigen::AngleAxisd(s.measurement.world_T_chassis.linear() * truth.linear().transpose()).angle(), 2);
  }
  EXPECT_NEAR(std::sqrt(sum_p / (3 * n)), sigma_p, 0.03 * sigma_p);
  EXPECT_NEAR(std::sqrt(sum_a / (3 * n)), sigma_a, 0.03 * sigma_a);
  for (int i = 0; i < 6; ++i) {
    EXPECT_LE(std::abs(s.measurement.q[i] - s.state.q[i]), 0.5 * quantum + 1e-15);
    EXPECT_NEAR(std::remainder(s.measurement.q[i], quantum), 0.0, 1e-12);
  }
}

// The IMU/odometry twist: the true twist now (no motion-capture latency) with its configured spread; off, the
// measurement says it has none.
TEST(TrackedPlant, TheImuTwistIsTheTrueTwistWithItsNoise) {
  Sim s = load();
  const double sigma_v = parameter(s, "imu_linear_noise"), sigma_w = parameter(s, "imu_angular_noise");
  ASSERT_GT(sigma_v, 0.0);
  s.command.v = 0.3;
  s.command.omega = 0.2;
  s.run(2.0);
  double sum_v = 0.0, sum_w = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    ASSERT_EQ(s.step(), Status::kOk);
    ASSERT_TRUE(s.measurement.has_twist);
    const Twist e = s.measurement.chassis_twist - s.state.chassis_twist;
    sum_v += e.head<3>().squaredNorm();
    sum_w += e.tail<3>().squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(sum_v / (3 * n)), sigma_v, 0.03 * sigma_v);
  EXPECT_NEAR(std::sqrt(sum_w / (3 * n)), sigma_w, 0.03 * sigma_w);
  Sim off = load({{"imu_twist", "false"}});
  off.command.v = 0.3;
  off.run(0.5);
  EXPECT_FALSE(off.measurement.has_twist);
  EXPECT_EQ(off.measurement.chassis_twist.norm(), 0.0);
}

TEST(TrackedPlant, NonFiniteCommandsAreRejectedAndChangeNothing) {
  Sim s = load();
  s.command.v = 0.3;
  s.command.qdot.setConstant(0.2);
  s.run(0.5);
  const PlantState before = s.state;
  const PlantMeasurement seen = s.measurement;
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (int which = 0; which < 4; ++which) {
    PlantCommand bad = s.command;
    if (which == 0) bad.v = nan;
    if (which == 1) bad.omega = inf;
    if (which == 2) bad.qdot[3] = nan;
    if (which == 3) bad.qdot.resize(5);  // wrong size
    EXPECT_EQ(s.plant->step(bad, *s.ws), Status::kInvalidInput) << which;
    PlantState after;
    PlantMeasurement measured;
    s.plant->state(*s.ws, after);
    s.plant->measure(*s.ws, measured);
    EXPECT_EQ(after.t, before.t);
    EXPECT_TRUE(same_bytes(after.world_T_chassis, before.world_T_chassis));
    EXPECT_TRUE(same_bytes(after.q, before.q));
    EXPECT_TRUE(same_bytes(after.qdot, before.qdot));
    EXPECT_TRUE(same_bytes(measured.world_T_chassis, seen.world_T_chassis));
  }
  // And it carries on as if nothing had come.
  EXPECT_EQ(s.step(), Status::kOk);
  PlantState initial;
  initial.q = JointVector::Constant(6, nan);
  EXPECT_EQ(s.plant->reset(initial, *s.ws), Status::kInvalidInput);
}

}  // namespace
}  // namespace emma
