// The path problem's backends on the same residuals: lm_sparse (the default, banded Cholesky LM), NLopt's
// L-BFGS, and Ceres' LM with a sparse normal-equations Cholesky as the reference. Every iteration solves the
// same wavy path from scratch; resetting the path (and Ceres' parameters) is not timed.
//
// Counters: iterations (lm_sparse: LM steps, accepted or rejected; Ceres: the same, its iterations after the
// initial point; nlopt: objective + gradient evaluations), final_cost as sum |r|^2 (emma/solver.hpp; Ceres'
// own cost is half that), and rel_diff_vs_lm = (final_cost - lm's) / lm's at the same N, lm's being that of
// lm_sparse with its second-order model (BM_LmSparseSecondOrder), the lowest.
//
// The Ceres wrapping is in ceres_path_problem.hpp.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "emma/kernel/path_problem.hpp"
#include "emma/kernel/robot.hpp"
#include "emma/sdk/math/so3.hpp"
#include "path_problems.hpp"

#ifdef EMMA_WITH_CERES
#include "ceres_path_problem.hpp"
#endif

namespace {

using emma::kWaypointTangentDim;

// The time step between waypoints, as the planner tests use it.
constexpr double kDt = 0.3;

const emma::Robot& robot() {
  static const std::unique_ptr<emma::Robot> r =
      emma::Robot::load(EMMA_SOURCE_DIR "/robots/raigor_ur5e/manifest.yaml");
  return *r;
}

// The same manifest with lm_sparse's second-order model on (`second_order: always`) and NLopt run until its
// relative changes fall below 1e-12: the backends that reach the lowest cost, for comparing at equal cost.
const emma::Robot& converged_robot() {
  static const std::unique_ptr<emma::Robot> r = [] {
    emma::RobotLoadOptions o;
    const auto set = [&](const char* instance, const char* key, const char* yaml) {
      o.overrides.emplace_back(instance,
                               emma::RawParameter{key, yaml, std::string(instance) + "." + key, {}});
    };
    set("solver", "second_order", "always");
    set("nlopt", "ftol_rel", "1e-12");
    set("nlopt", "xtol_rel", "1e-12");
    return emma::Robot::load(EMMA_SOURCE_DIR "/robots/raigor_ur5e/manifest.yaml", o);
  }();
  return *r;
}

// One problem size: the initial path, the path being optimised and the problem over it. The problem keeps a
// reference to `path`, so the instance is not copied or moved once built.
struct Instance {
  explicit Instance(int n)
      : initial(emma::bench::wavy_path(robot().model(), n)),
        path(initial),
        problem(path, emma::bench::smooth_terms(robot()),
                emma::PathProblemOptions{kDt, nullptr, true, true}) {}
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;

  // Back to the initial path without reallocating (same size, so `problem`'s reference stays valid).
  void reset() {
    for (std::size_t i = 0; i < path.size(); ++i) {
      path[i].ee = initial[i].ee;
      path[i].base = initial[i].base;
    }
  }

  emma::Path initial;
  emma::Path path;
  emma::PathProblem problem;
};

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
  Instance instance(n);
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
  Instance instance(n);
  const auto* solver = owner.find<emma::Solver>(instance_name);
  auto ws = solver->make_workspace(instance.problem);  // reused across solves, as in replanning
  emma::SolverReport report;
  for (auto _ : state) {
    state.PauseTiming();
    instance.reset();
    state.ResumeTiming();
    report = solver->solve(instance.problem, *ws, nullptr);
    // Not DoNotOptimize(report.final_cost): with GCC, benchmark 1.7's DoNotOptimize on a double lvalue can
    // write garbage back into it (google/benchmark#903), which it did here.
    benchmark::ClobberMemory();
  }
  set_counters(state, report.iterations, report.final_cost);
  state.SetLabel(report.stop_reason);
}

void BM_LmSparse(benchmark::State& state) {
  solve_with(state, robot(), "solver");
}
BENCHMARK(BM_LmSparse)->Apply(all_sizes)->Unit(benchmark::kMillisecond);

void BM_LmSparseSecondOrder(benchmark::State& state) {
  solve_with(state, converged_robot(), "solver");
}
BENCHMARK(BM_LmSparseSecondOrder)->Apply(all_sizes)->Unit(benchmark::kMillisecond);

void BM_Nlopt(benchmark::State& state) {
  solve_with(state, robot(), "nlopt");
}
BENCHMARK(BM_Nlopt)->Apply(all_sizes)->Unit(benchmark::kMillisecond);

// NLopt until its relative changes are below 1e-12: where it ends when it is not stopped early.
void BM_NloptToCost(benchmark::State& state) {
  solve_with(state, converged_robot(), "nlopt");
}
BENCHMARK(BM_NloptToCost)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);

#ifdef EMMA_WITH_CERES
using emma::bench::kAmbient;
using emma::bench::PrepareCallback;
using emma::bench::ResidualBlockCost;
using emma::bench::to_ambient;
using emma::bench::WaypointManifold;

ceres::Solver::Options ceres_options(int max_iterations) {
  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  o.sparse_linear_algebra_library_type = ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)
                                             ? ceres::SUITE_SPARSE
                                             : ceres::EIGEN_SPARSE;
  o.num_threads = 1;
  // lm_sparse's defaults (plugins/lm_sparse/lm_sparse.cpp): 100 steps (BM_Ceres), relative cost decrease
  // 1e-8, max |J^T r| 1e-10 (the same number under either cost convention: Ceres' 1/2 cancels the 2 of ours),
  // steps 1e-10 (Ceres' test is relative to |x| + tol), initial damping 1e-4 = 1 / radius, damping up to
  // 1e16. The LM diagonal is clamped to [1e-6, 1e32] in both (Ceres' defaults).
  o.max_num_iterations = max_iterations;
  o.function_tolerance = 1e-8;
  o.gradient_tolerance = 1e-10;
  o.parameter_tolerance = 1e-10;
  o.initial_trust_region_radius = 1e4;
  o.min_trust_region_radius = 1e-16;
  o.minimizer_progress_to_stdout = false;
  o.logging_type = ceres::SILENT;
  return o;
}

// Ceres on the instance of size state.range(0), stopping after at most `max_iterations` LM steps.
void solve_with_ceres(benchmark::State& state, int max_iterations) {
  const int n = static_cast<int>(state.range(0));
  Instance instance(n);
  std::vector<double> parameters(static_cast<std::size_t>(n) * kAmbient);
  PrepareCallback callback(instance.problem, instance.path, parameters);
  ceres::Problem::Options po;
  po.evaluation_callback = &callback;
  ceres::Problem problem(po);  // owns the cost functions and manifolds
  const std::uint8_t* free = instance.problem.free_mask();
  for (int i = 0; i < n; ++i) {
    double* block = parameters.data() + static_cast<std::size_t>(i) * kAmbient;
    problem.AddParameterBlock(block, kAmbient);
    const std::uint8_t* f = free + static_cast<std::ptrdiff_t>(i) * kWaypointTangentDim;
    int free_count = 0;
    for (int c = 0; c < kWaypointTangentDim; ++c) free_count += f[c] ? 1 : 0;
    if (free_count == 0) {
      problem.SetParameterBlockConstant(block);
    } else {
      problem.SetManifold(block, new WaypointManifold(f));
    }
  }
  std::vector<double*> blocks;
  for (int r = 0; r < instance.problem.residual_block_count(); ++r) {
    const emma::ResidualBlockShape s = instance.problem.residual_block(r);
    blocks.clear();
    for (int k = 0; k < s.block_span; ++k)
      blocks.push_back(parameters.data() + static_cast<std::size_t>(s.first_block + k) * kAmbient);
    problem.AddResidualBlock(new ResidualBlockCost(instance.problem, instance.path, r), nullptr, blocks);
  }
  const ceres::Solver::Options options = ceres_options(max_iterations);
  ceres::Solver::Summary summary;
  for (auto _ : state) {
    state.PauseTiming();
    instance.reset();
    for (int i = 0; i < n; ++i)
      to_ambient(instance.initial[i], parameters.data() + static_cast<std::size_t>(i) * kAmbient);
    state.ResumeTiming();
    ceres::Solve(options, &problem, &summary);
    benchmark::ClobberMemory();
  }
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
