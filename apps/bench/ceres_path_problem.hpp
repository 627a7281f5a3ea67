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
Eigen::Matrix<double, 9, 3> rotation_plus_jacobian(const double* rotation) {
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
Eigen::Matrix<double, kAmbient, kWaypointTangentDim> plus_jacobian(const double* x) {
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

}  // namespace emma::bench
