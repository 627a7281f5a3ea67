// The path problem as a Ceres problem, for bench_solvers' reference backend.
// Ceres wrapping (exact): one parameter block per waypoint holds the waypoint itself, 15 ambient numbers
// [EE position (3) | EE rotation matrix, column-major (9) | base x, y, yaw (3)]. The Manifold's Plus is
// emma::retract on that state, so Ceres' iterates follow the same arithmetic as lm_sparse's
// (R <- Exp(d) R, world frame, no re-orthonormalisation). Its PlusJacobian at delta = 0 is the true one,
// blockdiag(I3, [ [e_k]x R ]_k, I3). The CostFunction evaluates the PathProblem's residual block at the
// state in its parameter blocks and gives as ambient Jacobian J_t * PlusJacobian^+, J_t being the problem's
// 9-D tangent Jacobian: the rotation columns of PlusJacobian are orthogonal with norm^2 2, so the
// pseudo-inverse is PlusJacobian^T / 2 there, and Ceres' product J_ambient * PlusJacobian is J_t again (to
// roundoff; it is also the derivative of r at the orthogonal projection of a nearby 3x3 matrix). Held
// components are held in Ceres too: fully held waypoints are constant blocks, partly held ones (Eq. 13)
// get a manifold whose tangent is the free components only. The Eq. (15) multiplier update that lm_sparse
// runs at every accepted state runs in an EvaluationCallback whenever Ceres asks for Jacobians, which it
// does only at accepted states; the cost it then reads is the one under the new multipliers, as in
// lm_sparse.
#pragma once

#include <ceres/ceres.h>

#include <cstdint>
#include <vector>

#include "emma/kernel/path_problem.hpp"
#include "emma/sdk/math/so3.hpp"
#include "solver_instance.hpp"

namespace emma::bench {

using emma::kWaypointTangentDim;

// Ambient layout of a waypoint's parameter block (see above).
constexpr int kAmbient = 15;
constexpr int kRotation = 3;  // first rotation entry in the ambient block
constexpr int kBase = 12;     // first base entry

inline void to_ambient(const emma::Waypoint& x, double* a) {
  Eigen::Map<Eigen::Vector3d> position(a);
  Eigen::Map<Eigen::Matrix3d> rotation(a + kRotation);
  position = x.ee.translation();
  rotation = x.ee.linear();
  a[kBase] = x.base.x;
  a[kBase + 1] = x.base.y;
  a[kBase + 2] = x.base.yaw;
}

inline void from_ambient(const double* a, emma::Waypoint& x) {
  x.ee.translation() = Eigen::Map<const Eigen::Vector3d>(a);
  x.ee.linear() = Eigen::Map<const Eigen::Matrix3d>(a + kRotation);
  x.base = emma::Pose2{a[kBase], a[kBase + 1], a[kBase + 2]};
}

// d vec(R) / d phi for R <- Exp(phi) R at phi = 0: column k is vec([e_k]x R) (column-major vec).
inline Eigen::Matrix<double, 9, 3> rotation_plus_jacobian(const double* rotation) {
  const Eigen::Map<const Eigen::Matrix3d> r(rotation);
  Eigen::Matrix<double, 9, 3> j;
  for (int k = 0; k < 3; ++k) {
    Eigen::Matrix3d d;
    for (int c = 0; c < 3; ++c) d.col(c) = Eigen::Vector3d::Unit(k).cross(r.col(c));
    j.col(k) = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(d.data());
  }
  return j;
}

// The full 15 x 9 Plus Jacobian at delta = 0, column-major.
inline Eigen::Matrix<double, kAmbient, kWaypointTangentDim> plus_jacobian(const double* x) {
  Eigen::Matrix<double, kAmbient, kWaypointTangentDim> j = Eigen::Matrix<double, kAmbient, 9>::Zero();
  j.block<3, 3>(0, 0).setIdentity();
  j.block<9, 3>(kRotation, 3) = rotation_plus_jacobian(x + kRotation);
  j.block<3, 3>(kBase, 6).setIdentity();
  return j;
}

// A waypoint under emma::retract, its tangent restricted to the free components of the problem's mask.
class WaypointManifold final : public ceres::Manifold {
 public:
  explicit WaypointManifold(const std::uint8_t* free) {
    for (int c = 0; c < kWaypointTangentDim; ++c)
      if (free[c]) free_.push_back(c);
  }
  int AmbientSize() const override { return kAmbient; }
  int TangentSize() const override { return static_cast<int>(free_.size()); }

  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
    double full[kWaypointTangentDim] = {};
    for (std::size_t k = 0; k < free_.size(); ++k) full[free_[k]] = delta[k];
    emma::Waypoint w;
    from_ambient(x, w);
    emma::retract(w, full);
    to_ambient(w, x_plus_delta);
    return true;
  }

  bool PlusJacobian(const double* x, double* jacobian) const override {
    const auto full = plus_jacobian(x);
    const int t = TangentSize();
    for (int row = 0; row < kAmbient; ++row)
      for (int k = 0; k < t; ++k) jacobian[row * t + k] = full(row, free_[k]);
    return true;
  }

  bool Minus(const double* y, const double* x, double* y_minus_x) const override {
    double full[kWaypointTangentDim];
    for (int c = 0; c < 3; ++c) full[c] = y[c] - x[c];
    Eigen::Map<Eigen::Vector3d> rotation(full + 3);
    rotation = emma::so3::log(Eigen::Map<const Eigen::Matrix3d>(y + kRotation) *
                              Eigen::Map<const Eigen::Matrix3d>(x + kRotation).transpose());
    for (int c = 0; c < 3; ++c) full[6 + c] = y[kBase + c] - x[kBase + c];
    for (std::size_t k = 0; k < free_.size(); ++k) y_minus_x[k] = full[free_[k]];
    return true;
  }

  // d Minus(y, x) / d y at y = x: the pseudo-inverse of the Plus Jacobian (rotation part: its transpose / 2).
  bool MinusJacobian(const double* x, double* jacobian) const override {
    Eigen::Matrix<double, kWaypointTangentDim, kAmbient> full = plus_jacobian(x).transpose();
    full.block<3, 9>(3, kRotation) *= 0.5;
    for (std::size_t k = 0; k < free_.size(); ++k)
      for (int col = 0; col < kAmbient; ++col) jacobian[k * kAmbient + col] = full(free_[k], col);
    return true;
  }

 private:
  std::vector<int> free_;
};

// One residual block of the PathProblem over its span's waypoint blocks.
class ResidualBlockCost final : public ceres::CostFunction {
 public:
  ResidualBlockCost(emma::PathProblem& problem, emma::Path& path, int block)
      : problem_(problem), path_(path), block_(block), shape_(problem.residual_block(block)) {
    set_num_residuals(shape_.rows);
    for (int k = 0; k < shape_.block_span; ++k) mutable_parameter_block_sizes()->push_back(kAmbient);
    tangent_jacobian_.resize(static_cast<std::size_t>(shape_.rows) * shape_.block_span * kWaypointTangentDim);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    // The state is whatever Ceres passes (the evaluation callback has synced the whole path already, but
    // Ceres' gradient checker, for one, evaluates perturbed blocks without it).
    const int span = shape_.block_span;
    bool any = false;
    for (int k = 0; k < span; ++k) {
      from_ambient(parameters[k], path_[shape_.first_block + k]);
      any = any || (jacobians != nullptr && jacobians[k] != nullptr);
    }
    if (problem_.evaluate(block_, residuals, any ? tangent_jacobian_.data() : nullptr, nullptr) !=
        emma::Status::kOk)
      return false;
    if (!any) return true;
    const int rows = shape_.rows, cols = span * kWaypointTangentDim;
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const Eigen::Map<const RowMajor> jt(tangent_jacobian_.data(), rows, cols);
    for (int k = 0; k < span; ++k) {
      if (jacobians[k] == nullptr) continue;
      Eigen::Map<RowMajor> ja(jacobians[k], rows, kAmbient);
      const int c = k * kWaypointTangentDim;
      ja.leftCols<3>() = jt.middleCols<3>(c);
      ja.middleCols<9>(kRotation) =
          0.5 * jt.middleCols<3>(c + 3) * rotation_plus_jacobian(parameters[k] + kRotation).transpose();
      ja.rightCols<3>() = jt.middleCols<3>(c + 6);
    }
    return true;
  }

 private:
  emma::PathProblem& problem_;
  emma::Path& path_;
  int block_;
  emma::ResidualBlockShape shape_;
  mutable std::vector<double> tangent_jacobian_;  // single-threaded solve (num_threads = 1)
};

// Before each evaluation: the path takes the evaluation point (Ceres has copied it into the user's parameter
// blocks); at states where Ceres linearises (accepted ones), the Eq. (15) multiplier update runs first, as
// lm_sparse's prepare_iteration() does.
class PrepareCallback final : public ceres::EvaluationCallback {
 public:
  PrepareCallback(emma::PathProblem& problem, emma::Path& path, const std::vector<double>& state)
      : problem_(problem), path_(path), state_(state) {}
  void PrepareForEvaluation(bool evaluate_jacobians, bool) override {
    for (std::size_t i = 0; i < path_.size(); ++i) from_ambient(state_.data() + i * kAmbient, path_[i]);
    if (evaluate_jacobians) problem_.prepare_iteration();
  }

 private:
  emma::PathProblem& problem_;
  emma::Path& path_;
  const std::vector<double>& state_;
};

inline ceres::Solver::Options ceres_options(int max_iterations) {
  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  o.sparse_linear_algebra_library_type = ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)
                                             ? ceres::SUITE_SPARSE
                                             : ceres::EIGEN_SPARSE;
  o.num_threads = 1;
  // As lm_sparse's defaults (plugins/lm_sparse/lm_sparse.cpp) where they match: at most `max_iterations`
  // steps, relative cost decrease 1e-8 (lm_sparse: 1e-6), max |J^T r| 1e-10 (the same number under either
  // cost convention: Ceres' 1/2 cancels the 2 of ours), steps 1e-10 (Ceres' test is relative to |x| + tol),
  // initial damping 1e-4 = 1 / radius, damping up to 1e16. The LM diagonal is clamped to [1e-6, 1e32] in both
  // (Ceres' defaults).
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

// A SolverInstance as a Ceres problem: one parameter block per waypoint (fully held ones constant), one
// residual block per problem block. reset() puts the initial path back (untimed in the benchmarks).
class CeresPath {
 public:
  explicit CeresPath(SolverInstance& instance)
      : instance_(instance),
        parameters_(instance.path.size() * kAmbient),
        callback_(instance.problem, instance.path, parameters_),
        problem_(problem_options(callback_)) {
    const int n = static_cast<int>(instance.path.size());
    const std::uint8_t* free = instance.problem.free_mask();
    for (int i = 0; i < n; ++i) {
      double* block = parameters_.data() + static_cast<std::size_t>(i) * kAmbient;
      problem_.AddParameterBlock(block, kAmbient);
      const std::uint8_t* f = free + static_cast<std::ptrdiff_t>(i) * kWaypointTangentDim;
      int free_count = 0;
      for (int c = 0; c < kWaypointTangentDim; ++c) free_count += f[c] ? 1 : 0;
      if (free_count == 0) {
        problem_.SetParameterBlockConstant(block);
      } else {
        problem_.SetManifold(block, new WaypointManifold(f));
      }
    }
    std::vector<double*> blocks;
    for (int r = 0; r < instance.problem.residual_block_count(); ++r) {
      const ResidualBlockShape s = instance.problem.residual_block(r);
      blocks.clear();
      for (int k = 0; k < s.block_span; ++k)
        blocks.push_back(parameters_.data() + static_cast<std::size_t>(s.first_block + k) * kAmbient);
      problem_.AddResidualBlock(new ResidualBlockCost(instance.problem, instance.path, r), nullptr, blocks);
    }
  }

  void reset() {
    instance_.reset();
    for (std::size_t i = 0; i < instance_.path.size(); ++i)
      to_ambient(instance_.initial[i], parameters_.data() + i * kAmbient);
  }

  void solve(const ceres::Solver::Options& options, ceres::Solver::Summary& summary) {
    ceres::Solve(options, &problem_, &summary);
  }

  // The benchmark's timed loop, as time_solves (solver_instance.hpp): each solve from the initial path.
  ceres::Solver::Summary time_solves(benchmark::State& state, const ceres::Solver::Options& options) {
    ceres::Solver::Summary summary;
    for (auto _ : state) {
      state.PauseTiming();
      reset();
      state.ResumeTiming();
      solve(options, summary);
      benchmark::ClobberMemory();
    }
    return summary;
  }

 private:
  static ceres::Problem::Options problem_options(PrepareCallback& callback) {
    ceres::Problem::Options o;
    o.evaluation_callback = &callback;
    return o;
  }

  SolverInstance& instance_;
  std::vector<double> parameters_;
  PrepareCallback callback_;
  ceres::Problem problem_;  // owns the cost functions and manifolds
};

}  // namespace emma::bench
