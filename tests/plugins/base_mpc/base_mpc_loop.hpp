// What the base_mpc tests share: the plugin as the kernel makes it, a simulated chassis (a unicycle behind
// first-order velocity lags, the heavy tracked hull, optionally slipping, integrated at the 1 kHz control
// rate; independent of the tracked_plant plugin), timed paths and the closed loop.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "emma/controller.hpp"
#include "emma/kernel/parameters.hpp"
#include "emma/kernel/plugin_loader.hpp"
#include "emma/testing/standalone_context.hpp"

namespace emma::base_mpc_test {

inline RawParameter param(const std::string& key, const std::string& yaml) {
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

inline constexpr double kVMax = 0.6, kOmegaMax = 0.8;  // the defaults
inline constexpr double kTick = 1e-3;                  // s, the control loop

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

// Counter-clockwise at kCircleSpeed on a circle of radius kCircleRadius about (0, kCircleRadius), starting
// at the origin heading +x.
inline constexpr double kCircleRadius = 5.5, kCircleSpeed = 0.3;  // m, m/s
inline Path circle_path(double duration) {
  return make_path(duration, [](double t) {
    const double phi = kCircleSpeed * t / kCircleRadius;
    return Pose2{kCircleRadius * std::sin(phi), kCircleRadius - kCircleRadius * std::cos(phi), phi};
  });
}

// Straight line along +x at 0.3 m/s from the origin.
inline Path straight_line(double duration) {
  return make_path(duration, [](double t) { return Pose2{0.3 * t, 0.0, 0.0}; });
}

}  // namespace emma::base_mpc_test
