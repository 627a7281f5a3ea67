// lm_sparse on problems with known optima: a linear banded least squares (checked against a dense solve, so
// the banded Cholesky is exact), a nonlinear chain (Rosenbrock's valley per block pair), held components.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "emma/kernel/robot.hpp"
#include "emma/solver.hpp"

namespace emma {
namespace {

const std::string kManifest = std::string(EMMA_SOURCE_DIR) + "/tests/data/good/solvers.yaml";

// Additive problem over blocks of `dim` unknowns; residual blocks span `span` consecutive blocks.
class VectorProblem : public LeastSquaresProblem {
 public:
  VectorProblem(int blocks, int dim, int span) : blocks_(blocks), dim_(dim), span_(span) {
    x_.assign(blocks * dim, 0.0);
    saved_ = x_;
    free_.assign(blocks * dim, 1);
  }
  int block_count() const override { return blocks_; }
  int block_dim() const override { return dim_; }
  const std::uint8_t* free_mask() const override { return free_.data(); }
  int residual_block_count() const override { return blocks_ - span_ + 1; }
  void prepare_iteration() override {}
  void retract(const double* delta) override {
    for (std::size_t i = 0; i < x_.size(); ++i)
      if (free_[i]) x_[i] += delta[i];
  }
  void save_state() override { saved_ = x_; }
  void restore_state() override { x_ = saved_; }
  void chart_gradient(const double*, double*) const override {}
  double cost() {
    double f = 0.0;
    std::vector<double> r(64);
    for (int b = 0; b < residual_block_count(); ++b) {
      EXPECT_EQ(evaluate(b, r.data(), nullptr, nullptr), Status::kOk);
      for (int k = 0; k < residual_block(b).rows; ++k) f += r[k] * r[k];
    }
    return f;
  }
  std::vector<double> x_, saved_;
  std::vector<std::uint8_t> free_;

 protected:
  int blocks_, dim_, span_;
};

// r_b = A_b x[b .. b + span) - c_b, random A_b: the minimiser is the dense least-squares solution.
class LinearProblem final : public VectorProblem {
 public:
  LinearProblem(int blocks, int dim, int span, int rows, unsigned seed) : VectorProblem(blocks, dim, span) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    for (int b = 0; b < residual_block_count(); ++b) {
      a_.push_back(Eigen::MatrixXd::NullaryExpr(rows, span * dim, [&] { return n(rng); }));
      c_.push_back(Eigen::VectorXd::NullaryExpr(rows, [&] { return n(rng); }));
    }
  }
  ResidualBlockShape residual_block(int r) const override {
    return {static_cast<int>(a_[r].rows()), r, span_};
  }
  Status evaluate(int r, double* residuals, double* jacobian, double*) override {
    const Eigen::Map<const Eigen::VectorXd> x(x_.data() + r * dim_, span_ * dim_);
    Eigen::Map<Eigen::VectorXd>(residuals, a_[r].rows()) = a_[r] * x - c_[r];
    if (jacobian != nullptr)
      Eigen::Map<Eigen::Matrix<double, -1, -1, Eigen::RowMajor>>(jacobian, a_[r].rows(), a_[r].cols()) =
          a_[r];
    return Status::kOk;
  }
  // Dense normal equations over the free unknowns.
  Eigen::VectorXd dense_solution() const {
    const int n = blocks_ * dim_;
    Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    Eigen::VectorXd x0 = Eigen::Map<const Eigen::VectorXd>(x_.data(), n);
    for (int r = 0; r < residual_block_count(); ++r) {
      const int o = r * dim_, w = span_ * dim_;
      h.block(o, o, w, w) += a_[r].transpose() * a_[r];
      g.segment(o, w) += a_[r].transpose() * (a_[r] * x0.segment(o, w) - c_[r]);
    }
    for (int i = 0; i < n; ++i) {
      if (free_[i]) continue;
      h.row(i).setZero();
      h.col(i).setZero();
      h(i, i) = 1.0;
      g[i] = 0.0;
    }
    return x0 - h.ldlt().solve(g);
  }

 private:
  std::vector<Eigen::MatrixXd> a_;
  std::vector<Eigen::VectorXd> c_;
};

// Blocks of 2: r_b = [10 (x_{b+1,0} - x_{b,0}^2), 1 - x_{b,0}, x_{b,1} - 0.5 x_{b+1,1}]; minimum 0 at
// x_{.,0} = 1, x_{.,1} = 0.
class ChainProblem final : public VectorProblem {
 public:
  explicit ChainProblem(int blocks) : VectorProblem(blocks, 2, 2) {
    for (int b = 0; b < blocks; ++b) {
      x_[2 * b] = -1.2;
      x_[2 * b + 1] = 1.0;
    }
  }
  ResidualBlockShape residual_block(int r) const override { return {3, r, 2}; }
  Status evaluate(int r, double* res, double* jac, double*) override {
    const double* x = x_.data() + 2 * r;  // x[0], x[1] of block r; x[2], x[3] of block r + 1
    res[0] = 10.0 * (x[2] - x[0] * x[0]);
    res[1] = 1.0 - x[0];
    res[2] = x[1] - 0.5 * x[3];
    if (jac != nullptr) {
      const double j[12] = {-20.0 * x[0], 0, 10, 0, -1, 0, 0, 0, 0, 1, 0, -0.5};
      std::copy(j, j + 12, jac);
    }
    return Status::kOk;
  }
};

struct Loaded {
  std::unique_ptr<Robot> robot = Robot::load(kManifest);
  const Solver& solver = *robot->find<Solver>("lm");
};

TEST(LmSparse, SolvesALinearBandedProblemAsTheDenseNormalEquationsDo) {
  Loaded l;
  for (int span : {1, 2, 3}) {
    LinearProblem p(60, 9, span, 11, 11u + span);  // 11 rows per block: full rank
    p.free_[3] = p.free_[100] = 0;                 // held unknowns are part of the contract
    const Eigen::VectorXd expected = p.dense_solution();
    auto ws = l.solver.make_workspace(p);
    const SolverReport report = l.solver.solve(p, *ws, nullptr);
    EXPECT_EQ(report.status, Status::kOk) << report.stop_reason;
    const Eigen::Map<const Eigen::VectorXd> x(p.x_.data(), p.x_.size());
    EXPECT_LE((x - expected).lpNorm<Eigen::Infinity>(), 1e-8) << "span " << span;
    EXPECT_NEAR(report.final_cost, p.cost(), 1e-9 * report.final_cost);
    EXPECT_EQ(p.x_[3], 0.0);
    EXPECT_EQ(p.x_[100], 0.0);
  }
}

TEST(LmSparse, ReachesTheMinimumOfANonlinearChainAndReportsIt) {
  Loaded l;
  ChainProblem p(200);
  const double initial = p.cost();
  auto ws = l.solver.make_workspace(p);
  const SolverReport report = l.solver.solve(p, *ws, nullptr);
  EXPECT_EQ(report.status, Status::kOk) << report.stop_reason;
  EXPECT_DOUBLE_EQ(report.initial_cost, initial);
  EXPECT_LT(report.final_cost, 1e-16);
  EXPECT_NEAR(report.final_cost, p.cost(), 1e-18);
  EXPECT_GT(report.iterations, 1);
  EXPECT_GT(report.seconds, 0.0);
  EXPECT_STRNE(report.stop_reason, "");
  for (int b = 0; b + 1 < 200; ++b) EXPECT_NEAR(p.x_[2 * b], 1.0, 1e-8);
}

// 1/x^2 + (x - 3)^2 per block: its residual 1/x stays large at the minimum, as Eq. (8)'s 1/m_p does, and the
// block gives its own curvature, counting the requests.
struct Curved final : VectorProblem {
  Curved() : VectorProblem(4, 1, 1) {
    x_.assign(4, 0.5);
    saved_ = x_;
  }
  ResidualBlockShape residual_block(int r) const override { return {2, r, 1, true}; }
  Status evaluate(int r, double* res, double* jac, double* curvature) override {
    const double x = x_[r];
    res[0] = 1.0 / x;
    res[1] = x - 3.0;
    if (jac) {
      jac[0] = -1.0 / (x * x);
      jac[1] = 1.0;
    }
    if (curvature) {
      curvature[0] = res[0] * 2.0 / (x * x * x);  // r Hess(r) of 1/x, positive for x > 0
      ++curvature_requests;
    }
    return Status::kOk;
  }
  int curvature_requests = 0;
};

// `second_order: warm` (the default): a solve that continues a previous one (a replan) adds the curvature its
// blocks give, one from scratch does not, and both reach the same minimum.
TEST(LmSparse, AddsTheBlocksOwnCurvatureOnWarmStartsOnly) {
  Loaded l;
  Curved cold, warm;
  auto ws = l.solver.make_workspace(cold);
  const SolverReport first = l.solver.solve(cold, *ws, nullptr);
  EXPECT_EQ(first.status, Status::kOk) << first.stop_reason;
  EXPECT_EQ(cold.curvature_requests, 0);
  const SolverReport second = l.solver.solve(warm, *ws, &first);
  EXPECT_EQ(second.status, Status::kOk) << second.stop_reason;
  EXPECT_GT(warm.curvature_requests, 0);
  for (int b = 0; b < 4; ++b) {
    const double x = warm.x_[b];
    EXPECT_NEAR(x * x * x * (x - 3.0), 1.0, 1e-8) << "the gradient vanishes: x^3 (x - 3) = 1";
    EXPECT_NEAR(cold.x_[b], x, 1e-8);
  }
}

// `second_order: always` with `gauss_newton_steps: k`: a solve from scratch linearises with Gauss-Newton's
// model for its first k steps and adds the blocks' curvature after them, reaching the same minimum.
TEST(LmSparse, TakesItsFirstGaussNewtonStepsBeforeTheSecondOrderModel) {
  const auto solve = [](int gauss_newton_steps, int max_iterations, Curved& problem) {
    RobotLoadOptions o;
    const auto set = [&](const char* key, const std::string& yaml) {
      o.overrides.emplace_back("lm", RawParameter{key, yaml, std::string("lm.") + key, {}});
    };
    set("second_order", "always");
    set("gauss_newton_steps", std::to_string(gauss_newton_steps));
    set("max_iterations", std::to_string(max_iterations));
    const std::unique_ptr<Robot> robot = Robot::load(kManifest, o);
    const Solver& solver = *robot->find<Solver>("lm");
    auto ws = solver.make_workspace(problem);
    return solver.solve(problem, *ws, nullptr);
  };
  Curved from_the_start, three_first, three_only, four_only;
  solve(0, 100, from_the_start);
  EXPECT_GT(from_the_start.curvature_requests, 0);
  const SolverReport capped = solve(3, 3, three_only);
  EXPECT_EQ(capped.iterations, 3);
  EXPECT_EQ(three_only.curvature_requests, 0) << "Gauss-Newton's model for the first three steps";
  EXPECT_EQ(solve(3, 4, four_only).iterations, 4);
  EXPECT_GT(four_only.curvature_requests, 0) << "the second-order model from the fourth on";
  const SolverReport report = solve(3, 100, three_first);
  EXPECT_EQ(report.status, Status::kOk) << report.stop_reason;
  EXPECT_GT(three_first.curvature_requests, 0) << "the second-order model after them";
  for (int b = 0; b < 4; ++b) EXPECT_NEAR(three_first.x_[b], from_the_start.x_[b], 1e-8);
}

// r = x - 1 per block, with the Jacobian `slope` (1: exact; -1: wrong in sign, so no step descends).
struct Line final : VectorProblem {
  explicit Line(double slope) : VectorProblem(4, 1, 1), slope(slope) {}
  ResidualBlockShape residual_block(int r) const override { return {1, r, 1}; }
  Status evaluate(int r, double* res, double* jac, double*) override {
    res[0] = x_[r] - 1.0;
    if (jac) jac[0] = slope;
    return Status::kOk;
  }
  double slope;
};

// A solve whose every step was rejected passes no damping on (its mu ran up to where even the smallest step
// failed), so the next warm start begins at initial_damping and converges; inheriting that mu, it stopped
// on the step tolerance where it started.
TEST(LmSparse, AWarmStartAfterASolveThatFoundNoDescentBeginsAfresh) {
  Loaded l;
  Line wrong(-1.0), right(1.0);
  auto ws = l.solver.make_workspace(wrong);
  const SolverReport stuck = l.solver.solve(wrong, *ws, nullptr);
  EXPECT_EQ(stuck.final_cost, stuck.initial_cost) << "no step accepted";
  EXPECT_EQ(stuck.damping, 0.0);
  const SolverReport next = l.solver.solve(right, *ws, &stuck);
  EXPECT_EQ(next.status, Status::kOk) << next.stop_reason;
  for (double x : right.x_) EXPECT_NEAR(x, 1.0, 1e-8);
  EXPECT_LT(next.iterations, 5);
  EXPECT_GT(next.damping, 0.0) << "a solve that accepted steps passes its damping on";
}

TEST(LmSparse, ReportsAFailingEvaluation) {
  struct Failing final : VectorProblem {
    Failing() : VectorProblem(3, 1, 1) {}
    ResidualBlockShape residual_block(int r) const override { return {1, r, 1}; }
    Status evaluate(int, double* r, double*, double*) override {
      r[0] = 1.0;
      return Status::kInvalidInput;
    }
  } p;
  Loaded l;
  auto ws = l.solver.make_workspace(p);
  const SolverReport report = l.solver.solve(p, *ws, nullptr);
  EXPECT_NE(report.status, Status::kOk);
  EXPECT_STREQ(report.stop_reason, "evaluation failed");
}

}  // namespace
}  // namespace emma
