// The backends timed to the same final cost: each gets the budget with which it ends within 1e-6 (relative)
// of f_best, the lower of the costs lm_sparse (second-order model, 1000 steps) and NLopt's L-BFGS (20,000
// evaluations) reach with their relative tolerances at 1e-12. For those two the budget is found by
// bisection over their step / evaluation caps: a capped run is the longer run cut short, so the budget b
// found ends at or below the target and b - 1 above it (where Eq. (15)'s multipliers switch, the cost can
// rise between caps, and an earlier crossing may exist). Ceres stops at the first iteration whose cost meets
// the target (an IterationCallback). The search is untimed and done once per backend and N; the timed run
// is the solve with that budget, from the initial path, as in bench_solvers.cpp.
//
// Counters: budget (lm: LM steps; nlopt: evaluations; Ceres: iterations), best_cost (f_best), final_cost,
// rel_diff_vs_best = (final_cost - f_best) / f_best, reached (1 when rel_diff_vs_best <= 1e-6; 0 when the
// budget ceiling did not get there, and then the run shown is the ceiling's).
#include <benchmark/benchmark.h>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>

#include "emma/kernel/robot.hpp"
#include "solver_instance.hpp"

#ifdef EMMA_WITH_CERES
#include "ceres_path_problem.hpp"
#endif

namespace {

using emma::bench::load_default_robot;
using emma::bench::SolverInstance;

constexpr double kEqualCost = 1e-6;   // relative distance to f_best that counts as the same cost
constexpr int kLmCeiling = 1000;      // LM steps
constexpr int kNloptCeiling = 20000;  // objective + gradient evaluations
constexpr int kCeresCeiling = 1000;   // Ceres iterations

// lm_sparse with its second-order model, or NLopt, with no tolerance that stops it before its budget.
std::unique_ptr<emma::Robot> budget_robot(const char* instance, int budget) {
  const std::string b = std::to_string(budget);
  if (std::string(instance) == "solver")
    return load_default_robot({{"solver", "second_order", "always"},
                               {"solver", "function_tolerance", "1e-12"},
                               {"solver", "max_iterations", b}});
  return load_default_robot(
      {{"nlopt", "ftol_rel", "1e-12"}, {"nlopt", "xtol_rel", "1e-12"}, {"nlopt", "max_evaluations", b}});
}

emma::SolverReport solve_once(const emma::Robot& owner, const char* instance, SolverInstance& problem) {
  problem.reset();
  const auto* solver = owner.find<emma::Solver>(instance);
  auto ws = solver->make_workspace(problem.problem);
  return solver->solve(problem.problem, *ws, nullptr);
}

int ceiling_of(const std::string& instance) {
  return instance == "solver" ? kLmCeiling : kNloptCeiling;
}

// The cost a budgeted backend reaches at its ceiling, per N (solved once, untimed): f_best's candidates and
// the bisection's upper end.
double ceiling_cost(const char* instance, int n) {
  static std::map<std::pair<std::string, int>, double> costs;
  const auto key = std::make_pair(std::string(instance), n);
  auto it = costs.find(key);
  if (it != costs.end()) return it->second;
  SolverInstance problem(n);
  return costs[key] = solve_once(*budget_robot(instance, ceiling_of(instance)), instance, problem).final_cost;
}

double best_cost(int n) {
  return std::min(ceiling_cost("solver", n), ceiling_cost("nlopt", n));
}

// The least budget in [1, ceiling] whose run ends at or below `target`, or the ceiling (whose cost is
// given: the run is not repeated).
int least_budget(const std::function<double(int)>& cost_with, int ceiling, double cost_at_ceiling,
                 double target) {
  if (cost_at_ceiling > target) return ceiling;
  int low = 0, high = ceiling;  // cost_with(low) > target (or low == 0), cost_with(high) <= target
  while (high - low > 1) {
    const int mid = low + (high - low) / 2;
    (cost_with(mid) <= target ? high : low) = mid;
  }
  return high;
}

void set_counters(benchmark::State& state, int budget, double final_cost, double best) {
  const double rel = (final_cost - best) / best;
  state.counters["budget"] = budget;
  state.counters["best_cost"] = best;
  state.counters["final_cost"] = final_cost;
  state.counters["rel_diff_vs_best"] = rel;
  state.counters["reached"] = rel <= kEqualCost ? 1 : 0;
}

void solve_to_best(benchmark::State& state, const char* instance) {
  const int n = static_cast<int>(state.range(0));
  const double best = best_cost(n);
  SolverInstance problem(n);
  static std::map<std::pair<std::string, int>, int> budgets;  // the benchmark calls this more than once
  const auto key = std::make_pair(std::string(instance), n);
  if (budgets.count(key) == 0)
    budgets[key] = least_budget(
        [&](int b) { return solve_once(*budget_robot(instance, b), instance, problem).final_cost; },
        ceiling_of(instance), ceiling_cost(instance, n), best * (1.0 + kEqualCost));
  const int budget = budgets[key];
  const std::unique_ptr<emma::Robot> owner = budget_robot(instance, budget);
  const emma::SolverReport report =
      emma::bench::time_solves(state, *owner->find<emma::Solver>(instance), problem);
  set_counters(state, budget, report.final_cost, best);
  state.SetLabel(report.stop_reason);
}

void BM_LmSparseEqualCost(benchmark::State& state) {
  solve_to_best(state, "solver");
}
BENCHMARK(BM_LmSparseEqualCost)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_NloptEqualCost(benchmark::State& state) {
  solve_to_best(state, "nlopt");
}
BENCHMARK(BM_NloptEqualCost)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);

#ifdef EMMA_WITH_CERES
// Stops Ceres once its cost (half of sum |r|^2) meets the target.
class StopAtCost final : public ceres::IterationCallback {
 public:
  explicit StopAtCost(double target_sum_of_squares) : target_(0.5 * target_sum_of_squares) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    return s.cost <= target_ ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }

 private:
  double target_;
};

void BM_CeresEqualCost(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const double best = best_cost(n);
  SolverInstance instance(n);
  emma::bench::CeresPath ceres_path(instance);
  StopAtCost stop(best * (1.0 + kEqualCost));
  ceres::Solver::Options options = emma::bench::ceres_options(kCeresCeiling);
  options.function_tolerance = 1e-15;  // the target stops it, else the ceiling
  options.gradient_tolerance = 0.0;
  options.parameter_tolerance = 0.0;
  options.callbacks.push_back(&stop);
  const ceres::Solver::Summary summary = ceres_path.time_solves(state, options);
  set_counters(state, static_cast<int>(summary.iterations.size()) - 1, 2.0 * summary.final_cost, best);
  state.SetLabel(summary.message.substr(0, summary.message.find('.')));
}
BENCHMARK(BM_CeresEqualCost)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);
#endif

}  // namespace
