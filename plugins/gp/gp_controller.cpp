// Plugin gp (Controller, chassis and arm): the GP baseline of the paper (Sec. V), Go Fetch! (Zimmermann et
// al. 2021) with perceptive MPC (Pankert and Hutter 2020) on OCS2, here a whole-body receding-horizon
// kinematic MPC over the tracked chassis as a unicycle and the arm's joints, re-solved at rate_hz by a
// Gauss-Newton SQP on DenseQp. README.md beside this file gives the model, the cost, the constraints and the
// parameters. This file: the Controller interface and the solve loop; gp_qp.cpp assembles the QP.
//
// A NaN/Inf input or an EE further than max_position_error from its reference stops chassis and arm
// (kDiverged). tick() allocates nothing: every buffer has a fixed capacity or is sized in make_workspace().
#include <algorithm>
#include <chrono>
#include <cmath>

#include "emma/plugin_common/solve_schedule.hpp"
#include "emma/plugin_export.hpp"
#include "gp.hpp"
#include "gp_rollout.hpp"

namespace emma::gp {

std::unique_ptr<Workspace> Gp::make_workspace() const {
  auto w = std::make_unique<GpWorkspace>();
  const int m = model_->dof() + 2, size = m * horizon_;
  w->qp.resize(size, 0);
  w->u.setZero(size);
  w->nominal.setZero(size);
  w->u_ref.setZero(size);
  w->lb.resize(size);
  w->ub.resize(size);
  for (int k = 0; k < horizon_; ++k) {
    for (int i = 0; i < m; ++i) {
      const double v = model_->velocity_limits()[std::min(i, model_->dof() - 1)];
      const double limit = i < model_->dof() ? (v > 0.0 ? v : HUGE_VAL) : i == m - 2 ? v_max_ : omega_max_;
      w->lb[k * m + i] = -limit;
      w->ub[k * m + i] = limit;
    }
  }
  w->last.setZero(m);
  for (Sensitivity& s : w->sensitivity) s.setZero(3, size);
  for (JointVector& q : w->q) q.setZero(model_->dof());
  w->rows.setZero(kMaxStepRows, size);
  w->residual.setZero(kMaxStepRows);
  return w;
}

Status Gp::reset(const PathView& reference, Workspace& workspace) const {
  auto& w = static_cast<GpWorkspace&>(workspace);
  if (reference.data == nullptr || reference.size < 1) return Status::kInvalidInput;
  for (int i = 0; i < reference.size; ++i)  // the joint path: the posture term and the input reference
    if (reference[i].q.size() != model_->dof() || !reference[i].q.allFinite()) return Status::kInvalidInput;
  w.path = reference;
  w.cursor_now.reset();
  w.cursor.reset();
  w.last.setZero();
  w.has_solution = false;
  return Status::kOk;
}

Status Gp::tick(const ControllerInput& in, ControllerOutput& out, Workspace& workspace) const noexcept {
  auto& w = static_cast<GpWorkspace&>(workspace);
  const int n = model_->dof(), m = n + 2;
  out.channels = kChannelBase | kChannelArm;
  out.qdot_command.setZero(n);
  out.v = out.omega = 0.0;
  out.solve_seconds = 0.0;
  // Sensor guard: a NaN or Inf anywhere stops chassis and arm this tick; the next sane tick solves afresh.
  if (!input_is_finite(in, n)) {
    w.has_solution = false;
    return Status::kDiverged;
  }
  w.cursor_now.sample(w.path, in.t, w.reference);
  const Eigen::Vector3d ee = model_->ee_pose_world(in.world_T_chassis, in.q).translation();
  if (!((ee - w.reference.ee.translation()).norm() <= max_error_)) {
    w.has_solution = false;
    return Status::kDiverged;
  }

  Status status = Status::kOk;
  if (solve_due(w.has_solution, w.solve_time, in.t, period_)) {
    const auto start = std::chrono::steady_clock::now();
    status = solve(in, w);
    out.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (status != Status::kOk && status != Status::kNotConverged) {
      w.has_solution = false;
      return status;
    }
  }
  // Play the solution in real time: the step of the horizon that t lies in.
  const int j = std::clamp(static_cast<int>(std::floor((in.t - w.solve_time) / dt_ + 1e-9)), 0, horizon_ - 1);
  const auto u = w.u.segment(j * m, m).cwiseMax(w.lb.segment(j * m, m)).cwiseMin(w.ub.segment(j * m, m));
  out.qdot_command = u.head(n);
  out.v = u[n];
  out.omega = u[n + 1];
  w.last = u;
  return status;
}

Status Gp::solve(const ControllerInput& in, GpWorkspace& w) const {
  const int n = model_->dof(), m = n + 2, size = m * horizon_;
  const Pose2 start = planar_pose(in.world_T_chassis);

  // The reference's inputs over the horizon (v along the reference's heading) and the warm start.
  for (int k = 0; k < horizon_; ++k) {
    w.cursor.sample(w.path, in.t + k * dt_, w.reference);
    const ReferenceSample& r = w.reference;
    w.u_ref.segment(k * m, n) = r.qdot;
    w.u_ref[k * m + n] = std::cos(r.base.yaw) * r.base_rate.x() + std::sin(r.base.yaw) * r.base_rate.y();
    w.u_ref[k * m + n + 1] = r.base_rate.z();
  }
  if (w.has_solution && in.t >= w.solve_time) {
    // The previous solution moved to the new time, linearly between its steps, held after its end.
    const double shift = (in.t - w.solve_time) / dt_;
    for (int k = horizon_ - 1; k >= 0; --k) {
      const double s = shift + k;
      const int i = std::min(static_cast<int>(s), horizon_ - 1), next = std::min(i + 1, horizon_ - 1);
      const double a = std::min(s - i, 1.0);
      w.nominal.segment(k * m, m) = (1.0 - a) * w.u.segment(i * m, m) + a * w.u.segment(next * m, m);
    }
  } else {
    w.nominal = w.u_ref;
    w.last.setZero();
    w.last.head(n) = in.qdot;
  }
  w.nominal = w.nominal.cwiseMax(w.lb).cwiseMin(w.ub);

  Status status = Status::kOk;
  for (int iteration = 0; iteration < iterations_; ++iteration) {
    roll_out(start, in.q, n, horizon_, dt_, w);
    Qp& qp = w.qp;
    qp.resize(size, 0);
    for (int k = 1; k <= horizon_; ++k) add_step(in.world_T_chassis, start, in.t, k, w);
    add_input_terms(w);
    qp.H.diagonal().array() += damping_;
    qp.lb = w.lb - w.nominal;
    qp.ub = w.ub - w.nominal;
    add_joint_limits(w);
    Qp::Result result = qp.solve(max_qp_iterations_);
    if (result != Qp::Result::kOptimal && qp.rows > 0) {  // the bounds alone are always consistent
      status = Status::kNotConverged;
      qp.rows = 0;
      result = qp.solve(max_qp_iterations_);
    }
    if (result != Qp::Result::kOptimal) status = Status::kNotConverged;
    if (!qp.x.allFinite()) return Status::kDiverged;
    w.nominal = (w.nominal + qp.x).cwiseMax(w.lb).cwiseMin(w.ub);
  }
  w.u = w.nominal;
  w.solve_time = in.t;
  w.has_solution = true;
  return status;
}

}  // namespace emma::gp

namespace emma {
namespace {

const PluginDescriptor kPlugins[] = {describe<gp::Gp>(
    "gp",
    "GP baseline: whole-body receding-horizon kinematic MPC (unicycle chassis + arm joints), EE pose "
    "tracking with soft fixed-pose windows, soft obstacle costs, Gauss-Newton SQP on DenseQp",
    gp::kParams)};

}  // namespace
}  // namespace emma

EMMA_PLUGIN_LIBRARY("0.1.0", emma::kPlugins)
