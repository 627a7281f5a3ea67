// tracked_plant: the manifests carry it, the chassis's lagged, acceleration-limited response and ICR slip,
// determinism, an allocation-free step and the refusal of inconsistent geometry. The terrain contact, the
// cleat vibration and the twist: test_tracked_plant_ground.cpp; the arm servos, the sensors and the input
// checks: test_tracked_plant_arm_sensors.cpp. The plant is loaded as tracked_plant_sim.hpp says; one test
// loads the full manifests.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "emma/testing/allocation_counter.hpp"
#include "tracked_plant_sim.hpp"


namespace emma {
namespace {

using namespace tracked_plant_test;  // the suite's helpers

TEST(TrackedPlant, TheManifestsCarryThePlantAt1kHz) {
  for (const std::string& file : {kManifest, kUr10eManifest}) {
    const Manifest m = load_manifest(file);
    const PluginEntry* entry = plant_entry(m);
    ASSERT_NE(entry, nullptr) << file;
    EXPECT_EQ(entry->plugin, "tracked_plant");
    EXPECT_EQ(entry->kind, PluginKind::kPlant);
  }
  const Sim s = load();
  ASSERT_NE(s.plant, nullptr);
  EXPECT_DOUBLE_EQ(s.plant->time_step(), 1e-3);
  EXPECT_EQ(s.state.q.size(), 6);
}

TEST(TrackedPlant, TheFullRobotManifestsLoadIt) {
  for (const std::string& file : {kManifest, kUr10eManifest}) {
    const std::unique_ptr<Robot> robot = Robot::load(file);
    const Plant* plant = robot->find<Plant>("plant");
    ASSERT_NE(plant, nullptr) << file;
    EXPECT_DOUBLE_EQ(plant->time_step(), 1e-3);
  }
}

TEST(TrackedPlant, ForwardSpeedReaches63PercentAtItsTimeConstant) {
  Sim s = load(kNoSlip + kNoVibration);
  const double tau = parameter(s, "velocity_time_constant"), dt = s.plant->time_step();
  s.command.v = 0.1;  // small enough that the acceleration limit stays out of the way: 0.1 / tau < limit
  ASSERT_LT(s.command.v / tau, parameter(s, "linear_acceleration_limit"));
  const int at_tau = static_cast<int>(std::lround(tau / dt));
  const double per_tick = s.command.v / tau * std::exp(-1.0) * dt;  // the response's slope at tau
  for (int k = 0; k < at_tau; ++k) ASSERT_EQ(s.step(), Status::kOk);
  EXPECT_NEAR(s.body_velocity().x(), (1.0 - std::exp(-1.0)) * s.command.v, 2 * per_tick);
  s.run(10 * tau);
  EXPECT_NEAR(s.body_velocity().x(), s.command.v, 1e-5);
}

TEST(TrackedPlant, YawRateReaches63PercentAtItsTimeConstant) {
  Sim s = load(kNoSlip + kNoVibration);
  const double tau = parameter(s, "yaw_rate_time_constant"), dt = s.plant->time_step();
  s.command.omega = 0.2;
  ASSERT_LT(s.command.omega / tau, parameter(s, "angular_acceleration_limit"));
  const int at_tau = static_cast<int>(std::lround(tau / dt));
  for (int k = 0; k < at_tau; ++k) ASSERT_EQ(s.step(), Status::kOk);
  const double per_tick = s.command.omega / tau * std::exp(-1.0) * dt;
  EXPECT_NEAR(s.state.chassis_twist[5], (1.0 - std::exp(-1.0)) * s.command.omega, 2 * per_tick);
}

TEST(TrackedPlant, AStepCommandNeverExceedsTheAccelerationLimits) {
  Sim s = load(kNoSlip + kNoVibration);
  const double dt = s.plant->time_step();
  const double a_max = parameter(s, "linear_acceleration_limit");
  const double alpha_max = parameter(s, "angular_acceleration_limit");
  // Straight: a 2 m/s step would start at 8 m/s^2 through the 0.25 s lag alone.
  s.command.v = 2.0;
  double previous = 0.0, largest = 0.0;
  for (int k = 0; k < 5000; ++k) {
    ASSERT_EQ(s.step(), Status::kOk);
    const double v = s.body_velocity().x();
    largest = std::max(largest, std::abs(v - previous) / dt);
    previous = v;
  }
  EXPECT_LE(largest, a_max * (1 + 1e-9));
  EXPECT_GE(largest, a_max * (1 - 1e-9));  // the limit, not the lag, shaped the start
  EXPECT_NEAR(previous, 2.0, 1e-3);
  // Turning on the spot: a 3 rad/s step.
  s.reset({});
  s.command.v = 0.0;
  s.command.omega = 3.0;
  previous = largest = 0.0;
  for (int k = 0; k < 3000; ++k) {
    ASSERT_EQ(s.step(), Status::kOk);
    const double w = s.state.chassis_twist[5];
    largest = std::max(largest, std::abs(w - previous) / dt);
    previous = w;
  }
  EXPECT_LE(largest, alpha_max * (1 + 1e-9));
  EXPECT_GE(largest, alpha_max * (1 - 1e-9));
}

TEST(TrackedPlant, WithoutSlipAConstantCommandDrivesTheAnalyticCircle) {
  Sim s = load(kNoSlip + kNoVibration);
  s.command.v = 0.4;
  s.command.omega = 0.5;
  const double radius = s.command.v / s.command.omega;
  s.run(8.0);  // the lags settle (e^-32, e^-27)
  const Eigen::Vector2d start = s.state.world_T_chassis.translation().head<2>();
  const double yaw0 = std::atan2(s.state.world_T_chassis(1, 0), s.state.world_T_chassis(0, 0));
  const Eigen::Vector2d centre = start + radius * Eigen::Vector2d(-std::sin(yaw0), std::cos(yaw0));
  const double t0 = s.state.t;
  double worst_radius = 0.0, worst_angle = 0.0;
  for (int k = 0; k < 12000; ++k) {  // 12 s: almost a full turn
    ASSERT_EQ(s.step(), Status::kOk);
    const Eigen::Vector2d p = s.state.world_T_chassis.translation().head<2>();
    worst_radius = std::max(worst_radius, std::abs((p - centre).norm() - radius));
    // Heading stays tangent: the position angle about the centre advances with the yaw.
    const double yaw = s.rpy().z();
    const Eigen::Vector2d expected = centre + radius * Eigen::Vector2d(std::sin(yaw), -std::cos(yaw));
    worst_angle = std::max(worst_angle, (p - expected).norm());
    EXPECT_NEAR(wrap_angle(yaw - yaw0 - s.command.omega * (s.state.t - t0)), 0.0, 1e-7);
  }
  EXPECT_LT(worst_radius, 1e-7);
  EXPECT_LT(worst_angle, 1e-7);
}

TEST(TrackedPlant, WithSlipItTurnsLessGoesLessFarAndSkidsSideways) {
  Sim ideal = load(kNoSlip + kNoVibration);
  Sim slip = load(kNoVibration);  // the manifest's slip
  const double s_ratio = parameter(slip, "longitudinal_slip");
  const double y_left = parameter(slip, "y_icr_left"), y_right = parameter(slip, "y_icr_right");
  const double x_icr = parameter(slip, "x_icr");
  ASSERT_GT(s_ratio, 0.0);
  ASSERT_GT(y_left + y_right, 2.0);
  double ideal_length = 0.0, slip_length = 0.0;
  for (Sim* s : {&ideal, &slip}) {
    s->command.v = 0.4;
    s->command.omega = 0.5;
    double& length = s == &ideal ? ideal_length : slip_length;
    for (int k = 0; k < 5000; ++k) {
      const Eigen::Vector3d before = s->state.world_T_chassis.translation();
      ASSERT_EQ(s->step(), Status::kOk);
      length += (s->state.world_T_chassis.translation() - before).norm();
    }
  }
  EXPECT_LT(slip.rpy().z(), ideal.rpy().z());  // yaw, both < pi after 5 s at <= 0.5 rad/s
  EXPECT_LT(slip_length, ideal_length);
  // Steady state of the ICR model: omega = (1 - s) omega_cmd B / (y_l - y_r), vx = (1 - s) v for equal
  // ICRs, vy = -x_icr omega.
  const double omega = (1 - s_ratio) * 0.5 * 2.0 / (y_left + y_right);
  EXPECT_NEAR(slip.state.chassis_twist[5], omega, 1e-6);
  // The twist is the last step's chord over dt: it points along the heading halfway through that step.
  const double mid_yaw = slip.rpy().z() - 0.5 * omega * slip.plant->time_step();
  const Eigen::Vector2d body =
      Eigen::Rotation2Dd(-mid_yaw).toRotationMatrix() * slip.state.chassis_twist.head<2>();
  EXPECT_NEAR(body.x(), (1 - s_ratio) * 0.4, 1e-6);
  EXPECT_NEAR(body.y(), -x_icr * omega, 1e-6);
}

// Runs a fixed command sequence and returns every state and measurement pose and joint reading.
std::vector<double> trajectory(Sim& s) {
  std::vector<double> out;
  for (int k = 0; k < 3000; ++k) {
    s.command.v = 0.5 * std::sin(0.002 * k);
    s.command.omega = 0.4 * std::cos(0.003 * k);
    s.command.qdot.setConstant(0.3 * std::sin(0.004 * k));
    EXPECT_EQ(s.step(), Status::kOk);
    for (const Eigen::Isometry3d* t : {&s.state.world_T_chassis, &s.measurement.world_T_chassis})
      out.insert(out.end(), t->matrix().data(), t->matrix().data() + 16);
    out.insert(out.end(), s.state.chassis_twist.data(), s.state.chassis_twist.data() + 6);
    out.insert(out.end(), s.measurement.q.data(), s.measurement.q.data() + 6);
  }
  return out;
}

TEST(TrackedPlant, TheSameSeedGivesTheSameBytesAnotherSeedOtherNoise) {
  Sim a = load({}, nullptr, 7), b = load({}, nullptr, 7), c = load({}, nullptr, 8);
  const std::vector<double> ta = trajectory(a), tb = trajectory(b), tc = trajectory(c);
  EXPECT_TRUE(same_bytes(ta, tb));
  EXPECT_FALSE(same_bytes(ta, tc));
  // reset() re-seeds: the run repeats on the same workspace.
  a.reset({});
  EXPECT_TRUE(same_bytes(trajectory(a), ta));
  // Two workspaces of one instance do not disturb each other.
  auto ws = a.plant->make_workspace(7);
  a.reset({});
  PlantCommand idle;
  idle.qdot = JointVector::Zero(6);
  for (int k = 0; k < 100; ++k) ASSERT_EQ(a.plant->step(idle, *ws), Status::kOk);
  EXPECT_TRUE(same_bytes(trajectory(a), ta));
}

TEST(TrackedPlant, StepAllocatesNothing) {
  EMMA_REQUIRE_ALLOCATION_COUNTING();
  World world = ramp_world(0.1);
  Sim s = load({{"mocap_latency", "0.05"}, {"encoder_noise", "1e-5"}, {"encoder_velocity_noise", "1e-3"}},
               &world);
  s.command.v = 0.5;
  s.command.omega = 0.3;
  s.command.qdot.setConstant(0.2);
  PlantState state;
  PlantMeasurement measurement;
  state.q = measurement.q = JointVector::Zero(6);
  // The counter sees the plugin's allocations (make_workspace may allocate).
  ASSERT_GE(emma::testing::allocations_during([&] { s.plant->make_workspace(2); }), 1);
  EXPECT_EQ(emma::testing::allocations_during([&] {
              for (int k = 0; k < 2000; ++k) {
                if (s.plant->step(s.command, *s.ws) != Status::kOk) break;
                s.plant->state(*s.ws, state);
                s.plant->measure(*s.ws, measurement);
              }
            }),
            0);
  EXPECT_GT(state.t, 1.99);
}

TEST(TrackedPlant, InconsistentTrackGeometryIsRefusedAtLoad) {
  EXPECT_ANY_THROW(load({{"track_width", "0.9"}}));
  EXPECT_ANY_THROW(load({{"velocity_time_constant", "-1"}}));
}

}  // namespace
}  // namespace emma
