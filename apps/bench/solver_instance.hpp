// What bench_solvers' benchmarks share: the default manifest (as is or with parameter overrides) and one
// problem instance per path size, the wavy path of path_problems.hpp under the manifest's smooth terms.
#pragma once

#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "emma/kernel/path_problem.hpp"
#include "emma/kernel/robot.hpp"
#include "emma/solver.hpp"
#include "path_problems.hpp"

namespace emma::bench {

// The time step between waypoints, as the planner tests use it.
constexpr double kSolverBenchDt = 0.3;

// One override of a plugin parameter: instance, key, YAML value.
struct Override {
  std::string instance, key, yaml;
};

inline std::unique_ptr<Robot> load_default_robot(const std::vector<Override>& overrides = {}) {
  RobotLoadOptions o;
  for (const Override& v : overrides)
    o.overrides.emplace_back(v.instance, RawParameter{v.key, v.yaml, v.instance + "." + v.key, {}});
  return Robot::load(EMMA_SOURCE_DIR "/robots/raigor_ur5e/manifest.yaml", o);
}

inline const Robot& default_robot() {
  static const std::unique_ptr<Robot> r = load_default_robot();
  return *r;
}

// One problem size: the initial path, the path being optimised and the problem over it. The problem keeps a
// reference to `path`, so the instance is not copied or moved once built.
struct SolverInstance {
  explicit SolverInstance(int n)
      : initial(wavy_path(default_robot().model(), n)),
        path(initial),
        problem(path, smooth_terms(default_robot()),
                PathProblemOptions{kSolverBenchDt, nullptr, true, true}) {}
  SolverInstance(const SolverInstance&) = delete;
  SolverInstance& operator=(const SolverInstance&) = delete;

  // Back to the initial path without reallocating (same size, so `problem`'s reference stays valid).
  void reset() {
    for (std::size_t i = 0; i < path.size(); ++i) {
      path[i].ee = initial[i].ee;
      path[i].base = initial[i].base;
    }
  }

  Path initial;
  Path path;
  PathProblem problem;
};

// The benchmark's timed loop: `solver` solves `instance` from its initial path (the reset untimed), with one
// workspace reused across solves as in replanning. Returns the last solve's report.
inline SolverReport time_solves(benchmark::State& state, const Solver& solver, SolverInstance& instance) {
  auto ws = solver.make_workspace(instance.problem);
  SolverReport report;
  for (auto _ : state) {
    state.PauseTiming();
    instance.reset();
    state.ResumeTiming();
    report = solver.solve(instance.problem, *ws, nullptr);
    // Not DoNotOptimize(report.final_cost): with GCC, benchmark 1.7's DoNotOptimize on a double lvalue can
    // write garbage back into it (google/benchmark#903).
    benchmark::ClobberMemory();
  }
  return report;
}

}  // namespace emma::bench
