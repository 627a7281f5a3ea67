// The ReDyn baseline's tick as the 1 kHz execution loop calls it: whole-body Jacobian, EE servo,
// manipulability gradient (six extra Jacobians), joint-limit dampers and the QP (DenseQp, 8 variables). In
// free space the EE rides on the chassis driving at 0.3 m/s; near obstacles the EE closes on a box and the
// hull backs towards a wall, so the distance dampers add rows (tests/data/good/redyn_obstacles.yaml). The
// chassis and the joints follow the commands exactly, so each tick sees the state its predecessor produced.
#include "whole_body_bench.hpp"

namespace {

using whole_body_bench::free_space;
using whole_body_bench::near_obstacles;
using whole_body_bench::waypoint;

void tick(benchmark::State& state, const emma::Robot& robot, const emma::Path& path, long restart) {
  whole_body_bench::tick(state, robot, "redyn", path, restart, 1e-3);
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
