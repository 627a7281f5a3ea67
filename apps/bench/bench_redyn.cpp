// The ReDyn baseline's tick as the 1 kHz execution loop calls it: whole-body Jacobian, EE servo,
// manipulability gradient (six extra Jacobians), joint-limit dampers and the QP (DenseQp, 8 variables). In
// free space the EE rides on the chassis driving at 0.3 m/s; near obstacles the EE closes on a box and the
// hull backs towards a wall, so the distance dampers add rows (tests/data/good/redyn_obstacles.yaml). The
// chassis and the joints follow the commands exactly, so each tick sees the state its predecessor produced.
#include <benchmark/benchmark.h>

#include <cmath>

#include "emma/controller.hpp"
#include "emma/kernel/robot.hpp"
#include "emma/kernel/scenario.hpp"

namespace {

const emma::JointVector kQ0 = (emma::JointVector(6) << 0.0, -1.2, 1.6, -0.4, 1.5708, 0.0).finished();

const emma::Robot& free_space() {
  static const std::unique_ptr<emma::Robot> r =
      emma::Robot::load(EMMA_SOURCE_DIR "/robots/raigor_ur5e/manifest.yaml");
  return *r;
}

const emma::Robot& near_obstacles() {
  static const emma::Scenario s =
      emma::load_scenario(EMMA_SOURCE_DIR "/tests/data/good/redyn_obstacles.yaml");
  static const std::unique_ptr<emma::Robot> r = emma::load_robot(s);
  return *r;
}

emma::Waypoint waypoint(const emma::RobotModel& model, double t, double base_x, double ee_shift) {
  emma::Waypoint w;
  w.t = t;
  w.base = emma::Pose2{base_x, 0.0, 0.0};
  w.q = kQ0;
  w.ee = model.ee_pose_world(Eigen::Isometry3d::Identity(), kQ0);
  w.ee.translation().x() += ee_shift;
  return w;
}

// Ticks redyn along `path`, starting over from the chassis at the origin every `restart` ticks.
void tick(benchmark::State& state, const emma::Robot& robot, const emma::Path& path, long restart) {
  const auto* controller = robot.find<emma::Controller>("redyn");
  auto ws = controller->make_workspace();
  emma::ControllerInput in;
  emma::ControllerOutput out;
  emma::Pose2 base;
  long k = 0, not_ok = 0;
  for (auto _ : state) {
    if (k % restart == 0) {
      controller->reset(emma::view(path), *ws);
      in.q = kQ0;
      in.qdot = emma::JointVector::Zero(6);
      in.chassis_twist.setZero();
      base = emma::Pose2{};
    }
    in.t = 1e-3 * static_cast<double>(k % restart);
    in.world_T_chassis = emma::to_isometry(base);
    if (controller->tick(in, out, *ws) != emma::Status::kOk) ++not_ok;
    in.q += 1e-3 * out.qdot_command;
    in.qdot = out.qdot_command;
    base.x += 1e-3 * out.v * std::cos(base.yaw);
    base.y += 1e-3 * out.v * std::sin(base.yaw);
    base.yaw += 1e-3 * out.omega;
    in.chassis_twist << out.v * std::cos(base.yaw), out.v * std::sin(base.yaw), 0.0, 0.0, 0.0, out.omega;
    benchmark::ClobberMemory();
    ++k;
  }
  state.counters["not_ok_ticks"] = static_cast<double>(not_ok);
}

// The chassis drives at 0.3 m/s carrying the EE (arm still), for 20 s at a time.
void BM_RedynTickFreeSpace(benchmark::State& state) {
  const emma::RobotModel& model = free_space().model();
  const emma::Path path = {waypoint(model, 0.0, 0.0, 0.0), waypoint(model, 20.0, 6.0, 6.0)};
  tick(state, free_space(), path, 20000);
}
// The EE reference runs 0.4 m ahead, 0.12 m into the box, and the chassis' reference backs 0.4 m into the
// wall behind it over 2 s: both dampers hold (the EE 0.1 m from the box, the hull 0.2 m from the wall), 4 s
// at a time.
void BM_RedynTickNearObstacles(benchmark::State& state) {
  const emma::RobotModel& model = near_obstacles().model();
  const emma::Path path = {waypoint(model, 0.0, 0.0, 0.0), waypoint(model, 2.0, -0.4, 0.4),
                           waypoint(model, 4.0, -0.4, 0.4)};
  tick(state, near_obstacles(), path, 4000);
}
BENCHMARK(BM_RedynTickFreeSpace)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_RedynTickNearObstacles)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
