// tracked_plant on the ground: level on flat ground, pitch and height following a ramp, the cleat vibration
// (none standing still, bounded by its amplitudes when driving) and the twist as the poses' rate.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tracked_plant_sim.hpp"

namespace emma {
namespace {

using namespace tracked_plant_test;  // the suite's helpers

TEST(TrackedPlant, OnFlatGroundWithoutVibrationTheChassisStaysLevel) {
  Sim s = load(kNoVibration);
  s.command.v = 0.5;
  s.command.omega = 0.3;
  for (int k = 0; k < 3000; ++k) {
    ASSERT_EQ(s.step(), Status::kOk);
    const Eigen::Vector3d rpy = s.rpy();
    ASSERT_EQ(s.state.world_T_chassis.translation().z(), 0.0);
    ASSERT_EQ(rpy.x(), 0.0);
    ASSERT_EQ(rpy.y(), 0.0);
    ASSERT_EQ(s.state.chassis_twist[2], 0.0);
    ASSERT_NEAR(s.state.chassis_twist.segment<2>(3).norm(), 0.0, 1e-15);
  }
}

TEST(TrackedPlant, OnARampPitchAndHeightFollowTheTerrain) {
  const double angle = 0.15;  // rad, about 8.6 degrees
  const World world = ramp_world(angle);
  Sim s = load(kNoVibration, &world);
  const auto ground = [&](const Sim& sim) {
    const Eigen::Vector3d p = sim.state.world_T_chassis.translation();
    return world.terrain.height(p.x(), p.y());
  };
  // Facing up the ramp: nose up is negative pitch (R = Rz Ry Rx, +pitch lowers the x axis).
  s.reset({-2.0, 0.3, 0.0});
  EXPECT_NEAR(s.rpy().y(), -angle, 1e-9);
  EXPECT_NEAR(s.rpy().x(), 0.0, 1e-9);
  EXPECT_NEAR(s.state.world_T_chassis.translation().z(), ground(s), 1e-9);
  // Facing +y, across the slope: the left side (-x) is low, a negative roll.
  s.reset({0.0, 0.0, M_PI / 2});
  EXPECT_NEAR(s.rpy().x(), -angle, 1e-9);
  EXPECT_NEAR(s.rpy().y(), 0.0, 1e-9);
  // Any heading: the chassis z axis is the ramp's normal.
  s.reset({0.5, -0.5, 0.7});
  const Eigen::Vector3d normal = Eigen::Vector3d(-std::sin(angle), 0.0, std::cos(angle));
  EXPECT_NEAR((s.state.world_T_chassis.linear().col(2) - normal).norm(), 0.0, 1e-9);
  // Driving up it: z follows the ground, pitch the ramp angle, and the tracks' ground speed is along the
  // slope.
  s.reset({-3.0, 0.0, 0.0});
  s.command.v = 0.5;
  for (int k = 0; k < 5000; ++k) {
    ASSERT_EQ(s.step(), Status::kOk);
    ASSERT_NEAR(s.state.world_T_chassis.translation().z(), ground(s), 1e-9);
    ASSERT_NEAR(s.rpy().y(), -angle, 1e-3);
  }
  EXPECT_NEAR(s.state.chassis_twist.head<3>().norm(), (1 - parameter(s, "longitudinal_slip")) * 0.5, 1e-5);
  EXPECT_NEAR(s.state.chassis_twist[2] / s.state.chassis_twist[0], std::tan(angle), 1e-9);
}

TEST(TrackedPlant, StandingStillThereIsNoVibration) {
  Sim s = load();  // vibration and sensor noise as in the manifest
  ASSERT_GT(parameter(s, "vibration_z"), 0.0);
  const Eigen::Isometry3d start = s.state.world_T_chassis;
  s.run(1.0);
  EXPECT_TRUE(same_bytes(s.state.world_T_chassis, start));
  EXPECT_EQ(s.state.chassis_twist.norm(), 0.0);
  // Having driven and stopped, it settles as the tracks do.
  s.command.v = 0.5;
  s.run(2.0);
  s.command.v = 0.0;
  s.run(8.0);
  const Eigen::Vector3d rpy = s.rpy();
  EXPECT_LT(std::abs(s.state.world_T_chassis.translation().z()), 1e-9);
  EXPECT_LT(std::abs(rpy.x()), 1e-9);
  EXPECT_LT(std::abs(rpy.y()), 1e-9);
}

TEST(TrackedPlant, CleatVibrationIsBoundedByItsAmplitudesAndPresentWhenDriving) {
  Sim s = load();
  const double az = parameter(s, "vibration_z"), ar = parameter(s, "vibration_roll"),
               ap = parameter(s, "vibration_pitch");
  s.command.v = 0.5;
  s.command.omega = 0.2;
  double z = 0.0, roll = 0.0, pitch = 0.0, heave_or_roll = 0.0;
  for (int k = 0; k < 6000; ++k) {
    ASSERT_EQ(s.step(), Status::kOk);
    const Eigen::Vector3d rpy = s.rpy();
    const double zk = std::abs(s.state.world_T_chassis.translation().z());
    z = std::max(z, zk);
    roll = std::max(roll, std::abs(rpy.x()));
    pitch = std::max(pitch, std::abs(rpy.y()));
    heave_or_roll = std::max(heave_or_roll, std::max(zk / az, std::abs(rpy.x()) / ar));
  }
  EXPECT_LE(z, az);
  EXPECT_LE(roll, ar);
  EXPECT_LE(pitch, ap);
  // Each cleat's gain is at least 1 - vibration_randomness = 0.5: one track's bump shows in heave or roll.
  EXPECT_GT(heave_or_roll, 0.45);
  EXPECT_GT(pitch, 0.2 * ap);
}

TEST(TrackedPlant, TheTwistIsThePosesRateVibrationAndTerrainIncluded) {
  World world = ramp_world(0.1);
  // A bumpy heightmap on the ramp, so roll and pitch change too.
  for (int j = 0; j < world.terrain.ny; ++j)
    for (int i = 0; i < world.terrain.nx; ++i)
      world.terrain.heights[static_cast<std::size_t>(j) * world.terrain.nx + i] +=
          0.03 * std::sin(0.9 * i) * std::cos(0.7 * j);
  Sim s = load({}, &world);
  s.reset({-2.0, -1.0, 0.4});
  s.command.v = 0.6;
  s.command.omega = 0.3;
  const double dt = s.plant->time_step();
  double worst_linear = 0.0, worst_angular = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const Eigen::Isometry3d before = s.state.world_T_chassis;
    ASSERT_EQ(s.step(), Status::kOk);
    const Eigen::Vector3d p = before.translation() + dt * s.state.chassis_twist.head<3>();
    worst_linear = std::max(worst_linear, (p - s.state.world_T_chassis.translation()).norm());
    const Eigen::Vector3d w = dt * s.state.chassis_twist.tail<3>();
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * before.linear();
    worst_angular =
        std::max(worst_angular, Eigen::AngleAxisd(r.transpose() * s.state.world_T_chassis.linear()).angle());
  }
  EXPECT_LT(worst_linear, 1e-12);
  EXPECT_LT(worst_angular, 1e-10);
}

}  // namespace
}  // namespace emma
