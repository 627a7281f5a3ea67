// base_mpc's QP solver on random problems: the feasible optimum, and no iteration from a warm start at it.
#include <gtest/gtest.h>

#include <random>

#include "chain_qp.hpp"

namespace emma {
namespace {

// ChainQp on random problems min 0.5 x'Hx + g'x, lb <= x <= ub, |x_i - x_(i-2)| <= r_i: the answer is
// feasible and no feasible point nearby costs less (for a convex QP: the global optimum).
TEST(ChainQp, RandomProblemsSolveToTheFeasibleOptimum) {
  using Qp = base_mpc::ChainQp<40>;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int optimal = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + 2 * (trial % 20);
    Qp qp;
    qp.resize(n, 2);
    Eigen::MatrixXd m = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return u(rng); });
    qp.H = m * m.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    // As in the MPC: one box per channel, the first step's inside it (make_feasible's precondition).
    const double limit[2] = {0.5 + 0.5 * std::abs(u(rng)), 0.5 + 0.5 * std::abs(u(rng))};
    for (int i = 0; i < n; ++i) {
      qp.g[i] = 3.0 * u(rng);
      qp.lb[i] = i < 2 ? -limit[i] * std::abs(u(rng)) : -limit[i % 2];
      qp.ub[i] = i < 2 ? limit[i] * std::abs(u(rng)) : limit[i % 2];
      if (i >= 2) qp.rate[i] = 0.1 + 0.3 * std::abs(u(rng));
      qp.x[i] = u(rng);
    }
    qp.make_feasible();
    ASSERT_EQ(qp.solve(1000), Qp::Result::kOptimal) << trial;
    ++optimal;
    const Eigen::VectorXd x = qp.x.head(n);
    // Feasible.
    for (int i = 0; i < n; ++i) {
      ASSERT_GE(x[i], qp.lb[i] - 1e-12);
      ASSERT_LE(x[i], qp.ub[i] + 1e-12);
      if (i >= 2) {
        ASSERT_LE(std::abs(x[i] - x[i - 2]), qp.rate[i] + 1e-9);
      }
    }
    // Optimal: no feasible descent direction. Check against many random feasible points (convexity: any
    // feasible point has a cost at least the optimum's).
    auto cost = [&](const Eigen::VectorXd& y) { return 0.5 * y.dot(qp.H * y) + qp.g.head(n).dot(y); };
    const double best = cost(x);
    for (int probe = 0; probe < 50; ++probe) {
      Qp other = qp;
      for (int i = 0; i < n; ++i) other.x[i] = x[i] + 0.3 * u(rng);
      other.make_feasible();
      ASSERT_GE(cost(other.x.head(n)), best - 1e-9) << trial;
    }
  }
  EXPECT_EQ(optimal, 200);
}

TEST(ChainQp, WarmStartFromTheSolutionTakesNoIteration) {
  using Qp = base_mpc::ChainQp<20>;
  Qp qp;
  qp.resize(20, 2);
  qp.H = 2.0 * Eigen::MatrixXd::Identity(20, 20);
  for (int i = 0; i < 20; ++i) {
    qp.g[i] = i % 2 == 0 ? -4.0 : 0.5;  // unconstrained minimum x = (2, -0.25): above the v bound
    qp.lb[i] = -1.0;
    qp.ub[i] = 1.0;
  }
  ASSERT_EQ(qp.solve(100), Qp::Result::kOptimal);
  EXPECT_GT(qp.iterations, 0);
  EXPECT_EQ(qp.x[0], 1.0);  // exactly on the bound
  EXPECT_NEAR(qp.x[1], -0.25, 1e-12);
  ASSERT_EQ(qp.solve(100), Qp::Result::kOptimal);
  EXPECT_EQ(qp.iterations, 0);
}

}  // namespace
}  // namespace emma
