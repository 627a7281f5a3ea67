// base_mpc on a slipping or stalled hull: the online gain estimate removes steady slip offsets, survives a
// reference switch, is not taught a near-zero gain by a stall, and learns a hull that stays slow for good.
#include <gtest/gtest.h>

#include "base_mpc_loop.hpp"

namespace emma {
namespace {

using namespace base_mpc_test;  // the suite's helpers

// Track slip as the tracked plant's defaults give it: 3 % longitudinal slip, ICRs at 1.2 x the half gauge
// (the hull turns at 0.97 / 1.2 of its command). The online gain estimate removes the steady offsets.
TEST(BaseMpc, AdaptsToTrackSlip) {
  constexpr double kR = kCircleRadius, kV = kCircleSpeed;
  const Path circle = circle_path(60.0);
  const double amplitude = 0.2 * 10.0 / (2.0 * M_PI);
  auto yaw_at = [amplitude](double t) { return amplitude * std::sin(2.0 * M_PI * t / 10.0); };
  const Path swing = make_path(40.0, [&](double t) { return Pose2{0.0, 0.0, yaw_at(t)}; });
  double circle_cross[2] = {}, circle_along[2] = {}, circle_heading[2] = {}, swing_heading[2] = {};
  for (int adapting = 0; adapting < 2; ++adapting) {
    const std::vector<RawParameter> raw = {param("slip_adaptation_time", adapting ? "3.0" : "0")};
    {
      Loaded mpc(raw);
      ASSERT_EQ(mpc.controller().reset(view(circle), *mpc.workspace), Status::kOk);
      Chassis chassis;
      chassis.gain_v = 0.97;
      chassis.gain_omega = 0.97 / 1.2;
      const RunStats stats = run(mpc, chassis, 40.0, [&](double t, const Chassis& c) {
        if (t < 20.0) return;
        const double polar = std::atan2(c.pose.y - kR, c.pose.x);
        circle_cross[adapting] =
            std::max(circle_cross[adapting], std::abs(std::hypot(c.pose.x, c.pose.y - kR) - kR));
        circle_along[adapting] =
            std::max(circle_along[adapting], std::abs(wrap_angle(polar + M_PI / 2 - kV * t / kR)) * kR);
        circle_heading[adapting] =
            std::max(circle_heading[adapting], std::abs(wrap_angle(c.pose.yaw - (polar + M_PI / 2))));
      });
      EXPECT_EQ(stats.not_ok, 0);
    }
    {
      Loaded mpc(raw);
      ASSERT_EQ(mpc.controller().reset(view(swing), *mpc.workspace), Status::kOk);
      Chassis chassis;
      chassis.gain_v = 0.97;
      chassis.gain_omega = 0.97 / 1.2;
      run(mpc, chassis, 30.0, [&](double t, const Chassis& c) {
        if (t > 15.0)
          swing_heading[adapting] =
              std::max(swing_heading[adapting], std::abs(wrap_angle(c.pose.yaw - yaw_at(t))));
      });
    }
    std::printf(
        "[ base_mpc ] slipping hull, adaptation %s: circle cross-track %.2e m, along-track %.2e m, "
        "heading %.2e rad; in-place swing heading %.2e rad\n",
        adapting ? "on " : "off", circle_cross[adapting], circle_along[adapting], circle_heading[adapting],
        swing_heading[adapting]);
  }
  EXPECT_LT(circle_cross[1], 0.01);
  EXPECT_LT(circle_along[1], 0.01);
  EXPECT_LT(circle_heading[1], 0.01);
  EXPECT_LT(swing_heading[1], 0.01);
  EXPECT_LT(swing_heading[1], 0.5 * swing_heading[0]);
}

// A replan mid-run hands the MPC a new reference (switch_reference): it keeps its slip estimate, lag states
// and last command, so the command goes on where it was. reset() starts over from the nominal ground gain.
TEST(BaseMpc, SwitchingTheReferenceKeepsTheCommandContinuous) {
  const Path line = straight_line(30.0);
  double jump[2] = {};  // largest |v - v before| over the 200 ms after: 0 switch_reference, 1 reset
  for (int restart = 0; restart < 2; ++restart) {
    Loaded mpc;
    ASSERT_EQ(mpc.controller().reset(view(line), *mpc.workspace), Status::kOk);
    Chassis chassis;
    chassis.gain_v = 0.8;  // the hull makes 80 % of its drive speed: the MPC learns to ask for 0.375 m/s
    run(mpc, chassis, 10.0, [](double, const Chassis&) {});
    ControllerOutput out;
    ASSERT_EQ(mpc.controller().tick(chassis.measure(10.0), out, *mpc.workspace), Status::kOk);
    const double before = out.v;
    EXPECT_NEAR(before, 0.3 / 0.8, 0.02);
    chassis.step(out.v, out.omega, kTick);
    const Path replanned = line;  // the same reference in a new buffer, as a replan hands it over
    const Controller& c = mpc.controller();
    ASSERT_EQ(restart ? c.reset(view(replanned), *mpc.workspace)
                      : c.switch_reference(view(replanned), *mpc.workspace),
              Status::kOk);
    for (int k = 1; k <= 200; ++k) {
      ASSERT_EQ(c.tick(chassis.measure(10.0 + k * kTick), out, *mpc.workspace), Status::kOk);
      jump[restart] = std::max(jump[restart], std::abs(out.v - before));
      chassis.step(out.v, out.omega, kTick);
    }
  }
  EXPECT_LT(jump[0], 0.01) << "m/s";
  EXPECT_GT(jump[1], 0.03) << "m/s";
}

// A stall (the drive held at rest for 3 s while the MPC commands motion, as the execution loop's
// chassis_stall does) is not slip: once the hull moves again on a reference re-timed from where it stopped,
// the MPC asks for the speed its slip estimate from before the stall says (0.3 / 0.8 m/s), not the sprint a
// near-zero ground gain learnt during the stall would give (without the stall guard: the hull overshoots to
// 0.39 m/s, and the command is still 0.03 m/s off 2 s later).
TEST(BaseMpc, AStallDoesNotTeachTheSlipEstimateANearZeroGain) {
  const Path line = straight_line(30.0);
  Loaded mpc;
  ASSERT_EQ(mpc.controller().reset(view(line), *mpc.workspace), Status::kOk);
  Chassis chassis;
  chassis.gain_v = 0.8;
  run(mpc, chassis, 10.0, [](double, const Chassis&) {});
  ControllerOutput out;
  double stalled_command = 0.0;
  for (int k = 0; k < 3000; ++k) {  // t = 10 .. 13 s: commands are issued, the hull is held
    ASSERT_EQ(mpc.controller().tick(chassis.measure(10.0 + k * kTick), out, *mpc.workspace), Status::kOk);
    stalled_command = std::max(stalled_command, out.v);
    chassis.step(0.0, 0.0, kTick);
  }
  EXPECT_GT(stalled_command, 0.5) << "the MPC pushes against the stall";
  const Pose2 stopped = chassis.pose;
  Path replanned;  // from where the hull stopped, timed from now: up to the line's speed at 0.5 m/s^2
  for (int i = 0; i <= 100; ++i) {
    Waypoint w;
    w.t = 13.0 + 0.1 * i;
    const double s = w.t - 13.0;
    w.base = Pose2{stopped.x + (s < 0.6 ? 0.25 * s * s : 0.09 + 0.3 * (s - 0.6)), stopped.y, 0.0};
    replanned.push_back(w);
  }
  ASSERT_EQ(mpc.controller().switch_reference(view(replanned), *mpc.workspace), Status::kOk);
  double max_hull_speed = 0.0, max_late_error = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const double t = 13.0 + k * kTick;
    ASSERT_EQ(mpc.controller().tick(chassis.measure(t), out, *mpc.workspace), Status::kOk);
    chassis.step(out.v, out.omega, kTick);
    max_hull_speed = std::max(max_hull_speed, chassis.v);
    if (t > 15.0) max_late_error = std::max(max_late_error, std::abs(out.v - 0.3 / 0.8));
  }
  EXPECT_LT(max_hull_speed, 0.33) << "m/s";
  EXPECT_LT(max_late_error, 0.02) << "m/s";
}

// A hull that makes less than a quarter of its command for good (mud, a failing drive) looks like a stall to
// the guard above, but only for 3 m of commanded travel: then the estimate learns it (down to its floor,
// half the command), and the MPC lags the line less than with the gains fixed at 1. Without that limit the
// estimate from before (here 10 s at 80 % of the command) would stay for good.
TEST(BaseMpc, AHullSlowerThanAQuarterOfItsCommandIsLearntAfterTheStallLimit) {
  const Path line = make_path(60.0, [](double t) { return Pose2{0.05 * t, 0.0, 0.0}; });
  double lag[2] = {};  // behind the line at the end: adaptation off, on
  for (int adapting = 0; adapting < 2; ++adapting) {
    Loaded mpc({param("slip_adaptation_time", adapting ? "3.0" : "0")});
    ASSERT_EQ(mpc.controller().reset(view(line), *mpc.workspace), Status::kOk);
    Chassis chassis;
    chassis.gain_v = 0.8;
    run(mpc, chassis, 10.0, [](double, const Chassis&) {});
    chassis.gain_v = 0.2;
    ControllerOutput out;
    for (int k = 0; k < 40000; ++k) {
      ASSERT_EQ(mpc.controller().tick(chassis.measure(10.0 + k * kTick), out, *mpc.workspace), Status::kOk);
      chassis.step(out.v, out.omega, kTick);
    }
    lag[adapting] = 0.05 * 50.0 - chassis.pose.x;
  }
  EXPECT_GT(lag[0], 0.0);
  // 0.56 of it with the limit; 0.72 without, where the estimate from before the mud holds.
  EXPECT_LT(lag[1], 0.62 * lag[0]) << "m: the estimate did not learn the slow hull";
}

}  // namespace
}  // namespace emma
