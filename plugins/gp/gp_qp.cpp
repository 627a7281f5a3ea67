// gp's QP at the nominal inputs, condensed to the inputs alone: each step's residual rows (EE pose, base and
// joint paths, obstacles) linearised through the roll-out's sensitivities, the input effort and rate terms
// (exact: quadratic in the inputs), and the predicted joints' limit rows.
#include <cmath>

#include "emma/sdk/math/so3.hpp"
#include "gp.hpp"
#include "gp_rollout.hpp"

namespace emma::gp {
namespace {

constexpr double kPostureReach = 0.01;  // m: the reference's joints reach its EE (FK on its base) this close

}  // namespace

// A point's row of the obstacle cost at step k (position p of the point, its Jacobian jp on the inputs),
// appended to the step's rows when the point is within `clearance`.
template <class PositionJacobian>
void Gp::add_obstacle(const Eigen::Vector3d& p, const PositionJacobian& jp, double clearance, int columns,
                      int& row, GpWorkspace& w) const {
  Eigen::Vector3d gradient;
  const double d = field_->distance_and_gradient(p, gradient);
  if (!(d < clearance) || gradient.squaredNorm() <= 0.25 || row >= kMaxStepRows) return;
  const double s = std::sqrt(w_obstacle_);
  w.residual[row] = s * (clearance - d);
  w.rows.row(row).head(columns).noalias() = -s * gradient.transpose() * jp;
  ++row;
}

// The residual rows of step k (the state after k inputs) into H and g: EE pose, base path, joint path,
// obstacles.
void Gp::add_step(const Eigen::Isometry3d& measured, const Pose2& start, double t, int k,
                  GpWorkspace& w) const {
  const int n = model_->dof(), m = n + 2, columns = m * k;  // inputs 0..k-1 move the state of step k
  w.cursor.sample(w.path, t + k * dt_, w.reference);
  const ReferenceSample& r = w.reference;
  const Pose2& b = w.base[k];
  const Sensitivity& s = w.sensitivity[k];
  const Eigen::Isometry3d chassis = predicted_chassis(measured, start, b);
  Eigen::Isometry3d arm_base_T_ee;
  Jacobian arm;
  model_->fk_jacobian(w.q[k], arm_base_T_ee, arm, JacobianFrame::kArmBase);
  const Eigen::Isometry3d world_T_arm_base = chassis * model_->chassis_T_arm_base();
  const Eigen::Isometry3d world_T_ee = world_T_arm_base * arm_base_T_ee;
  const Eigen::Vector3d lever = world_T_ee.translation() - chassis.translation();

  // d EE / d [x, y, yaw] (world [linear; angular]) and d EE / d q (world) for the step's state.
  Eigen::Matrix<double, 6, 3> ee_base = Eigen::Matrix<double, 6, 3>::Zero();
  ee_base(0, 0) = 1.0;
  ee_base(1, 1) = 1.0;
  ee_base.col(2) << -lever.y(), lever.x(), 0.0, 0.0, 0.0, 1.0;
  Jacobian ee_q(6, n);
  ee_q.topRows<3>().noalias() = world_T_arm_base.linear() * arm.topRows<3>();
  ee_q.bottomRows<3>().noalias() = world_T_arm_base.linear() * arm.bottomRows<3>();

  auto& rows = w.rows;
  rows.topLeftCorner(kMaxStepRows, columns).setZero();
  // EE pose: rows 0..5, unweighted first (the obstacle row reuses the position part).
  rows.topLeftCorner(6, columns).noalias() = ee_base * s.leftCols(columns);
  for (int j = 0; j < k; ++j) rows.block(0, j * m, 6, n) += dt_ * ee_q;
  int row = 6;
  if (field_ != nullptr) {
    add_obstacle(world_T_ee.translation(), rows.topLeftCorner(3, columns), ee_clearance_, columns, row, w);
    for (const Eigen::Vector3d& point : base_points_) {
      const Eigen::Vector3d p = chassis * point;
      Eigen::Matrix<double, 3, 3> p_base = Eigen::Matrix3d::Identity();
      p_base.col(2) << -(p - chassis.translation()).y(), (p - chassis.translation()).x(), 0.0;
      add_obstacle(p, p_base * s.leftCols(columns), base_clearance_, columns, row, w);
    }
  }
  const double factor = r.fixed ? fixed_factor_ : 1.0;
  const bool last = k == horizon_;
  const double sp = std::sqrt((w_position_ + (last ? w_final_position_ : 0.0)) * factor);
  const double so = std::sqrt((w_orientation_ + (last ? w_final_orientation_ : 0.0)) * factor);
  const so3::AngleAxis rotation_error = so3::log_angle_axis(world_T_ee.linear() * r.ee.linear().transpose());
  w.residual.head<3>() = sp * (world_T_ee.translation() - r.ee.translation());
  w.residual.segment<3>(3) = so * rotation_error.angle * rotation_error.axis;
  rows.topLeftCorner(3, columns) *= sp;
  rows.block(3, 0, 3, columns) *= so;
  // The chassis towards the reference's base path, the joints towards its joint path.
  if (w_base_ > 0.0 || w_yaw_ > 0.0) {
    const double sb = std::sqrt(w_base_), sy = std::sqrt(w_yaw_);
    w.residual.segment<3>(row) << sb * (b.x - r.base.x), sb * (b.y - r.base.y),
        sy * wrap_angle(b.yaw - r.base.yaw);
    rows.block(row, 0, 2, columns) = sb * s.topRows<2>().leftCols(columns);
    rows.block(row + 2, 0, 1, columns) = sy * s.row(2).head(columns);
    row += 3;
  }
  // The joint path only where it reaches the reference's EE: a task's uniform posture does not reach a
  // fixed pose (nor the EE's way onto it), and a pull to it there fights the EE term.
  if (w_posture_ > 0.0 &&
      (model_->ee_pose_world(to_isometry(r.base), r.q).translation() - r.ee.translation()).norm() <=
          kPostureReach) {
    const double sq = std::sqrt(w_posture_);
    w.residual.segment(row, n) = sq * (w.q[k] - r.q);
    for (int j = 0; j < k; ++j) rows.block(row, j * m, n, n).diagonal().setConstant(sq * dt_);
    row += n;
  }
  const auto jk = rows.topLeftCorner(row, columns);
  Qp& qp = w.qp;
  qp.H.topLeftCorner(columns, columns).noalias() += jk.transpose() * jk;
  qp.g.head(columns).noalias() += jk.transpose() * w.residual.head(row);
}

// Input effort (towards the reference's velocities) and rate (from the command being played) into H and g,
// exact: both are quadratic in the inputs.
void Gp::add_input_terms(GpWorkspace& w) const {
  const int n = model_->dof(), m = n + 2;
  Qp& qp = w.qp;
  for (int k = 0; k < horizon_; ++k) {
    for (int i = 0; i < m; ++i) {
      const int a = k * m + i;
      const double effort = i < n ? w_joint_speed_ : i == n ? w_linear_speed_ : w_angular_speed_;
      const double rate = i < n ? w_joint_rate_ : i == n ? w_linear_rate_ : w_angular_rate_;
      qp.H(a, a) += effort;
      qp.g[a] += effort * (w.nominal[a] - w.u_ref[a]);
      const double previous = k == 0 ? w.last[i] : w.nominal[a - m];
      const double change = w.nominal[a] - previous;
      qp.H(a, a) += rate;
      qp.g[a] += rate * change;
      if (k > 0) {
        qp.H(a - m, a - m) += rate;
        qp.H(a, a - m) -= rate;
        qp.H(a - m, a) -= rate;
        qp.g[a - m] -= rate * change;
      }
    }
  }
}

// The predicted joints within their limits less the margin, as rows on the step dx: for joint i at step k,
// dt sum_(j < k) dqdot_ij <= upper - margin - q_ik (and likewise the lower limit).
void Gp::add_joint_limits(GpWorkspace& w) const {
  const int n = model_->dof(), m = n + 2;
  Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxInputs> a(1, m * horizon_);
  for (int k = 1; k <= horizon_; ++k) {
    for (int i = 0; i < n; ++i) {
      const double upper = model_->upper_limits()[i] - limit_margin_;
      const double lower = model_->lower_limits()[i] + limit_margin_;
      const double q = w.q[k][i];
      for (const double sign : {1.0, -1.0}) {
        const double room = sign > 0.0 ? upper - q : q - lower;
        if (!std::isfinite(room) || room > limit_band_) continue;
        a.setZero();
        for (int j = 0; j < k; ++j) a[j * m + i] = sign * dt_;
        if (!w.qp.add_row(a, room)) return;
      }
    }
  }
}

}  // namespace emma::gp
