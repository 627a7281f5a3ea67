// For the whole-body baselines' benchmarks (bench_redyn, bench_gp): the robot in free space and near the
// obstacles of tests/data/good/redyn_obstacles.yaml, reference waypoints in the ablation's posture, and a
// loop that ticks a controller on ideal kinematics (the chassis and the joints follow the commands exactly,
// so each tick sees the state its predecessor produced).
#pragma once

#include <benchmark/benchmark.h>

#include <time.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "emma/controller.hpp"
#include "emma/kernel/robot.hpp"
#include "emma/kernel/scenario.hpp"

namespace whole_body_bench {

inline const emma::JointVector kQ0 = (emma::JointVector(6) << 0.0, -1.2, 1.6, -0.4, 1.5708, 0.0).finished();

inline const emma::Robot& free_space() {
  static const std::unique_ptr<emma::Robot> r =
      emma::Robot::load(EMMA_SOURCE_DIR "/robots/raigor_ur5e/manifest.yaml");
  return *r;
}

inline const emma::Robot& near_obstacles() {
  static const emma::Scenario s =
      emma::load_scenario(EMMA_SOURCE_DIR "/tests/data/good/redyn_obstacles.yaml");
  static const std::unique_ptr<emma::Robot> r = emma::load_robot(s);
  return *r;
}

// The chassis at (base_x, 0, 0) at time t, the EE `ee_shift` ahead of where kQ0 puts it from the origin.
inline emma::Waypoint waypoint(const emma::RobotModel& model, double t, double base_x, double ee_shift) {
  emma::Waypoint w;
  w.t = t;
  w.base = emma::Pose2{base_x, 0.0, 0.0};
  w.q = kQ0;
  w.ee = model.ee_pose_world(Eigen::Isometry3d::Identity(), kQ0);
  w.ee.translation().x() += ee_shift;
  return w;
}

inline double thread_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Ticks `controller` along `path` every `step` seconds (the commands held over the step), starting over from
// the chassis at the origin every `restart` ticks. Counter: ticks that did not return kOk. With
// `percentiles`, also the median and 99th percentile over the ticks that solved (solve_seconds > 0) of the
// solve time the controller reports (wall clock: on a loaded machine it includes preemption) and of the
// tick's thread CPU time (two clock reads a tick, about 0.1 us).
inline void tick(benchmark::State& state, const emma::Robot& robot, const char* controller_name,
                 const emma::Path& path, long restart, double step, bool percentiles = false) {
  const auto* controller = robot.find<emma::Controller>(controller_name);
  auto ws = controller->make_workspace();
  emma::ControllerInput in;
  emma::ControllerOutput out;
  emma::Pose2 base;
  long k = 0, not_ok = 0;
  std::vector<double> solves, cpu;
  if (percentiles) {
    solves.reserve(1 << 20);
    cpu.reserve(1 << 20);
  }
  for (auto _ : state) {
    if (k % restart == 0) {
      controller->reset(emma::view(path), *ws);
      in.q = kQ0;
      in.qdot = emma::JointVector::Zero(6);
      in.chassis_twist.setZero();
      base = emma::Pose2{};
    }
    in.t = step * static_cast<double>(k % restart);
    in.world_T_chassis = emma::to_isometry(base);
    const double cpu_start = percentiles ? thread_seconds() : 0.0;
    if (controller->tick(in, out, *ws) != emma::Status::kOk) ++not_ok;
    if (percentiles && out.solve_seconds > 0.0 && solves.size() < solves.capacity()) {
      cpu.push_back(thread_seconds() - cpu_start);
      solves.push_back(out.solve_seconds);
    }
    in.q += step * out.qdot_command;
    in.qdot = out.qdot_command;
    base.x += step * out.v * std::cos(base.yaw);
    base.y += step * out.v * std::sin(base.yaw);
    base.yaw += step * out.omega;
    in.chassis_twist << out.v * std::cos(base.yaw), out.v * std::sin(base.yaw), 0.0, 0.0, 0.0, out.omega;
    benchmark::ClobberMemory();
    ++k;
  }
  state.counters["not_ok_ticks"] = static_cast<double>(not_ok);
  if (solves.empty()) return;
  std::sort(solves.begin(), solves.end());
  std::sort(cpu.begin(), cpu.end());
  const auto at = [](const std::vector<double>& sorted, double share) {
    return 1e6 * sorted[std::min(sorted.size() - 1, static_cast<std::size_t>(share * sorted.size()))];
  };
  state.counters["solve_median_us"] = at(solves, 0.5);
  state.counters["solve_p99_us"] = at(solves, 0.99);
  state.counters["cpu_median_us"] = at(cpu, 0.5);
  state.counters["cpu_p99_us"] = at(cpu, 0.99);
}

}  // namespace whole_body_bench
