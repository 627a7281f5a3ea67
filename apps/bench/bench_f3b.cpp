// The F3B arm controller's tick (Eq. 22-26) as the 1 kHz execution loop calls it: IK of the reference EE pose
// from the measured base (dls_ik seeded by the planned joints), PID, and the feedforward of the base-induced
// EE velocity. The chassis turns in place at the ablation's 0.2 rad/s, so every tick has a fresh IK target.
// Target: <= 5 us per tick (a 1 kHz loop leaves the plant and the MPC the rest).
#include <benchmark/benchmark.h>

#include <cmath>

#include "emma/controller.hpp"
#include "emma/kernel/robot.hpp"

namespace {

const emma::Robot& robot() {
  static const std::unique_ptr<emma::Robot> r =
      emma::Robot::load(EMMA_SOURCE_DIR "/robots/raigor_ur5e/manifest.yaml");
  return *r;
}

// Ticks `instance` on a held-EE reference while the chassis yaws at 0.2 rad/s and the arm follows the command
// exactly (ideal joints), so each tick sees the state its predecessor produced.
void tick(benchmark::State& state, const char* instance) {
  const emma::RobotModel& model = robot().model();
  const auto* controller = robot().find<emma::Controller>(instance);
  const emma::JointVector q0 = (emma::JointVector(6) << 0.0, -1.2, 1.6, -0.4, 1.5708, 0.0).finished();
  emma::Path path(2);
  for (int i = 0; i < 2; ++i) {
    path[i].t = 1e6 * i;
    path[i].q = q0;
    path[i].ee = model.ee_pose_world(Eigen::Isometry3d::Identity(), q0);
    path[i].flags = emma::kWaypointFixed;
  }
  auto ws = controller->make_workspace();
  controller->reset(emma::view(path), *ws);
  emma::ControllerInput in;
  emma::ControllerOutput out;
  in.q = q0;
  in.qdot = emma::JointVector::Zero(6);
  in.chassis_twist[5] = 0.2;
  long k = 0, failures = 0;
  for (auto _ : state) {
    in.t = 1e-3 * k;
    const double yaw = 0.3 * std::sin(0.2 / 0.3 * in.t);  // wraps after ~9 s: stays a swing
    in.world_T_chassis = emma::to_isometry(emma::Pose2{0.0, 0.0, yaw});
    in.chassis_twist[5] = 0.2 * std::cos(0.2 / 0.3 * in.t);
    if (controller->tick(in, out, *ws) != emma::Status::kOk) ++failures;
    in.q += 1e-3 * out.qdot_command;
    benchmark::ClobberMemory();
    ++k;
  }
  state.counters["failed_ticks"] = static_cast<double>(failures);
}

void BM_F3bTick(benchmark::State& state) {
  tick(state, "f3b");
}
void BM_FeedbackOnlyTick(benchmark::State& state) {
  tick(state, "fb");
}
BENCHMARK(BM_F3bTick)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FeedbackOnlyTick)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
