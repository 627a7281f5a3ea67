// base_mpc in closed loop with the chassis of base_mpc_loop.hpp: tracking accuracy on straight and curved
// paths, recovery from an offset, in-place turning, stopping at the end, noisy delayed motion capture,
// limits, settings, bad input and loading through the manifest. Track slip and stalls:
// test_base_mpc_slip.cpp; the QP solver: test_chain_qp.cpp.
#include <gtest/gtest.h>

#include <random>

#include "base_mpc_loop.hpp"
#include "emma/kernel/robot.hpp"

namespace emma {
namespace {

using namespace base_mpc_test;  // the suite's helpers

TEST(BaseMpc, TracksAStraightLineToWithinOneCentimetre) {
  Loaded mpc;
  const Path path = straight_line(30.0);
  ASSERT_EQ(mpc.controller().reset(view(path), *mpc.workspace), Status::kOk);
  Chassis chassis;
  double cross = 0.0, heading = 0.0, along = 0.0;
  const RunStats stats = run(mpc, chassis, 20.0, [&](double t, const Chassis& c) {
    if (t < 8.0) return;  // steady state: the first seconds catch up from standing still
    cross = std::max(cross, std::abs(c.pose.y));
    heading = std::max(heading, std::abs(wrap_angle(c.pose.yaw)));
    along = std::max(along, std::abs(c.pose.x - 0.3 * t));
  });
  std::printf("[ base_mpc ] line: cross-track %.2e m, heading %.2e rad, along-track %.2e m\n", cross, heading,
              along);
  EXPECT_LT(cross, 0.01);
  EXPECT_LT(heading, 0.01);
  EXPECT_LT(along, 0.01);
  EXPECT_EQ(stats.not_ok, 0);
  EXPECT_EQ(stats.solves, 1000);  // 20 s at the default 50 Hz
}

TEST(BaseMpc, TracksACircleOfRadius5p5ToWithinOneCentimetre) {
  Loaded mpc;
  constexpr double kR = kCircleRadius;
  const Path path = circle_path(60.0);
  ASSERT_EQ(mpc.controller().reset(view(path), *mpc.workspace), Status::kOk);
  Chassis chassis;
  double cross = 0.0, heading = 0.0;
  const RunStats stats = run(mpc, chassis, 40.0, [&](double t, const Chassis& c) {
    if (t < 10.0) return;
    const double polar = std::atan2(c.pose.y - kR, c.pose.x);
    cross = std::max(cross, std::abs(std::hypot(c.pose.x, c.pose.y - kR) - kR));
    heading = std::max(heading, std::abs(wrap_angle(c.pose.yaw - (polar + M_PI / 2))));
  });
  std::printf("[ base_mpc ] circle r = 5.5 m: cross-track %.2e m, heading %.2e rad\n", cross, heading);
  EXPECT_LT(cross, 0.01);
  EXPECT_LT(heading, 0.01);
  EXPECT_EQ(stats.not_ok, 0);
}

TEST(BaseMpc, RecoversFromALateralOffsetWithinTheLimits) {
  Loaded mpc;
  const Path path = straight_line(30.0);
  ASSERT_EQ(mpc.controller().reset(view(path), *mpc.workspace), Status::kOk);
  Chassis chassis;
  chassis.pose.y = 0.3;
  double settled_at = -1.0, late_cross = 0.0, late_heading = 0.0;
  const RunStats stats = run(mpc, chassis, 15.0, [&](double t, const Chassis& c) {
    const bool inside = std::abs(c.pose.y) < 0.01 && std::abs(wrap_angle(c.pose.yaw)) < 0.01;
    if (!inside) settled_at = -1.0;
    if (inside && settled_at < 0.0) settled_at = t;
    if (t > 10.0) {
      late_cross = std::max(late_cross, std::abs(c.pose.y));
      late_heading = std::max(late_heading, std::abs(wrap_angle(c.pose.yaw)));
    }
  });
  std::printf(
      "[ base_mpc ] 0.3 m offset: within 1 cm / 0.01 rad from t = %.2f s; |v| <= %.3f, |omega| <= %.3f\n",
      settled_at, stats.max_abs_v, stats.max_abs_omega);
  EXPECT_GT(settled_at, 0.0);
  EXPECT_LT(settled_at, 6.0);
  EXPECT_LT(late_cross, 0.01);
  EXPECT_LT(late_heading, 0.01);
  EXPECT_LE(stats.max_abs_v, kVMax);
  EXPECT_LE(stats.max_abs_omega, kOmegaMax);
}

TEST(BaseMpc, TracksAnInPlaceYawOscillation) {
  // yaw(t) = A sin(2 pi t / 10) with peak rate 0.2 rad/s, x and y constant: turning on the spot.
  Loaded mpc;
  const double amplitude = 0.2 * 10.0 / (2.0 * M_PI);
  auto yaw_at = [amplitude](double t) { return amplitude * std::sin(2.0 * M_PI * t / 10.0); };
  const Path path = make_path(40.0, [&](double t) { return Pose2{1.0, -2.0, yaw_at(t)}; });
  ASSERT_EQ(mpc.controller().reset(view(path), *mpc.workspace), Status::kOk);
  Chassis chassis;
  chassis.pose = Pose2{1.0, -2.0, 0.0};
  double heading = 0.0, drift = 0.0;
  const RunStats stats = run(mpc, chassis, 30.0, [&](double t, const Chassis& c) {
    drift = std::max(drift, std::hypot(c.pose.x - 1.0, c.pose.y + 2.0));
    if (t > 5.0) heading = std::max(heading, std::abs(wrap_angle(c.pose.yaw - yaw_at(t))));
  });
  std::printf("[ base_mpc ] in-place yaw oscillation: heading error %.2e rad, position drift %.2e m\n",
              heading, drift);
  EXPECT_LT(heading, 0.01);
  EXPECT_LT(drift, 0.005);
  EXPECT_EQ(stats.not_ok, 0);
}

TEST(BaseMpc, StopsAtThePathsEnd) {
  Loaded mpc;
  const Path path = straight_line(10.0);  // ends at (3, 0)
  ASSERT_EQ(mpc.controller().reset(view(path), *mpc.workspace), Status::kOk);
  Chassis chassis;
  ControllerOutput last;
  run(mpc, chassis, 16.0, [](double, const Chassis&) {});
  mpc.controller().tick(chassis.measure(16.0), last, *mpc.workspace);
  std::printf("[ base_mpc ] stop: %.2e m from the end, v %.2e m/s, omega %.2e rad/s\n",
              std::hypot(chassis.pose.x - 3.0, chassis.pose.y), chassis.v, chassis.omega);
  EXPECT_LT(std::hypot(chassis.pose.x - 3.0, chassis.pose.y), 0.01);
  EXPECT_LT(std::abs(wrap_angle(chassis.pose.yaw)), 0.01);
  EXPECT_LT(std::abs(last.v), 1e-3);
  EXPECT_LT(std::abs(last.omega), 1e-3);
  EXPECT_LT(std::abs(chassis.v), 1e-3);
}

// Motion capture as a runner sees it: the pose 10 ms late with 0.5 mm / 1 mrad noise, the twist
// differentiated from successive poses through a 20 ms first-order filter. Tracking the circle must stay
// within 1 cm, for either source of the lag states.
void track_circle_through_noisy_mocap(const std::string& lag_state, double& cross, double& heading) {
  Loaded mpc({param("lag_state", lag_state)});
  constexpr double kR = kCircleRadius;
  const Path path = circle_path(40.0);
  ASSERT_EQ(mpc.controller().reset(view(path), *mpc.workspace), Status::kOk);
  Chassis chassis;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> position_noise(0.0, 0.0005), angle_noise(0.0, 0.001);
  std::vector<Pose2> delay(10, chassis.pose);  // a ring of the last 10 ms of true poses
  Twist twist = Twist::Zero();
  Pose2 previous = chassis.pose;
  ControllerOutput out;
  cross = heading = 0.0;
  for (int k = 0; k < 30000; ++k) {
    const double t = k * kTick;
    Pose2 seen = delay[static_cast<std::size_t>(k % 10)];
    seen.x += position_noise(rng);
    seen.y += position_noise(rng);
    seen.yaw += angle_noise(rng);
    if (k > 0) {
      Twist raw = Twist::Zero();
      raw << (seen.x - previous.x) / kTick, (seen.y - previous.y) / kTick, 0.0, 0.0, 0.0,
          wrap_angle(seen.yaw - previous.yaw) / kTick;
      twist += kTick / (0.02 + kTick) * (raw - twist);
    }
    previous = seen;
    ControllerInput in;
    in.t = t;
    in.world_T_chassis = to_isometry(seen);
    in.chassis_twist = twist;
    ASSERT_EQ(mpc.controller().tick(in, out, *mpc.workspace), Status::kOk);
    ASSERT_LE(std::abs(out.v), kVMax);
    ASSERT_LE(std::abs(out.omega), kOmegaMax);
    chassis.step(out.v, out.omega, kTick);
    delay[static_cast<std::size_t>(k % 10)] = chassis.pose;
    if (t > 10.0) {
      const Pose2& p = chassis.pose;
      cross = std::max(cross, std::abs(std::hypot(p.x, p.y - kR) - kR));
      heading = std::max(heading, std::abs(wrap_angle(p.yaw - (std::atan2(p.y - kR, p.x) + M_PI / 2))));
    }
  }
}

TEST(BaseMpc, TracksThroughNoisyDelayedMotionCapture) {
  for (const std::string source : {"command", "twist"}) {
    double cross = 0.0, heading = 0.0;
    track_circle_through_noisy_mocap(source, cross, heading);
    std::printf(
        "[ base_mpc ] circle through noisy mocap, lag_state %s: cross-track %.2e m, heading %.2e rad\n",
        source.c_str(), cross, heading);
    EXPECT_LT(cross, 0.01) << source;
    EXPECT_LT(heading, 0.01) << source;
  }
}

TEST(BaseMpc, CommandsStayWithinTheVelocityAndAccelerationLimits) {
  // A reference the chassis cannot follow: 1 m/s along a zig-zag that turns by 1.5 rad every 2 s, started
  // 1 m off and backwards. The commands must saturate, never exceed.
  Loaded mpc;
  const Path path = make_path(20.0, [](double t) {
    const double yaw = (static_cast<int>(t / 2.0) % 2 == 0) ? 0.75 : -0.75;
    return Pose2{t, 0.5 * std::sin(t), yaw};
  });
  ASSERT_EQ(mpc.controller().reset(view(path), *mpc.workspace), Status::kOk);
  Chassis chassis;
  chassis.pose = Pose2{-1.0, 1.0, M_PI};
  const RunStats stats = run(mpc, chassis, 20.0, [](double, const Chassis&) {});
  std::printf(
      "[ base_mpc ] saturated run: |v| <= %.4f, |omega| <= %.4f, |dv| per tick <= %.4f, |domega| <= "
      "%.4f\n",
      stats.max_abs_v, stats.max_abs_omega, stats.max_dv, stats.max_domega);
  EXPECT_LE(stats.max_abs_v, kVMax);
  EXPECT_LE(stats.max_abs_omega, kOmegaMax);
  EXPECT_GT(stats.max_abs_v, 0.99 * kVMax);  // it does saturate
  EXPECT_GT(stats.max_abs_omega, 0.99 * kOmegaMax);
  // The command changes only at a solve, by at most acceleration x re-solve period (0.5 and 1.0 by default).
  EXPECT_LE(stats.max_dv, 0.5 * 0.02 + 1e-12);
  EXPECT_LE(stats.max_domega, 1.0 * 0.02 + 1e-12);
}

TEST(BaseMpc, HorizonAndRateAreSettable) {
  // A shorter horizon at 10 Hz with a 0.05 s step: the controller steps through its sequence between solves
  // and still tracks the line.
  Loaded mpc({param("horizon", "30"), param("dt", "0.05"), param("rate_hz", "10")});
  const Path path = straight_line(30.0);
  ASSERT_EQ(mpc.controller().reset(view(path), *mpc.workspace), Status::kOk);
  Chassis chassis;
  chassis.pose.y = 0.1;
  double cross = 0.0;
  const RunStats stats = run(mpc, chassis, 20.0, [&](double t, const Chassis& c) {
    if (t > 10.0) cross = std::max(cross, std::abs(c.pose.y));
  });
  EXPECT_EQ(stats.solves, 200);
  EXPECT_LT(cross, 0.01);
}

TEST(BaseMpc, ReportsTheSolveTimeOnlyOnSolvingTicks) {
  Loaded mpc;
  const Path path = straight_line(5.0);
  ASSERT_EQ(mpc.controller().reset(view(path), *mpc.workspace), Status::kOk);
  Chassis chassis;
  ControllerOutput out;
  for (int k = 0; k < 100; ++k) {
    ASSERT_EQ(mpc.controller().tick(chassis.measure(k * kTick), out, *mpc.workspace), Status::kOk);
    if (k % 20 == 0) {
      EXPECT_GT(out.solve_seconds, 0.0) << "tick " << k;
    } else {
      EXPECT_EQ(out.solve_seconds, 0.0) << "tick " << k;
    }
    chassis.step(out.v, out.omega, kTick);
  }
}

TEST(BaseMpc, NanInputStopsWithInvalidInput) {
  Loaded mpc;
  const Path path = straight_line(10.0);
  ASSERT_EQ(mpc.controller().reset(view(path), *mpc.workspace), Status::kOk);
  Chassis chassis;
  chassis.v = 0.3;
  ControllerOutput out;
  ASSERT_EQ(mpc.controller().tick(chassis.measure(1.0), out, *mpc.workspace), Status::kOk);
  EXPECT_GT(out.v, 0.0);
  for (int which = 0; which < 3; ++which) {
    ControllerInput in = chassis.measure(1.001);
    if (which == 0) in.t = std::nan("");
    if (which == 1) in.world_T_chassis.translation().y() = std::nan("");
    if (which == 2) in.chassis_twist[5] = std::numeric_limits<double>::infinity();
    EXPECT_EQ(mpc.controller().tick(in, out, *mpc.workspace), Status::kInvalidInput) << which;
    EXPECT_EQ(out.v, 0.0);
    EXPECT_EQ(out.omega, 0.0);
    EXPECT_EQ(out.channels, kChannelBase);
  }
  // Sane input again: it solves afresh and drives on.
  EXPECT_EQ(mpc.controller().tick(chassis.measure(1.002), out, *mpc.workspace), Status::kOk);
  EXPECT_GT(out.solve_seconds, 0.0);
}

TEST(BaseMpc, RejectsABadReferenceAndTicksWithoutOne) {
  Loaded mpc;
  ControllerOutput out;
  out.v = 1.0;
  EXPECT_EQ(mpc.controller().tick(Chassis{}.measure(0.0), out, *mpc.workspace), Status::kInvalidInput);
  EXPECT_EQ(out.v, 0.0);
  EXPECT_EQ(mpc.controller().reset(PathView{}, *mpc.workspace), Status::kInvalidInput);
  Path backwards = straight_line(1.0);
  backwards[3].t = 0.05;
  EXPECT_EQ(mpc.controller().reset(view(backwards), *mpc.workspace), Status::kInvalidInput);
  EXPECT_EQ(mpc.controller().channels(), kChannelBase);
}

TEST(BaseMpc, ReportsNotConvergedWhenTheQpBudgetRunsOutAndStaysFeasible) {
  Loaded mpc({param("max_qp_iterations", "1")});
  const Path path = straight_line(10.0);
  ASSERT_EQ(mpc.controller().reset(view(path), *mpc.workspace), Status::kOk);
  Chassis chassis;
  chassis.pose = Pose2{0.0, 1.5, -1.0};  // far off: many constraints become active
  const RunStats stats = run(mpc, chassis, 5.0, [](double, const Chassis&) {});
  EXPECT_GT(stats.not_ok, 0);
  EXPECT_LE(stats.max_abs_v, kVMax);
  EXPECT_LE(stats.max_abs_omega, kOmegaMax);
}

TEST(BaseMpc, ModellingTheHullsLagAvoidsOvershoot) {
  // The same 0.3 m offset recovery with the lag left out of the prediction (time constants 0): the MPC then
  // believes its commands act at once, turns too late back and overshoots the line.
  double overshoot[2] = {0.0, 0.0};
  for (int with_lag = 0; with_lag < 2; ++with_lag) {
    Loaded mpc(with_lag ? std::vector<RawParameter>{}
                        : std::vector<RawParameter>{param("velocity_time_constant", "0"),
                                                    param("yaw_rate_time_constant", "0")});
    const Path path = straight_line(30.0);
    ASSERT_EQ(mpc.controller().reset(view(path), *mpc.workspace), Status::kOk);
    Chassis chassis;
    chassis.pose.y = 0.3;
    run(mpc, chassis, 15.0,
        [&](double, const Chassis& c) { overshoot[with_lag] = std::max(overshoot[with_lag], -c.pose.y); });
  }
  std::printf(
      "[ base_mpc ] overshoot of the line after a 0.3 m offset: %.4f m without the lag model, %.4f m "
      "with it\n",
      overshoot[0], overshoot[1]);
  EXPECT_LT(overshoot[1], 0.005);
  EXPECT_GT(overshoot[0], 4.0 * overshoot[1]);
}

TEST(BaseMpc, LoadsThroughTheRobotManifest) {
  const std::unique_ptr<Robot> robot =
      Robot::load(std::string(EMMA_SOURCE_DIR) + "/robots/raigor_ur5e/manifest.yaml");
  const auto* mpc = robot->find<Controller>("base_mpc");
  ASSERT_NE(mpc, nullptr);
  EXPECT_EQ(mpc->channels(), kChannelBase);
  auto ws = mpc->make_workspace();
  const Path path = straight_line(5.0);
  ASSERT_EQ(mpc->reset(view(path), *ws), Status::kOk);
  Chassis chassis;
  ControllerOutput out;
  double cross = 0.0;
  for (int k = 0; k < 5000; ++k) {
    ASSERT_EQ(mpc->tick(chassis.measure(k * kTick), out, *ws), Status::kOk);
    chassis.step(out.v, out.omega, kTick);
    cross = std::max(cross, std::abs(chassis.pose.y));
  }
  EXPECT_LT(cross, 1e-6);
  EXPECT_NEAR(chassis.pose.x, 0.3 * 5.0, 0.05);
}

}  // namespace
}  // namespace emma
