// A small dense convex QP with the constraints of an input sequence: bounds on every variable and on the
// difference of each variable to the one `stride` places before it (a rate limit on a sequence of stacked
// input vectors),
//     min 0.5 x'Hx + g'x   s.t.   lb <= x <= ub,   |x_i - x_{i-stride}| <= rate_i  (i >= stride).
// Solved by a primal active-set method in range-space form (Nocedal & Wright, Numerical Optimization,
// Alg. 16.3): every iterate is feasible, so when the iteration budget runs out the current iterate is still a
// command the hardware may execute. It warm-starts from a feasible point and a guessed working set, which is
// what makes it fast inside a receding-horizon loop where the active set changes little between solves.
//
// Fixed capacity (MaxN variables), no allocation, no throw: usable in a control tick. Each constraint row has
// at most two entries of +-1, so the Schur complement C_W H^-1 C_W' is read off H^-1 entry by entry.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <cstdint>

namespace emma::base_mpc {

template <int MaxN>
class ChainQp {
 public:
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, MaxN, 1>;
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, MaxN, MaxN>;

  enum class Result { kOptimal, kIterationLimit, kNotPositiveDefinite };

  // Problem data, filled by the caller. A rate bound of +inf (or any value that cannot bind) disables it.
  Matrix H;
  Vector g, lb, ub, rate;
  int n = 0;
  int stride = 1;

  // Iterate: the caller sets a feasible start (see make_feasible) before solve(); the solution after.
  Vector x;
  // Working-set guess in (out of) solve(): per variable, which side of its bound (+1 upper, -1 lower, 0 none)
  // and of its rate constraint is held active.
  std::int8_t bound_side[MaxN] = {};
  std::int8_t rate_side[MaxN] = {};
  int iterations = 0;

  // Resizes the problem to n variables (n <= MaxN) and clears it: H = 0, g = 0, no bounds, no working set.
  void resize(int size, int input_stride) {
    n = size;
    stride = input_stride;
    H.setZero(n, n);
    g.setZero(n);
    lb.setConstant(n, -HUGE_VAL);
    ub.setConstant(n, HUGE_VAL);
    rate.setConstant(n, HUGE_VAL);
    x.setZero(n);
    for (int i = 0; i < MaxN; ++i) bound_side[i] = rate_side[i] = 0;
  }

  // Moves x into the feasible set by a forward pass (each variable clipped to its bounds and to the rate
  // band around its already-clipped predecessor). Needs lb <= ub and each variable's bounds to contain its
  // predecessor's (as in an MPC with one box per input and the first step's box the tightest): then no band
  // is empty.
  void make_feasible() {
    for (int i = 0; i < n; ++i) {
      double lo = lb[i], hi = ub[i];
      if (i >= stride && std::isfinite(rate[i])) {
        lo = std::max(lo, x[i - stride] - rate[i]);
        hi = std::min(hi, x[i - stride] + rate[i]);
      }
      x[i] = std::min(std::max(x[i], lo), hi);
    }
  }

  // Solves from the feasible x, starting with those constraints of the working-set guess that x holds with
  // equality. Returns kOptimal at a KKT point; kIterationLimit leaves the last (feasible) iterate in x.
  Result solve(int max_iterations) noexcept {
    iterations = 0;
    llt_.compute(H);
    if (llt_.info() != Eigen::Success) return Result::kNotPositiveDefinite;
    h_inv_.setIdentity(n, n);
    llt_.solveInPlace(h_inv_);
    x_free_.noalias() = h_inv_ * g.head(n);
    x_free_ = -x_free_;  // the unconstrained minimiser

    // Working set from the guess: only constraints x satisfies with equality (independence is checked when
    // the Schur complement is factored).
    count_ = 0;
    for (int j = 0; j < 2 * MaxN; ++j) member_[j] = false;
    for (int i = 0; i < n; ++i) {
      if (bound_side[i] != 0 && on_bound(bound_index(i), bound_side[i])) push(bound_index(i), bound_side[i]);
      if (rate_side[i] != 0 && enabled(rate_index(i)) && on_bound(rate_index(i), rate_side[i]))
        push(rate_index(i), rate_side[i]);
    }

    Result result = Result::kIterationLimit;
    for (;;) {
      if (!equality_solution()) {  // a (near-)dependent guess: continue from x with an empty working set
        clear_working_set();
        continue;
      }
      step_ = x_star_ - x.head(n);
      const double step_norm = step_.cwiseAbs().maxCoeff();
      if (step_norm <= 1e-12 * (1.0 + x.head(n).cwiseAbs().maxCoeff())) {
        // At the minimiser on the working set: optimal unless a multiplier has the wrong sign.
        int worst = -1;
        double most_negative = count_ > 0 ? -1e-10 * (1.0 + lambda_.head(count_).cwiseAbs().maxCoeff()) : 0.0;
        for (int a = 0; a < count_; ++a) {
          const double signed_lambda = side_[a] * lambda_[a];
          if (signed_lambda < most_negative) {
            most_negative = signed_lambda;
            worst = a;
          }
        }
        if (worst < 0) {
          result = Result::kOptimal;
          break;
        }
        if (iterations >= max_iterations) break;
        remove(worst);
        ++iterations;
        continue;
      }
      if (iterations >= max_iterations) break;
      // Longest feasible step towards x_star; the first constraint it meets joins the working set.
      double alpha = 1.0;
      int blocking = -1;
      std::int8_t blocking_side = 0;
      for (int j = 0; j < 2 * n; ++j) {
        if (member_[j] || !enabled(j)) continue;
        const double cp = row_dot(j, step_);
        if (std::abs(cp) <= 1e-9 * step_norm) continue;  // parallel to the step (or dependent on W)
        const std::int8_t side = cp > 0.0 ? 1 : -1;
        const double a = std::max(0.0, (bound(j, side) - row_dot(j, x)) / cp);
        if (a < alpha) {
          alpha = a;
          blocking = j;
          blocking_side = side;
        }
      }
      x.head(n) += alpha * step_;
      if (blocking >= 0) {
        // A bound is met exactly, so the hardware limit holds to the last bit (rate rows keep round-off).
        if (blocking < n) x[blocking] = bound(blocking, blocking_side);
        push(blocking, blocking_side);
      }
      ++iterations;
    }
    // Report the working set for the next warm start.
    for (int i = 0; i < n; ++i) bound_side[i] = rate_side[i] = 0;
    for (int a = 0; a < count_; ++a) {
      if (index_[a] < n)
        bound_side[index_[a]] = side_[a];
      else
        rate_side[index_[a] - n] = side_[a];
    }
    return result;
  }

 private:
  // Constraint j < n: bound on x_j; n <= j < 2n: rate of x_(j-n) against x_(j-n-stride).
  int bound_index(int i) const { return i; }
  int rate_index(int i) const { return n + i; }
  int variable(int j) const { return j < n ? j : j - n; }
  bool enabled(int j) const {
    if (j < n) return true;
    const int i = j - n;
    return i >= stride && std::isfinite(rate[i]);
  }
  template <class V>
  double row_dot(int j, const V& v) const {
    return j < n ? v[j] : v[j - n] - v[j - n - stride];
  }
  double bound(int j, std::int8_t side) const {
    if (j < n) return side > 0 ? ub[j] : lb[j];
    return side > 0 ? rate[j - n] : -rate[j - n];
  }
  bool on_bound(int j, std::int8_t side) const {
    return std::abs(row_dot(j, x) - bound(j, side)) <= 1e-12 * (1.0 + std::abs(bound(j, side)));
  }
  void push(int j, std::int8_t side) {
    if (count_ >= MaxN) return;
    index_[count_] = j;
    side_[count_] = side;
    member_[j] = true;
    ++count_;
  }
  void clear_working_set() {
    for (int a = 0; a < count_; ++a) member_[index_[a]] = false;
    count_ = 0;
  }
  void remove(int a) {
    member_[index_[a]] = false;
    for (int b = a; b + 1 < count_; ++b) {
      index_[b] = index_[b + 1];
      side_[b] = side_[b + 1];
    }
    --count_;
  }
  // c_a' H^-1 c_b from the at most 2 x 2 entries the rows touch.
  double schur_entry(int ja, int jb) const {
    const int ia = variable(ja), ib = variable(jb);
    double s = h_inv_(ia, ib);
    if (ja >= n) s -= h_inv_(ia - stride, ib);
    if (jb >= n) s -= h_inv_(ia, ib - stride);
    if (ja >= n && jb >= n) s += h_inv_(ia - stride, ib - stride);
    return s;
  }
  bool factor_working_set() {
    if (count_ == 0) return true;
    schur_.resize(count_, count_);
    for (int a = 0; a < count_; ++a)
      for (int b = 0; b <= a; ++b) schur_(a, b) = schur_(b, a) = schur_entry(index_[a], index_[b]);
    schur_llt_.compute(schur_);
    if (schur_llt_.info() != Eigen::Success) return false;
    // A tiny pivot means dependent rows: LLT may still "succeed" on round-off.
    const double smallest = schur_llt_.matrixLLT().diagonal().cwiseAbs().minCoeff();
    const double largest = schur_llt_.matrixLLT().diagonal().cwiseAbs().maxCoeff();
    return smallest > 1e-7 * largest;
  }
  // x_star = argmin on {C_W x = b_W} = x_free - H^-1 C_W' lambda, where M lambda = C_W x_free - b_W and M is
  // the Schur complement C_W H^-1 C_W'.
  bool equality_solution() {
    x_star_ = x_free_;
    if (count_ == 0) return true;
    if (!factor_working_set()) return false;
    rhs_.resize(count_);
    for (int a = 0; a < count_; ++a) rhs_[a] = row_dot(index_[a], x_free_) - bound(index_[a], side_[a]);
    lambda_ = schur_llt_.solve(rhs_);
    for (int a = 0; a < count_; ++a) {
      const int i = variable(index_[a]);
      x_star_ -= lambda_[a] * h_inv_.col(i);
      if (index_[a] >= n) x_star_ += lambda_[a] * h_inv_.col(i - stride);
    }
    return true;
  }

  Eigen::LLT<Matrix> llt_;
  Matrix h_inv_;
  Matrix schur_;
  Eigen::LLT<Matrix> schur_llt_;
  Vector x_free_, x_star_, step_, rhs_, lambda_;
  int index_[MaxN] = {};
  std::int8_t side_[MaxN] = {};
  bool member_[2 * MaxN] = {};
  int count_ = 0;
};

}  // namespace emma::base_mpc
