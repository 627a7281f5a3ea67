// The path problem's backends on the same residuals: lm_sparse (the default, banded Cholesky LM), NLopt's
// L-BFGS, and Ceres' LM with a sparse normal-equations Cholesky as the reference. Every iteration solves the
// same wavy path from scratch; resetting the path (and Ceres' parameters) is not timed.
//
// Counters: iterations (lm_sparse: LM steps, accepted or rejected; Ceres: the same, its iterations after the
// initial point; nlopt: objective + gradient evaluations), final_cost as sum |r|^2 (emma/solver.hpp; Ceres'
// own cost is half that), and rel_diff_vs_lm = (final_cost - lm's) / lm's at the same N, lm's being that of
// lm_sparse with its second-order model (BM_LmSparseSecondOrder) at its default tolerance. Each backend stops
// on its own criteria here; bench_solvers_equal_cost.cpp, in the same binary, times them to the same cost.
//
// The Ceres wrapping is in ceres_path_problem.hpp.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "emma/kernel/path_problem.hpp"
#include "emma/kernel/robot.hpp"
#include "path_problems.hpp"

#ifdef EMMA_WITH_CERES
#include "ceres_path_problem.hpp"
#endif

namespace {

using emma::bench::default_robot;
using emma::bench::SolverInstance;

// The same manifest with lm_sparse's second-order model on (`second_order: always`) and NLopt run until its
// relative changes fall below 1e-12: the backends that reach the lowest cost, for comparing at equal cost.
const emma::Robot& converged_robot() {
  static const std::unique_ptr<emma::Robot> r = emma::bench::load_default_robot(
      {{"solver", "second_order", "always"}, {"nlopt", "ftol_rel", "1e-12"}, {"nlopt", "xtol_rel", "1e-12"}});
  return *r;
}

// The path sizes (waypoints) every backend is run at.
void all_sizes(benchmark::internal::Benchmark* b) {
  for (int n : {100, 200, 500, 1000, 2000, 5000, 10000}) b->Arg(n);
}

// The final cost per N of lm_sparse with its second-order model (the lowest any backend reaches here), the
// reference of every rel_diff_vs_lm counter: solved once, untimed.
std::map<int, double>& lm_costs() {
  static std::map<int, double> costs;
  return costs;
}

double lm_reference(int n) {
  auto it = lm_costs().find(n);
  if (it != lm_costs().end()) return it->second;
  SolverInstance instance(n);
  const auto* lm = converged_robot().find<emma::Solver>("solver");
  auto ws = lm->make_workspace(instance.problem);
  const emma::SolverReport report = lm->solve(instance.problem, *ws, nullptr);
  return lm_costs()[n] = report.final_cost;
}

void set_counters(benchmark::State& state, int iterations, double final_cost) {
  state.counters["iterations"] = iterations;
  state.counters["final_cost"] = final_cost;
  const double lm = lm_reference(static_cast<int>(state.range(0)));
  state.counters["rel_diff_vs_lm"] = (final_cost - lm) / lm;
}

// A Solver plugin of `owner`'s manifest: lm_sparse ("solver") or NLopt ("nlopt").
void solve_with(benchmark::State& state, const emma::Robot& owner, const char* instance_name) {
  const int n = static_cast<int>(state.range(0));
  SolverInstance instance(n);
  const emma::SolverReport report =
      emma::bench::time_solves(state, *owner.find<emma::Solver>(instance_name), instance);
  set_counters(state, report.iterations, report.final_cost);
  state.SetLabel(report.stop_reason);
}

void BM_LmSparse(benchmark::State& state) {
  solve_with(state, default_robot(), "solver");
}
BENCHMARK(BM_LmSparse)->Apply(all_sizes)->Unit(benchmark::kMillisecond);

void BM_LmSparseSecondOrder(benchmark::State& state) {
  solve_with(state, converged_robot(), "solver");
}
BENCHMARK(BM_LmSparseSecondOrder)->Apply(all_sizes)->Unit(benchmark::kMillisecond);

void BM_Nlopt(benchmark::State& state) {
  solve_with(state, default_robot(), "nlopt");
}
BENCHMARK(BM_Nlopt)->Apply(all_sizes)->Unit(benchmark::kMillisecond);

// NLopt until its relative changes are below 1e-12: where it ends when it is not stopped early.
void BM_NloptToCost(benchmark::State& state) {
  solve_with(state, converged_robot(), "nlopt");
}
BENCHMARK(BM_NloptToCost)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);

#ifdef EMMA_WITH_CERES
// Ceres on the instance of size state.range(0), stopping after at most `max_iterations` LM steps.
void solve_with_ceres(benchmark::State& state, int max_iterations) {
  SolverInstance instance(static_cast<int>(state.range(0)));
  emma::bench::CeresPath ceres_path(instance);
  const ceres::Solver::Options options = emma::bench::ceres_options(max_iterations);
  const ceres::Solver::Summary summary = ceres_path.time_solves(state, options);
  // Ceres minimises 1/2 sum |r|^2; its iteration list starts with the initial point, not a step.
  set_counters(state, static_cast<int>(summary.iterations.size()) - 1, 2.0 * summary.final_cost);
  state.counters["minimizer_ms"] = 1e3 * summary.minimizer_time_in_seconds;
  // "Function tolerance reached", "Maximum number of iterations reached", ...: the message's first sentence.
  state.SetLabel(summary.message.substr(0, summary.message.find('.')));
}

void BM_Ceres(benchmark::State& state) {
  solve_with_ceres(state, 100);
}
BENCHMARK(BM_Ceres)->Apply(all_sizes)->Unit(benchmark::kMillisecond);

// With lm_sparse's 100-step budget Ceres mostly stops on it; this is how many steps it takes to meet the same
// function tolerance, and where it then ends.
void BM_CeresToTolerance(benchmark::State& state) {
  solve_with_ceres(state, 1000);
}
BENCHMARK(BM_CeresToTolerance)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);
#endif

}  // namespace

BENCHMARK_MAIN();
