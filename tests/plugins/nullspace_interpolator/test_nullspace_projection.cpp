// nullspace_interpolator's kinematics (Eq. 18-21, nullspace_projection.hpp): the base Jacobian J_g^b by
// finite differences, the minimum-norm solve, and the projected step leaving the plane only at second order.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "nullspace_paths.hpp"

namespace emma {
namespace {

using namespace nullspace_test;  // the suite's helpers

// J_g^b (Eq. 18) against central differences of world_T_chassis(q) = world_T_ee * chassis_T_ee(q)^-1.
TEST(NullspaceProjection, BaseJacobianMatchesFiniteDifferences) {
  const Loaded l = load();
  const RobotModel& m = l.robot->model();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    JointVector q(6);
    for (int j = 0; j < 6; ++j) q[j] = u(rng);
    const Eigen::Isometry3d world_T_ee = to_isometry(Pose2{u(rng), u(rng), u(rng)}) * chassis_T_ee(m, q);
    Jacobian jb;
    Eigen::Isometry3d world_T_chassis;
    nullspace::base_jacobian(m, world_T_ee, q, jb, world_T_chassis);
    ASSERT_LE(pose_distance(world_T_chassis, nullspace::chassis_pose(m, world_T_ee, q)), 1e-12);
    constexpr double kH = 1e-6;
    for (int j = 0; j < 6; ++j) {
      JointVector qp = q, qm = q;
      qp[j] += kH;
      qm[j] -= kH;
      const Eigen::Isometry3d tp = nullspace::chassis_pose(m, world_T_ee, qp);
      const Eigen::Isometry3d tm = nullspace::chassis_pose(m, world_T_ee, qm);
      Twist fd;
      fd.head<3>() = (tp.translation() - tm.translation()) / (2 * kH);
      const Eigen::AngleAxisd w(tp.linear() * tm.linear().transpose());  // world-frame rotation increment
      fd.tail<3>() = w.angle() * w.axis() / (2 * kH);
      worst = std::max(worst, (fd - jb.col(j)).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LE(worst, 1e-7);
  std::printf("J_g^b vs central differences: max error %.2e\n", worst);
}

// Eq. (18)-(21): a step eps * P v moves the base's z, roll, pitch at O(eps^2) only, x, y, yaw at O(eps).
// `cols` orthonormal columns of length `rows` (Gram-Schmidt on normal samples).
Eigen::MatrixXd orthonormal_columns(int rows, int cols, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd q(rows, cols);
  for (int c = 0; c < cols; ++c) {
    Eigen::VectorXd v(rows);
    for (int r = 0; r < rows; ++r) v[r] = n(rng);
    for (int k = 0; k < c; ++k) v -= q.col(k).dot(v) * q.col(k);
    q.col(c) = v.normalized();
  }
  return q;
}

// min_norm_solve's two ways (Cholesky where every direction is kept, the eigen-decomposition near a rank
// loss) against the truncated pseudo-inverse of A = U diag(sigma) V^T built from known singular values: all
// kept, one zero (a rank loss), one 1e-8 (below the tolerance: dropped).
TEST(NullspaceProjection, MinimumNormSolveIsTheTruncatedPseudoInverse) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> sigma_of(0.1, 2.0);
  std::normal_distribution<double> n(0.0, 1.0);
  const double tolerance = 1e-6;
  for (int trial = 0; trial < 300; ++trial) {
    const int rows = 3 + trial % 2;
    const Eigen::MatrixXd u = orthonormal_columns(rows, rows, rng), v = orthonormal_columns(6, rows, rng);
    Eigen::VectorXd sigma(rows), b(rows);
    for (int k = 0; k < rows; ++k) {
      sigma[k] = sigma_of(rng);
      b[k] = n(rng);
    }
    const int kind = trial % 3;  // 0 full rank, 1 a zero singular value, 2 one below the tolerance
    if (kind == 1) sigma[rows - 1] = 0.0;
    if (kind == 2) sigma[rows - 1] = 1e-8;
    const nullspace::ConstraintJacobian a = u * sigma.asDiagonal() * v.transpose();
    Eigen::VectorXd inverse(rows);
    for (int k = 0; k < rows; ++k) inverse[k] = sigma[k] > tolerance ? 1.0 / sigma[k] : 0.0;
    const Eigen::VectorXd expected = v * inverse.asDiagonal() * u.transpose() * b;
    const JointVector x = nullspace::min_norm_solve(a, nullspace::ConstraintVector(b), tolerance);
    ASSERT_LE((x - expected).norm(), 1e-8 * std::max(1.0, expected.norm())) << "trial " << trial;
    if (kind == 0) {
      EXPECT_LE((a * x - b).norm(), 1e-9) << "trial " << trial;
    }
  }
}

TEST(NullspaceProjection, ProjectedStepLeavesThePlaneOnlyAtSecondOrder) {
  const Loaded l = load();
  const RobotModel& m = l.robot->model();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  std::normal_distribution<double> n(0.0, 1.0);
  double worst_ratio_constrained = 0.0, worst_in_row_space = 0.0, worst_second_order_coefficient = 0.0;
  int moved_in_plane = 0;
  constexpr int kTrials = 200;
  for (int trial = 0; trial < kTrials; ++trial) {
    JointVector q(6), v(6);
    for (int j = 0; j < 6; ++j) {
      q[j] = u(rng);
      v[j] = n(rng);
    }
    v.normalize();
    const Eigen::Isometry3d world_T_ee = to_isometry(Pose2{u(rng), u(rng), u(rng)}) * chassis_T_ee(m, q);
    Jacobian jb;
    Eigen::Isometry3d world_T_chassis;
    nullspace::base_jacobian(m, world_T_ee, q, jb, world_T_chassis);
    const nullspace::ConstraintJacobian sj = nullspace::plane_rows(jb);
    const JointVector pv = nullspace::project(sj, v, 1e-6);
    worst_in_row_space = std::max(worst_in_row_space, (sj * pv).cwiseAbs().maxCoeff());
    // P is a projector: P P v = P v.
    ASSERT_LE((nullspace::project(sj, pv, 1e-6) - pv).norm(), 1e-12);
    const auto change = [&](double eps, Eigen::Vector3d& constrained, Eigen::Vector3d& free) {
      const Eigen::Isometry3d t = nullspace::chassis_pose(m, world_T_ee, q + eps * pv);
      const Eigen::Vector3d rpy = rotation_to_rpy(t.linear());
      constrained = Eigen::Vector3d(t.translation().z(), rpy.x(), rpy.y());
      const Eigen::Vector3d rpy0 = rotation_to_rpy(world_T_chassis.linear());
      free = Eigen::Vector3d(t.translation().x() - world_T_chassis.translation().x(),
                             t.translation().y() - world_T_chassis.translation().y(),
                             wrap_angle(rpy.z() - rpy0.z()));
    };
    Eigen::Vector3d c1, f1, c2, f2;
    change(1e-2, c1, f1);
    change(1e-3, c2, f2);
    // Second order: ten times smaller eps, a hundred times smaller change (up to third-order terms).
    if (c1.norm() > 1e-12) worst_ratio_constrained = std::max(worst_ratio_constrained, c2.norm() / c1.norm());
    worst_second_order_coefficient = std::max(worst_second_order_coefficient, c2.norm() / 1e-6);
    // First order in general: the free coordinates scale by ten.
    if (f1.norm() > 1e-4 && std::abs(f2.norm() / f1.norm() - 0.1) < 0.01) ++moved_in_plane;
  }
  EXPECT_LE(worst_in_row_space, 1e-12);
  EXPECT_LE(worst_ratio_constrained, 0.012);
  EXPECT_GE(moved_in_plane, kTrials * 9 / 10);
  std::printf(
      "projected step: |sJ P v| <= %.1e; z/roll/pitch change ratio for eps 1e-2 -> 1e-3: <= %.4f "
      "(second order: 0.01), |change| / eps^2 <= %.2f; x/y/yaw first order in %d of %d trials\n",
      worst_in_row_space, worst_ratio_constrained, worst_second_order_coefficient, moved_in_plane, kTrials);
}

// A path whose joints jump (0.6 rad) while the EE moves 0.3 m and turns: refined, with (1) every inserted
// EE pose on the SE(3) interpolation of the original ends, and (2) every inserted waypoint consistent
// (EE = base (+) FK(q)) with the base on the XOY plane.

}  // namespace
}  // namespace emma
