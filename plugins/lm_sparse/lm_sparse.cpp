// Plugin lm_sparse (Solver): Levenberg-Marquardt for the block-banded path problem (paper Sec. III-A: the
// decomposed states keep the Hessian sparse, as in square-root SAM). A residual block reads `span`
// consecutive waypoints, so J^T J is banded with half-bandwidth dim * (max span) - 1; the damped normal
// equations are solved by a banded Cholesky factorisation, O(N) per iteration.
//
// Minimises f = sum |r|^2 (emma/solver.hpp). The model's Hessian is Gauss-Newton's J^T J plus, for blocks
// that give it and where `second_order` asks for it, their own curvature (LeastSquaresProblem::evaluate):
// that of large-residual terms such as Eq. (8)'s 1/m_p, which J^T J misses. Damping: Marquardt's diagonal
// scaling D = diag(H), clamped, with Nielsen's update of mu from the gain ratio rho; a warm start takes the
// previous solve's mu. Before every iteration the problem's prepare_iteration() runs at the accepted state
// (the Eq. 15 multiplier update).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "emma/param_spec.hpp"
#include "emma/plugin_export.hpp"
#include "emma/solver.hpp"

namespace emma {
namespace {

const char* const kSecondOrderModes[] = {"never", "warm", "always", nullptr};

const ParamSpec kParams[] = {
    int_param("max_iterations", "100", "", "accepted-or-rejected LM steps").range(1, 100000),
    real_param("function_tolerance", "1e-6", "",
               "stop when an accepted step lowers the cost by less than this fraction")
        .range(0.0, 1.0),
    real_param("gradient_tolerance", "1e-10", "", "stop when max |J^T r| is below this").range(0.0, 1e6),
    real_param("step_tolerance", "1e-10", "m, rad", "stop when no component of a step is larger than this")
        .range(0.0, 1.0),
    real_param("initial_damping", "1e-4", "", "mu at the start, relative to diag(J^T J)").range(1e-16, 1e16),
    real_param("max_damping", "1e16", "", "give up when mu grows beyond this (no descent found)")
        .range(1.0, 1e32),
    string_param("second_order", "warm",
                 "when the curvature of the terms that give it is added to J^T J: never (Gauss-Newton), warm "
                 "(solves that continue a previous one: replans), always")
        .choices(kSecondOrderModes),
    int_param("gauss_newton_steps", "0", "",
              "with second_order: always, the first this many iterations (steps tried) of a solve that "
              "continues no previous one (each Algorithm 1 round of a plan) use Gauss-Newton's model")
        .range(0, 100000),
};

// Scaling floor/ceiling of D = diag(J^T J), as Ceres clamps its LM diagonal.
constexpr double kMinDiagonal = 1e-6;
constexpr double kMaxDiagonal = 1e32;

struct LmWorkspace final : Workspace {
  int n = 0;                    // unknowns
  int band = 0;                 // half-bandwidth b: H(i, j) == 0 for |i - j| > b
  int used_band = 0;            // the half-bandwidth the non-zero Jacobian columns give (<= band)
  std::vector<double> hessian;  // lower band, row i holds H(i, i-b .. i) at [i * (b+1) + (j - i + b)]
  std::vector<double> factor;   // the damped copy, overwritten by its Cholesky factor
  std::vector<double> gradient, delta, diagonal, inverse_diagonal;
  std::vector<double> column_scratch;       // one column of the factor below the diagonal
  std::vector<double> residuals, jacobian;  // one residual block
  std::vector<double> curvature;            // its own curvature, (span * dim)^2
  std::vector<double> columns;              // its non-zero Jacobian columns, transposed
  std::vector<int> column_index;
};

class LmSparse final : public Solver {
 public:
  explicit LmSparse(const PluginContext& c) {
    const ParameterSet& p = c.parameters();
    max_iterations_ = static_cast<int>(p.get_int("max_iterations"));
    function_tolerance_ = p.get_double("function_tolerance");
    gradient_tolerance_ = p.get_double("gradient_tolerance");
    step_tolerance_ = p.get_double("step_tolerance");
    initial_damping_ = p.get_double("initial_damping");
    max_damping_ = p.get_double("max_damping");
    const std::string& mode = p.get_string("second_order");
    second_order_cold_ = mode == "always";
    second_order_warm_ = mode != "never";
    gauss_newton_steps_ = static_cast<int>(p.get_int("gauss_newton_steps"));
  }

  std::unique_ptr<Workspace> make_workspace(const LeastSquaresProblem& problem) const override {
    auto ws = std::make_unique<LmWorkspace>();
    const int dim = problem.block_dim();
    ws->n = problem.block_count() * dim;
    int max_span = 1, max_rows = 1;
    for (int r = 0; r < problem.residual_block_count(); ++r) {
      const ResidualBlockShape s = problem.residual_block(r);
      max_span = std::max(max_span, s.block_span);
      max_rows = std::max(max_rows, s.rows);
    }
    ws->band = std::min(dim * max_span - 1, std::max(ws->n - 1, 0));
    const std::size_t band_size = static_cast<std::size_t>(ws->n) * (ws->band + 1);
    ws->hessian.assign(band_size, 0.0);
    ws->factor.assign(band_size, 0.0);
    ws->gradient.assign(ws->n, 0.0);
    ws->delta.assign(ws->n, 0.0);
    ws->diagonal.assign(ws->n, 0.0);
    ws->inverse_diagonal.assign(ws->n, 0.0);
    ws->column_scratch.assign(ws->band + 1, 0.0);
    ws->residuals.assign(max_rows, 0.0);
    ws->curvature.assign(static_cast<std::size_t>(max_span) * dim * max_span * dim, 0.0);
    ws->jacobian.assign(static_cast<std::size_t>(max_rows) * max_span * dim, 0.0);
    ws->columns.assign(ws->jacobian.size(), 0.0);
    ws->column_index.assign(static_cast<std::size_t>(max_span) * dim, 0);
    return ws;
  }

  SolverReport solve(LeastSquaresProblem& problem, Workspace& workspace,
                     const SolverReport* warm_start) const noexcept override {
    const auto start = std::chrono::steady_clock::now();
    SolverReport report;
    auto& ws = static_cast<LmWorkspace&>(workspace);
    // A warm start continues where the previous solve ended: its damping fits the same problem's curvature.
    double mu = warm_start != nullptr && warm_start->damping > 0.0 ? warm_start->damping : initial_damping_;
    double nu = 2.0;
    // The damping a later warm start may continue from: mu as the last accepted step left it. The rejections
    // after it (at convergence the cost's round-off rejects every step) say nothing of the next problem, and
    // a solve whose every step was rejected leaves 0: the next one starts at initial_damping.
    double fitted = mu;
    bool accepted = false;
    const auto finish = [&](const char* reason, Status status) {
      report.stop_reason = reason;
      report.status = status;
      report.damping = fitted;
      report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return report;
    };
    if (ws.n != problem.block_count() * problem.block_dim())
      return finish("workspace made for another problem", Status::kInvalidInput);

    problem.prepare_iteration();
    double cost = 0.0;
    if (!evaluate_cost(problem, ws, cost)) return finish("evaluation failed", Status::kDiverged);
    report.initial_cost = report.final_cost = cost;
    const bool second_order = warm_start != nullptr ? second_order_warm_ : second_order_cold_;
    bool linearised = false;
    for (int iteration = 0; iteration < max_iterations_; ++iteration) {
      report.iterations = iteration + 1;
      if (!linearised) {
        if (iteration > 0) {
          // Eq. (15): the multipliers follow the accepted state; the cost is re-read under them.
          problem.prepare_iteration();
          if (!evaluate_cost(problem, ws, cost)) return finish("evaluation failed", Status::kDiverged);
        }
        const bool curved = second_order && (warm_start != nullptr || iteration >= gauss_newton_steps_);
        if (!linearise(problem, ws, curved)) return finish("evaluation failed", Status::kDiverged);
        linearised = true;
        double g_max = 0.0;
        for (double g : ws.gradient) g_max = std::max(g_max, std::abs(g));
        report.gradient_norm = g_max;
        if (g_max <= gradient_tolerance_) {
          report.final_cost = cost;
          return finish("gradient tolerance", Status::kOk);
        }
      }
      if (!solve_damped(ws, mu)) {  // not positive definite at this damping: damp harder
        if (!accepted) fitted = 0.0;
        mu *= nu;
        nu *= 2.0;
        if (mu > max_damping_) return finish("damping diverged", Status::kNotConverged);
        continue;
      }
      double step_max = 0.0, predicted = 0.0;
      for (int i = 0; i < ws.n; ++i) {
        step_max = std::max(step_max, std::abs(ws.delta[i]));
        // f - |r + J d|^2 = -g^T d + mu d^T D d with g = J^T r and (H + mu D) d = -g.
        predicted += -ws.gradient[i] * ws.delta[i] + mu * ws.diagonal[i] * ws.delta[i] * ws.delta[i];
      }
      problem.save_state();
      problem.retract(ws.delta.data());
      double new_cost = 0.0;
      const bool ok = evaluate_cost(problem, ws, new_cost);
      const double rho = ok && predicted > 0.0 ? (cost - new_cost) / predicted : -1.0;
      if (rho > 0.0) {
        const double reduction = cost - new_cost;
        cost = new_cost;
        report.final_cost = cost;
        mu *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
        nu = 2.0;
        fitted = mu;
        accepted = true;
        linearised = false;
        const bool converged = reduction <= function_tolerance_ * std::max(cost + reduction, 1e-300) ||
                               step_max <= step_tolerance_;
        // Converged only where Eq. (15)'s multipliers agree with the state: a step that took a waypoint
        // past a bound activates its penalty, and the solve goes on under it.
        if (converged && multipliers_settled(problem, ws, cost))
          return finish(step_max <= step_tolerance_ ? "step tolerance" : "function tolerance", Status::kOk);
      } else {
        problem.restore_state();
        if (!accepted) fitted = 0.0;
        if (step_max <= step_tolerance_) return finish("step tolerance", Status::kOk);
        mu *= nu;
        nu *= 2.0;
        if (mu > max_damping_) return finish("damping diverged", Status::kNotConverged);
      }
    }
    report.hit_cap = true;
    return finish("max iterations", Status::kOk);
  }

 private:
  // Re-reads the cost under the multipliers of the current state: unchanged (to the function tolerance) when
  // no penalty was switched on or off.
  bool multipliers_settled(LeastSquaresProblem& problem, LmWorkspace& ws, double cost) const {
    problem.prepare_iteration();
    double under_new = 0.0;
    if (!evaluate_cost(problem, ws, under_new)) return true;  // the next linearisation reports the failure
    return std::abs(under_new - cost) <= function_tolerance_ * std::max(cost, 1e-300);
  }

  static bool evaluate_cost(LeastSquaresProblem& problem, LmWorkspace& ws, double& cost) {
    cost = 0.0;
    for (int r = 0; r < problem.residual_block_count(); ++r) {
      const ResidualBlockShape s = problem.residual_block(r);
      if (problem.evaluate(r, ws.residuals.data(), nullptr, nullptr) != Status::kOk) return false;
      for (int k = 0; k < s.rows; ++k) cost += ws.residuals[k] * ws.residuals[k];
    }
    return std::isfinite(cost);
  }

  // H = J^T J (lower band) and g = J^T r, with held components decoupled (H row/column 0, H_ii 1, g_i 0).
  bool linearise(LeastSquaresProblem& problem, LmWorkspace& ws, bool second_order) const {
    const int b = ws.band, stride = b + 1, dim = problem.block_dim();
    std::fill(ws.hessian.begin(), ws.hessian.end(), 0.0);
    std::fill(ws.gradient.begin(), ws.gradient.end(), 0.0);
    ws.used_band = 0;
    for (int r = 0; r < problem.residual_block_count(); ++r) {
      const ResidualBlockShape s = problem.residual_block(r);
      const bool curved = second_order && s.curvature;
      if (problem.evaluate(r, ws.residuals.data(), ws.jacobian.data(),
                           curved ? ws.curvature.data() : nullptr) != Status::kOk)
        return false;
      const int cols = s.block_span * dim, offset = s.first_block * dim;
      // Most terms read only the EE or only the base of their waypoints: accumulate over the columns that
      // are not identically zero, each column contiguous (transposed), so J^T J costs what the term uses.
      int used = 0;
      for (int a = 0; a < cols; ++a) {
        double* column = ws.columns.data() + used * s.rows;
        bool nonzero = false;
        for (int k = 0; k < s.rows; ++k) {
          column[k] = ws.jacobian[k * cols + a];
          nonzero |= column[k] != 0.0;
        }
        if (nonzero) ws.column_index[used++] = a;
      }
      // E.g. EE-only terms over three waypoints reach 23 columns, not the 26 the span allows.
      if (used > 0) ws.used_band = std::max(ws.used_band, ws.column_index[used - 1] - ws.column_index[0]);
      for (int u = 0; u < used; ++u) {
        const double* ja = ws.columns.data() + u * s.rows;
        const int a = ws.column_index[u];
        double g = 0.0;
        for (int k = 0; k < s.rows; ++k) g += ja[k] * ws.residuals[k];
        ws.gradient[offset + a] += g;
        double* row = ws.hessian.data() + static_cast<std::size_t>(offset + a) * stride + b - a;
        for (int v = 0; v <= u; ++v) {
          const double* jc = ws.columns.data() + v * s.rows;
          double h = 0.0;
          for (int k = 0; k < s.rows; ++k) h += ja[k] * jc[k];
          row[ws.column_index[v]] += h;  // H(offset + a, offset + c), c <= a
        }
      }
      if (curved) {  // the block's own curvature: non-zero only where its Jacobian is (lower triangle)
        for (int u = 0; u < used; ++u) {
          const int a = ws.column_index[u];
          double* row = ws.hessian.data() + static_cast<std::size_t>(offset + a) * stride + b - a;
          for (int v = 0; v <= u; ++v) row[ws.column_index[v]] += ws.curvature[a * cols + ws.column_index[v]];
        }
      }
    }
    const std::uint8_t* free = problem.free_mask();
    for (int i = 0; i < ws.n; ++i) {
      if (free[i]) continue;
      ws.gradient[i] = 0.0;
      double* row = ws.hessian.data() + static_cast<std::size_t>(i) * stride;
      std::fill(row, row + b, 0.0);
      row[b] = 1.0;
      for (int j = i + 1; j <= std::min(ws.n - 1, i + b); ++j)
        ws.hessian[static_cast<std::size_t>(j) * stride + (i - j + b)] = 0.0;
    }
    for (int i = 0; i < ws.n; ++i)
      ws.diagonal[i] =
          std::clamp(ws.hessian[static_cast<std::size_t>(i) * stride + b], kMinDiagonal, kMaxDiagonal);
    return std::all_of(ws.gradient.begin(), ws.gradient.end(), [](double g) { return std::isfinite(g); });
  }

  // (H + mu D) delta = -g by banded Cholesky (lower, LL^T); false when not positive definite.
  static bool solve_damped(LmWorkspace& ws, double mu) {
    const int n = ws.n, b = ws.band, stride = b + 1;
    const int w = ws.used_band;  // loops run over the occupied band; storage keeps the stride of b
    double* L = ws.factor.data();
    double* inverse = ws.inverse_diagonal.data();  // 1 / L(i, i)
    std::copy(ws.hessian.begin(), ws.hessian.end(), ws.factor.begin());
    for (int i = 0; i < n; ++i) L[static_cast<std::size_t>(i) * stride + b] += mu * ws.diagonal[i];
    // Right-looking: column j is scaled, then the trailing band takes a rank-1 update. The updates of one
    // column are independent of each other and contiguous along each row, unlike the dot products of the
    // row-by-row form, whose dependency chain (and divisions) bound its speed.
    double* column = ws.column_scratch.data();
    for (int j = 0; j < n; ++j) {
      double* row_j = L + static_cast<std::size_t>(j) * stride;
      const double d = row_j[b];
      if (!(d > 0.0) || !std::isfinite(d)) return false;
      row_j[b] = std::sqrt(d);
      inverse[j] = 1.0 / row_j[b];
      const int last = std::min(n - 1, j + w);
      for (int i = j + 1; i <= last; ++i) {
        double& l = L[static_cast<std::size_t>(i) * stride + (j - i + b)];
        l *= inverse[j];
        column[i - j - 1] = l;
      }
      for (int i = j + 1; i <= last; ++i) {
        const double l_ij = column[i - j - 1];
        double* row_i = L + static_cast<std::size_t>(i) * stride + (b - i);  // row_i[k] is A(i, k)
        for (int k = j + 1; k <= i; ++k) row_i[k] -= l_ij * column[k - j - 1];
      }
    }
    double* y = ws.delta.data();
    for (int i = 0; i < n; ++i) {  // L y = -g
      const double* row = L + static_cast<std::size_t>(i) * stride;
      double s = -ws.gradient[i];
      for (int k = std::max(0, i - w); k < i; ++k) s -= row[k - i + b] * y[k];
      y[i] = s * inverse[i];
    }
    for (int i = n - 1; i >= 0; --i) {  // L^T delta = y
      double s = y[i];
      for (int k = i + 1; k <= std::min(n - 1, i + w); ++k)
        s -= L[static_cast<std::size_t>(k) * stride + (i - k + b)] * y[k];
      y[i] = s * inverse[i];
    }
    return true;
  }

  int max_iterations_;
  // The own-curvature model from a cold start and on a warm one. From the task's path the curvature's
  // longer steps reach lower minima whose Algorithm 2 insertions leave Eq. (12) or the hull clearance on
  // two of the four scenarios (docs/planning.md); a warm start is already in its minimum's basin.
  bool second_order_cold_, second_order_warm_;
  int gauss_newton_steps_;
  double function_tolerance_, gradient_tolerance_, step_tolerance_, initial_damping_, max_damping_;
};

const PluginDescriptor kPlugins[] = {
    describe<LmSparse>("lm_sparse",
                       "Levenberg-Marquardt on the block-banded path problem (banded Cholesky, O(N) per "
                       "iteration)",
                       kParams),
};

}  // namespace
}  // namespace emma

EMMA_PLUGIN_LIBRARY("0.1.0", emma::kPlugins)
