// The GP baseline's solve (a whole-body kinematic MPC: horizon 10 x 0.1 s, 80 inputs, two Gauss-Newton
// iterations, each a roll-out, FK and Jacobians at the 10 steps, the condensed normal equations and a DenseQp
// solve) as the execution loop calls it at rate_hz: every benchmark iteration is one tick 10 ms after the
// last, so every tick solves. In free space the EE rides on the chassis driving at 0.3 m/s; near obstacles
// the EE reference runs into a box and the chassis' reference backs towards a wall, so the soft obstacle
// cost adds rows (tests/data/good/redyn_obstacles.yaml).
#include "whole_body_bench.hpp"

namespace {

using whole_body_bench::waypoint;

constexpr double kSolvePeriod = 0.01;  // s: the manifest's rate_hz 100

// The chassis drives at 0.3 m/s carrying the EE (arm still), for 20 s at a time.
void BM_GpSolveFreeSpace(benchmark::State& state) {
  const emma::RobotModel& model = whole_body_bench::free_space().model();
  const emma::Path path = {waypoint(model, 0.0, 0.0, 0.0), waypoint(model, 20.0, 6.0, 6.0)};
  whole_body_bench::tick(state, whole_body_bench::free_space(), "gp", path, 2000, kSolvePeriod, true);
}
// The EE reference runs 0.4 m ahead, 0.12 m into the box, and the chassis' reference backs 0.4 m towards the
// wall behind it over 2 s, 4 s at a time.
void BM_GpSolveNearObstacles(benchmark::State& state) {
  const emma::RobotModel& model = whole_body_bench::near_obstacles().model();
  const emma::Path path = {waypoint(model, 0.0, 0.0, 0.0), waypoint(model, 2.0, -0.4, 0.4),
                           waypoint(model, 4.0, -0.4, 0.4)};
  whole_body_bench::tick(state, whole_body_bench::near_obstacles(), "gp", path, 400, kSolvePeriod, true);
}
BENCHMARK(BM_GpSolveFreeSpace)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_GpSolveNearObstacles)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
