// Plugin nlopt (Solver): the path problem as a smooth minimisation of f = sum |r|^2 by NLopt's L-BFGS
// (LD_LBFGS), over a chart around a saved state x0: f(delta) = f(x0 (+) delta). L-BFGS sees a flat vector
// space, so each round re-charts at the current state; rounds also carry the outer (Eq. 15) multiplier
// update, which changes f, so they repeat until one no longer pays.
//
// The C API rather than nlopt.hpp: nothing may throw out of solve(), and the objective is called from C code
// that an exception must never cross. README.md beside this file: the parameters.
#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "emma/param_spec.hpp"
#include "emma/plugin_export.hpp"
#include "emma/solver.hpp"

namespace emma {
namespace {

const ParamSpec kParams[] = {
    int_param("vector_storage", "10", "", "L-BFGS memory: number of past steps and gradient changes kept")
        .range(1, 1000),
    real_param("xtol_rel", "1e-8", "",
               "a round stops when a step changes every chart coordinate by less than this fraction of it "
               "(relative, so free of the m / rad units of the coordinates)")
        .range(0.0, 1.0),
    real_param("ftol_rel", "1e-8", "",
               "a round stops when a step changes f by less than this fraction of f; the solve stops when a "
               "whole round reduces f by no more than this fraction")
        .range(0.0, 1.0),
    int_param("max_evaluations", "5000", "",
              "budget of objective + gradient evaluations, all rounds together")
        .range(1, 1e9),
    int_param("max_rounds", "20", "",
              "most rounds of (multiplier update, re-chart at the current state, L-BFGS)")
        .range(1, 10000),
};

struct OptDeleter {
  void operator()(nlopt_opt opt) const noexcept { nlopt_destroy(opt); }
};

struct NloptWorkspace final : Workspace {
  std::unique_ptr<nlopt_opt_s, OptDeleter> opt;
  std::vector<ResidualBlockShape> shapes;   // the structure this workspace was made for
  std::vector<double> y;                    // NLopt's x: the chart coordinates divided by `scale`
  std::vector<double> scale;                // Jacobi scaling of the round: 1 / sqrt(diag(J^T J)) at x0
  std::vector<double> delta, best_delta;    // chart coordinates (scale * y), and the best point tried
  std::vector<double> residuals, jacobian;  // one residual block, sized for the largest
  // State of the current solve, read by the objective callback.
  LeastSquaresProblem* problem = nullptr;
  double best_cost = 0.0;
  int evaluations = 0;
  Status failure = Status::kOk;
};

int variable_count(const LeastSquaresProblem& p) {
  return p.block_count() * p.block_dim();
}

bool same_shape(const ResidualBlockShape& a, const ResidualBlockShape& b) {
  return a.rows == b.rows && a.first_block == b.first_block && a.block_span == b.block_span;
}

bool fits(const NloptWorkspace& ws, const LeastSquaresProblem& p) {
  if (variable_count(p) != static_cast<int>(ws.delta.size()) ||
      p.residual_block_count() != static_cast<int>(ws.shapes.size())) {
    return false;
  }
  for (std::size_t r = 0; r < ws.shapes.size(); ++r) {
    if (!same_shape(p.residual_block(static_cast<int>(r)), ws.shapes[r])) return false;
  }
  return true;
}

// f at the problem's current state. With `gradient`, also d f / d delta there, `delta` being the chart
// coordinates of that state around the saved x0.
Status evaluate_cost(NloptWorkspace& ws, const double* delta, double* gradient, double& cost) {
  LeastSquaresProblem& p = *ws.problem;
  const int dim = p.block_dim();
  const int n = static_cast<int>(ws.delta.size());
  if (gradient != nullptr) std::fill(gradient, gradient + n, 0.0);
  cost = 0.0;
  for (std::size_t r = 0; r < ws.shapes.size(); ++r) {
    const ResidualBlockShape& s = ws.shapes[r];
    const Status status = p.evaluate(static_cast<int>(r), ws.residuals.data(),
                                     gradient != nullptr ? ws.jacobian.data() : nullptr, nullptr);
    if (status != Status::kOk) return status;
    const Eigen::Map<const Eigen::VectorXd> res(ws.residuals.data(), s.rows);
    cost += res.squaredNorm();
    if (gradient != nullptr) {
      const int cols = s.block_span * dim;
      const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> jac(
          ws.jacobian.data(), s.rows, cols);
      Eigen::Map<Eigen::VectorXd>(gradient + s.first_block * dim, cols).noalias() +=
          2.0 * jac.transpose() * res;
    }
  }
  if (!std::isfinite(cost)) return Status::kDiverged;
  if (gradient != nullptr) {
    p.chart_gradient(delta, gradient);
    // Masked after the chart, not before: retract() ignores fixed components, so f does not depend on them
    // (their derivative is 0), while a free rotation component can still move the state along a fixed
    // tangent direction, so the fixed entries of the tangent gradient belong in the chart product.
    const std::uint8_t* mask = p.free_mask();
    for (int i = 0; i < n; ++i) {
      if (mask[i] == 0) gradient[i] = 0.0;
    }
  }
  return Status::kOk;
}

// NLopt's objective: f(x0 (+) delta). Called from C, so nothing escapes it; a failed evaluation stops the
// round (NLopt has no notion of an evaluation error) and the solve reports it.
double objective(unsigned n, const double* y, double* gradient, void* data) {
  auto& ws = *static_cast<NloptWorkspace*>(data);
  if (ws.failure == Status::kOk) {
    try {
      for (unsigned i = 0; i < n; ++i) ws.delta[i] = ws.scale[i] * y[i];
      ws.problem->restore_state();
      ws.problem->retract(ws.delta.data());
      double cost = 0.0;
      ++ws.evaluations;
      ws.failure = evaluate_cost(ws, ws.delta.data(), gradient, cost);
      if (ws.failure == Status::kOk) {
        if (gradient != nullptr)
          for (unsigned i = 0; i < n; ++i) gradient[i] *= ws.scale[i];  // d f / d y
        // Tracked here rather than trusting NLopt's final x: on a forced stop that is the failed trial point.
        if (cost < ws.best_cost) {
          ws.best_cost = cost;
          std::copy(ws.delta.begin(), ws.delta.end(), ws.best_delta.begin());
        }
        return cost;
      }
    } catch (...) {
      ws.failure = Status::kInternalError;
    }
    nlopt_force_stop(ws.opt.get());
  }
  if (gradient != nullptr) std::fill(gradient, gradient + n, 0.0);
  return HUGE_VAL;
}

// At the round's start, in one pass over the residual blocks: f, and the Jacobi scaling. The path problem
// mixes metres, radians and weights from 1e2 to 1e7 in the curvature, and L-BFGS on the raw chart fails its
// first line searches (NLopt's Luksan line search on badly scaled problems, stevengj/nlopt#40). In y = delta
// / scale the diagonal of J^T J is 1.
Status start_round(NloptWorkspace& ws, double& cost) {
  LeastSquaresProblem& p = *ws.problem;
  const int dim = p.block_dim();
  std::fill(ws.scale.begin(), ws.scale.end(), 0.0);
  cost = 0.0;
  for (std::size_t r = 0; r < ws.shapes.size(); ++r) {
    const ResidualBlockShape& s = ws.shapes[r];
    const Status status = p.evaluate(static_cast<int>(r), ws.residuals.data(), ws.jacobian.data(), nullptr);
    if (status != Status::kOk) return status;
    cost += Eigen::Map<const Eigen::VectorXd>(ws.residuals.data(), s.rows).squaredNorm();
    const int cols = s.block_span * dim;
    for (int c = 0; c < cols; ++c)
      for (int k = 0; k < s.rows; ++k) {
        const double j = ws.jacobian[k * cols + c];
        ws.scale[s.first_block * dim + c] += j * j;
      }
  }
  if (!std::isfinite(cost)) return Status::kDiverged;
  double largest = 0.0;
  for (double d : ws.scale) largest = std::max(largest, d);
  for (double& d : ws.scale) d = 1.0 / std::sqrt(std::max(d, 1e-12 * largest + 1e-300));
  return Status::kOk;
}

const char* reason(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS:
      return "gradient tolerance";  // LD_LBFGS returns plain success when its gradient test passes
    case NLOPT_STOPVAL_REACHED:
      return "stop value";
    case NLOPT_FTOL_REACHED:
      return "function tolerance";
    case NLOPT_XTOL_REACHED:
      return "step tolerance";
    case NLOPT_MAXEVAL_REACHED:
      return "max evaluations";
    case NLOPT_MAXTIME_REACHED:
      return "max time";
    case NLOPT_ROUNDOFF_LIMITED:
      return "roundoff limited";
    case NLOPT_FORCED_STOP:
      return "evaluation failed";  // the only reason this solver forces a stop
    case NLOPT_FAILURE:
      return "line search failed";
    case NLOPT_INVALID_ARGS:
      return "invalid arguments";
    case NLOPT_OUT_OF_MEMORY:
      return "out of memory";
    default:
      return "nlopt error";
  }
}

// Whether a round that ended so may be followed by another: it stopped on a tolerance or because L-BFGS
// could not go on from its own history, which a fresh chart (and memory) may still improve on.
bool may_continue(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED:
    case NLOPT_ROUNDOFF_LIMITED:
    case NLOPT_FAILURE:
      return true;
    default:
      return false;
  }
}

// The solve's status when the round that ended so is the last one.
Status status_of(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED:
    case NLOPT_ROUNDOFF_LIMITED:  // NLopt: the result is usually still useful; a fresh round found no more
      return Status::kOk;
    case NLOPT_MAXEVAL_REACHED:
    case NLOPT_MAXTIME_REACHED:
    case NLOPT_FAILURE:  // even a fresh round could not get down the gradient: most likely a wrong gradient
      return Status::kNotConverged;
    default:
      return Status::kInternalError;
  }
}

class NloptSolver final : public Solver {
 public:
  explicit NloptSolver(const PluginContext& c) {
    const ParameterSet& p = c.parameters();
    vector_storage_ = static_cast<unsigned>(p.get_int("vector_storage"));
    xtol_rel_ = p.get_double("xtol_rel");
    ftol_rel_ = p.get_double("ftol_rel");
    max_evaluations_ = static_cast<int>(p.get_int("max_evaluations"));
    max_rounds_ = static_cast<int>(p.get_int("max_rounds"));
  }

  std::unique_ptr<Workspace> make_workspace(const LeastSquaresProblem& problem) const override {
    const int n = variable_count(problem);
    const int dim = problem.block_dim();
    if (problem.block_count() <= 0 || dim <= 0)
      throw std::invalid_argument("nlopt: the problem has no variables");
    auto ws = std::make_unique<NloptWorkspace>();
    std::size_t max_rows = 0, max_jacobian = 0;
    for (int r = 0; r < problem.residual_block_count(); ++r) {
      const ResidualBlockShape s = problem.residual_block(r);
      if (s.rows < 0 || s.block_span < 1 || s.first_block < 0 ||
          s.first_block + s.block_span > problem.block_count())
        throw std::invalid_argument("nlopt: residual block " + std::to_string(r) +
                                    " reads blocks outside the path");
      ws->shapes.push_back(s);
      max_rows = std::max<std::size_t>(max_rows, s.rows);
      max_jacobian =
          std::max<std::size_t>(max_jacobian, static_cast<std::size_t>(s.rows) * s.block_span * dim);
    }
    ws->delta.assign(n, 0.0);
    ws->best_delta.assign(n, 0.0);
    ws->y.assign(n, 0.0);
    ws->scale.assign(n, 1.0);
    ws->residuals.assign(max_rows, 0.0);
    ws->jacobian.assign(max_jacobian, 0.0);
    // The optimiser lives in the workspace, so a solve only points it at the problem.
    ws->opt.reset(nlopt_create(NLOPT_LD_LBFGS, static_cast<unsigned>(n)));
    if (!ws->opt) throw std::bad_alloc();
    nlopt_opt opt = ws->opt.get();
    if (nlopt_set_xtol_rel(opt, xtol_rel_) < 0 || nlopt_set_ftol_rel(opt, ftol_rel_) < 0 ||
        nlopt_set_vector_storage(opt, vector_storage_) < 0 ||
        nlopt_set_min_objective(opt, &objective, ws.get()) < 0) {
      const char* message = nlopt_get_errmsg(opt);
      throw std::runtime_error(std::string("nlopt: cannot configure LD_LBFGS: ") +
                               (message != nullptr ? message : "invalid setting"));
    }
    return ws;
  }

  SolverReport solve(LeastSquaresProblem& problem, Workspace& workspace,
                     const SolverReport* /*warm_start*/) const noexcept override {
    const auto start = std::chrono::steady_clock::now();
    SolverReport report;
    report.initial_cost = report.final_cost = std::numeric_limits<double>::quiet_NaN();
    try {
      run(problem, static_cast<NloptWorkspace&>(workspace), report);
    } catch (...) {
      report.status = Status::kInternalError;
      report.stop_reason = "exception";
    }
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
  }

 private:
  // report.iterations counts objective + gradient evaluations over all rounds (the unit of
  // max_evaluations), not rounds and not L-BFGS iterations (each of those takes one or more evaluations).
  void run(LeastSquaresProblem& problem, NloptWorkspace& ws, SolverReport& report) const {
    if (!fits(ws, problem)) {
      report.status = Status::kInvalidInput;
      report.stop_reason = "workspace does not fit the problem";
      return;
    }
    ws.problem = &problem;
    ws.evaluations = 0;
    ws.failure = Status::kOk;
    nlopt_opt opt = ws.opt.get();
    for (int round = 0; round < max_rounds_; ++round) {
      const int budget = max_evaluations_ - ws.evaluations;
      if (budget <= 0) {
        report.status = Status::kNotConverged;
        report.stop_reason = reason(NLOPT_MAXEVAL_REACHED);
        return;
      }
      problem.prepare_iteration();
      problem.save_state();
      // f at the round's start, under the multipliers just set: the reference for the round's progress (and,
      // in the first round, the initial cost the report gives).
      double start_cost = 0.0;
      ws.failure = start_round(ws, start_cost);
      if (ws.failure != Status::kOk) {
        report.status = ws.failure;
        report.stop_reason = reason(NLOPT_FORCED_STOP);
        return;
      }
      if (round == 0) report.initial_cost = start_cost;
      ws.best_cost = start_cost;
      std::fill(ws.best_delta.begin(), ws.best_delta.end(), 0.0);
      std::fill(ws.y.begin(), ws.y.end(), 0.0);
      nlopt_set_maxeval(opt, budget);
      double minimum = 0.0;
      const nlopt_result result = nlopt_optimize(opt, ws.y.data(), &minimum);
      problem.restore_state();
      problem.retract(ws.best_delta.data());
      report.final_cost = ws.best_cost;
      report.iterations = ws.evaluations;
      if (ws.failure != Status::kOk) {
        report.status = ws.failure;
        // Not reason(result): after a forced stop inside a line search NLopt may report a plain failure.
        report.stop_reason = reason(NLOPT_FORCED_STOP);
        return;
      }
      report.stop_reason = reason(result);
      const bool stalled = start_cost - ws.best_cost <= ftol_rel_ * start_cost;
      if (stalled || !may_continue(result)) {
        report.status = status_of(result);
        return;
      }
    }
    report.status = Status::kNotConverged;
    report.stop_reason = "max rounds";
  }

  unsigned vector_storage_ = 10;
  double xtol_rel_ = 1e-8;
  double ftol_rel_ = 1e-8;
  int max_evaluations_ = 5000;
  int max_rounds_ = 20;
};

const PluginDescriptor kPlugins[] = {describe<NloptSolver>(
    "nlopt",
    "L-BFGS (NLopt LD_LBFGS) on sum |r|^2 over a chart at the current path, re-charted each round after the "
    "Eq. (15) multiplier update",
    kParams)};

}  // namespace
}  // namespace emma

EMMA_PLUGIN_LIBRARY("0.1.0", emma::kPlugins)
