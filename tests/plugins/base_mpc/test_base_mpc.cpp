// base_mpc in closed loop with a simulated chassis (a unicycle behind first-order velocity lags, the heavy
// tracked hull (first-order lag, ICR skid steer), optionally slipping, integrated at the 1 kHz control rate;
// this file's own, independent of the tracked_plant plugin): tracking accuracy on straight and curved paths,
// recovery from an offset, in-place turning, stopping at the end, noisy delayed motion capture, track slip,
// limits, bad input; and its QP solver on random problems.
#include <gtest/gtest.h>

#include <random>

#include "chain_qp.hpp"
#include "emma/controller.hpp"
#include "emma/kernel/parameters.hpp"
#include "emma/kernel/plugin_loader.hpp"
#include "emma/kernel/robot.hpp"
#include "emma/testing/standalone_context.hpp"

namespace emma {
namespace {

RawParameter param(const std::string& key, const std::string& yaml) {
  return {key, yaml, "params." + key, {"test.yaml", 1, 1}};
}

// The plugin as the kernel makes it: loaded by stem from the build tree, parameters validated, defaults
// filled in.
struct Loaded {
  explicit Loaded(const std::vector<RawParameter>& raw = {})
      : context(validated(loader, raw), "base_mpc"),
        instance(loader.create(loader.load("base_mpc"), "base_mpc", PluginKind::kController, context)),
        workspace(controller().make_workspace()) {}
  static ParameterSet validated(PluginLoader& loader, const std::vector<RawParameter>& raw) {
    return validate_parameters(*loader.load("base_mpc")->find("base_mpc"), raw, {"test.yaml", 1, 1},
                               "params");
  }
  const Controller& controller() const { return static_cast<const Controller&>(instance->get()); }

  PluginLoader loader;
  emma::testing::StandaloneContext context;
  std::unique_ptr<PluginInstance> instance;
  std::unique_ptr<Workspace> workspace;  // last: destroyed before the instance
};

constexpr double kVMax = 0.6, kOmegaMax = 0.8;  // the defaults
constexpr double kTick = 1e-3;                  // s, the control loop

// Unicycle behind first-order lags of the forward speed and the yaw rate, integrated at the tick; the gains
// model track slip (a skid-steered hull moves and turns less than its drive commands).
struct Chassis {
  Pose2 pose;
  double v = 0.0, omega = 0.0;
  double tau_v = 0.25, tau_omega = 0.3;  // s, the plugin's defaults
  double gain_v = 1.0, gain_omega = 1.0;

  void step(double v_command, double omega_command, double h) {
    v += (gain_v * v_command - v) * (1.0 - std::exp(-h / tau_v));
    omega += (gain_omega * omega_command - omega) * (1.0 - std::exp(-h / tau_omega));
    const double heading = pose.yaw + 0.5 * h * omega;
    pose.x += h * v * std::cos(heading);
    pose.y += h * v * std::sin(heading);
    pose.yaw += h * omega;
  }
  ControllerInput measure(double t) const {
    ControllerInput in;
    in.t = t;
    in.world_T_chassis = to_isometry(pose);
    in.chassis_twist << v * std::cos(pose.yaw), v * std::sin(pose.yaw), 0.0, 0.0, 0.0, omega;
    in.q = in.qdot = JointVector::Zero(6);  // the UR5e's encoders: checked by the MPC, not read
    return in;
  }
};

// A timed base path sampled every 0.1 s from a function t -> Pose2.
template <class F>
Path make_path(double duration, F pose_at) {
  Path path;
  for (int i = 0; i * 0.1 <= duration + 1e-9; ++i) {
    Waypoint w;
    w.t = i * 0.1;
    w.base = pose_at(w.t);
    path.push_back(w);
  }
  return path;
}

struct RunStats {
  double max_abs_v = 0.0, max_abs_omega = 0.0;
  double max_dv = 0.0, max_domega = 0.0;  // largest change of the command from one tick to the next
  int solves = 0, not_ok = 0;
};

// Closed loop for `duration` seconds; `observe(t, chassis)` after every tick.
template <class Observe>
RunStats run(Loaded& mpc, Chassis& chassis, double duration, Observe observe) {
  RunStats stats;
  ControllerOutput out;
  double last_v = chassis.v, last_omega = chassis.omega;
  const int ticks = static_cast<int>(std::lround(duration / kTick));
  for (int k = 0; k < ticks; ++k) {
    const double t = k * kTick;
    const Status status = mpc.controller().tick(chassis.measure(t), out, *mpc.workspace);
    if (status != Status::kOk) ++stats.not_ok;
    if (out.solve_seconds > 0.0) ++stats.solves;
    EXPECT_EQ(out.channels, kChannelBase);
    stats.max_abs_v = std::max(stats.max_abs_v, std::abs(out.v));
    stats.max_abs_omega = std::max(stats.max_abs_omega, std::abs(out.omega));
    if (k > 0) {
      stats.max_dv = std::max(stats.max_dv, std::abs(out.v - last_v));
      stats.max_domega = std::max(stats.max_domega, std::abs(out.omega - last_omega));
    }
    last_v = out.v;
    last_omega = out.omega;
    chassis.step(out.v, out.omega, kTick);
    observe(t + kTick, chassis);
  }
  return stats;
}

// Straight line along +x at 0.3 m/s from the origin.
Path straight_line(double duration) {
  return make_path(duration, [](double t) { return Pose2{0.3 * t, 0.0, 0.0}; });
}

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
  constexpr double kR = 5.5, kV = 0.3;
  // Counter-clockwise about (0, kR), starting at the origin heading +x.
  const Path path = make_path(60.0, [](double t) {
    const double phi = kV * t / kR;
    return Pose2{kR * std::sin(phi), kR - kR * std::cos(phi), phi};
  });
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
  constexpr double kR = 5.5, kV = 0.3;
  const Path path = make_path(40.0, [](double t) {
    const double phi = kV * t / kR;
    return Pose2{kR * std::sin(phi), kR - kR * std::cos(phi), phi};
  });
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

// Track slip as the tracked plant's defaults give it: 3 % longitudinal slip, ICRs at 1.2 x the half gauge
// (the hull turns at 0.97 / 1.2 of its command). The online gain estimate removes the steady offsets.
TEST(BaseMpc, AdaptsToTrackSlip) {
  constexpr double kR = 5.5, kV = 0.3;
  const Path circle = make_path(60.0, [](double t) {
    const double phi = kV * t / kR;
    return Pose2{kR * std::sin(phi), kR - kR * std::cos(phi), phi};
  });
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

// ChainQp on random problems min 0.5 x'Hx + g'x, lb <= x <= ub, |x_i - x_(i-2)| <= r_i: the answer is
// feasible and no feasible point nearby costs less (for a convex QP: the global optimum).
TEST(ChainQp, RandomProblemsSolveToTheFeasibleOptimum) {
  using Qp = base_mpc::ChainQp<40>;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int optimal = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + 2 * (trial % 20);
    Qp qp;
    qp.resize(n, 2);
    Eigen::MatrixXd m = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return u(rng); });
    qp.H = m * m.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    // As in the MPC: one box per channel, the first step's inside it (make_feasible's precondition).
    const double limit[2] = {0.5 + 0.5 * std::abs(u(rng)), 0.5 + 0.5 * std::abs(u(rng))};
    for (int i = 0; i < n; ++i) {
      qp.g[i] = 3.0 * u(rng);
      qp.lb[i] = i < 2 ? -limit[i] * std::abs(u(rng)) : -limit[i % 2];
      qp.ub[i] = i < 2 ? limit[i] * std::abs(u(rng)) : limit[i % 2];
      if (i >= 2) qp.rate[i] = 0.1 + 0.3 * std::abs(u(rng));
      qp.x[i] = u(rng);
    }
    qp.make_feasible();
    ASSERT_EQ(qp.solve(1000), Qp::Result::kOptimal) << trial;
    ++optimal;
    const Eigen::VectorXd x = qp.x.head(n);
    // Feasible.
    for (int i = 0; i < n; ++i) {
      ASSERT_GE(x[i], qp.lb[i] - 1e-12);
      ASSERT_LE(x[i], qp.ub[i] + 1e-12);
      if (i >= 2) {
        ASSERT_LE(std::abs(x[i] - x[i - 2]), qp.rate[i] + 1e-9);
      }
    }
    // Optimal: no feasible descent direction. Check against many random feasible points (convexity: any
    // feasible point has a cost at least the optimum's).
    auto cost = [&](const Eigen::VectorXd& y) { return 0.5 * y.dot(qp.H * y) + qp.g.head(n).dot(y); };
    const double best = cost(x);
    for (int probe = 0; probe < 50; ++probe) {
      Qp other = qp;
      for (int i = 0; i < n; ++i) other.x[i] = x[i] + 0.3 * u(rng);
      other.make_feasible();
      ASSERT_GE(cost(other.x.head(n)), best - 1e-9) << trial;
    }
  }
  EXPECT_EQ(optimal, 200);
}

TEST(ChainQp, WarmStartFromTheSolutionTakesNoIteration) {
  using Qp = base_mpc::ChainQp<20>;
  Qp qp;
  qp.resize(20, 2);
  qp.H = 2.0 * Eigen::MatrixXd::Identity(20, 20);
  for (int i = 0; i < 20; ++i) {
    qp.g[i] = i % 2 == 0 ? -4.0 : 0.5;  // unconstrained minimum x = (2, -0.25): above the v bound
    qp.lb[i] = -1.0;
    qp.ub[i] = 1.0;
  }
  ASSERT_EQ(qp.solve(100), Qp::Result::kOptimal);
  EXPECT_GT(qp.iterations, 0);
  EXPECT_EQ(qp.x[0], 1.0);  // exactly on the bound
  EXPECT_NEAR(qp.x[1], -0.25, 1e-12);
  ASSERT_EQ(qp.solve(100), Qp::Result::kOptimal);
  EXPECT_EQ(qp.iterations, 0);
}

}  // namespace
}  // namespace emma
