// Nonlinear least-squares backends for the path problem. The kernel implements LeastSquaresProblem over the
// path (block k = waypoint k, block_dim = 9); a Solver only sees this interface, so backends are swappable.
#pragma once

#include <cstdint>

#include "emma/plugin.hpp"
#include "emma/types.hpp"

namespace emma {

struct ResidualBlockShape {
  int rows = 0;
  int first_block = 0;     // first waypoint the residual reads
  int block_span = 1;      // consecutive waypoints it reads: the problem is block-banded
  bool curvature = false;  // evaluate() gives the block's second-order term (see there)
};

class EMMA_INTERFACE LeastSquaresProblem {
 public:
  virtual ~LeastSquaresProblem() = default;
  virtual int block_count() const = 0;
  virtual int block_dim() const = 0;
  // 1 where a tangent component is free, 0 where held fixed (Eq. 13); length block_count() * block_dim().
  virtual const std::uint8_t* free_mask() const = 0;
  virtual int residual_block_count() const = 0;
  virtual ResidualBlockShape residual_block(int r) const = 0;
  // Outer-iteration hook (Eq. 15 multiplier update) at the current state.
  virtual void prepare_iteration() = 0;
  // Residuals of block r, already weighted by sqrt(Omega); jacobian: nullptr or row-major rows x (span *
  // dim); curvature: nullptr, or for a block whose shape has `curvature`, a row-major (span * dim)^2 buffer
  // that receives the positive-semidefinite part of sum_k r_k Hess(r_k), the term Gauss-Newton drops (the
  // exact Hessian of |r|^2 / 2 is J^T J plus it).
  virtual Status evaluate(int r, double* residuals, double* jacobian, double* curvature) = 0;
  // x <- x (+) delta over all blocks (components that are not free are ignored).
  virtual void retract(const double* delta) = 0;
  virtual void save_state() = 0;
  virtual void restore_state() = 0;
  // For solvers that keep a chart around the saved state x0 (NLopt): evaluate() gives the gradient J^T r in
  // the tangent at x = x0 (+) delta; this turns it, in place, into the gradient of f(x0 (+) delta) with
  // respect to delta (for the rotation part, the transposed SO(3) left Jacobian of delta).
  virtual void chart_gradient(const double* delta, double* gradient) const = 0;
};

// The cost a solver minimises and reports: sum over residual blocks of |r|^2 (Eq. 1; residuals carry
// sqrt(Omega)), no factor 1/2.
struct SolverReport {
  Status status = Status::kOk;
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  double seconds = 0.0;
  const char* stop_reason = "";  // static text: "gradient tolerance", "max iterations", ...
  bool hit_cap = false;          // stopped by its iteration cap, not by a tolerance
  double gradient_norm = 0.0;    // max |J^T r| over free components at the last linearisation
  double damping = 0.0;          // LM: mu after its last accepted step (x diag(J^T J)); 0: none, or no LM
};

class EMMA_INTERFACE Solver : public Plugin {
 public:
  static constexpr PluginKind kKind = PluginKind::kSolver;
  PluginKind kind() const noexcept final { return kKind; }
  // Buffers sized for this problem's structure, reused across solves of the same structure (replanning).
  virtual std::unique_ptr<Workspace> make_workspace(const LeastSquaresProblem& problem) const = 0;
  // warm_start: nullptr, or the report of a solve of a neighbouring problem (a replan) this one continues; a
  // backend may start from its state (LM: its damping).
  virtual SolverReport solve(LeastSquaresProblem& problem, Workspace& workspace,
                             const SolverReport* warm_start) const noexcept = 0;
};

}  // namespace emma
