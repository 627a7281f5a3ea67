// Plugin redyn (Controller, chassis and arm): the ReDyn baseline of the paper (Sec. V), Limerick et al.'s
// reactive mobile manipulation on Haviland's holistic reactive QP controller, for a tracked base: each tick
// one QP over the arm's joint speeds and the chassis' v and omega, with an EE velocity servo, manipulability,
// joint-limit and distance dampers, solved by DenseQp. README.md beside this file gives the QP, the choices
// and the parameters.
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "emma/controller.hpp"
#include "emma/distance_field.hpp"
#include "emma/param_spec.hpp"
#include "emma/plugin_common/whole_body.hpp"
#include "emma/plugin_export.hpp"
#include "emma/sdk/math/dense_qp.hpp"
#include "emma/sdk/math/so3.hpp"
#include "emma/sdk/reference.hpp"
#include "emma/sdk/robot_model.hpp"
#include "redyn_params.hpp"

namespace emma {
namespace {

constexpr int kMaxVariables = kMaxDof + 2;
constexpr int kMaxRows = 1 + kMaxBasePoints;
constexpr int kMaxIterations = 100;
constexpr double kManipulabilityStep = 1e-6;  // rad, forward-difference step of grad m

using Qp = DenseQp<kMaxVariables, kMaxRows>;
using WholeBodyJacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::ColMajor, 6, kMaxVariables>;

// Yoshikawa's manipulability of a 6 x n Jacobian, n >= 6.
double manipulability(const Jacobian& j) {
  const Eigen::Matrix<double, 6, 6> jjt = j * j.transpose();
  return std::sqrt(std::max(0.0, jjt.determinant()));
}

class RedynWorkspace final : public Workspace {
 public:
  Qp qp;
  ReferenceCursor cursor;
  ReferenceSample reference;
  PathView path;
  Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxVariables, 1> last, lb, ub;
  double last_t = 0.0;
  bool started = false;
};

class Redyn final : public Controller {
 public:
  explicit Redyn(const PluginContext& c)
      : model_(c.robot()),
        k_p_(c.parameters().get_double("position_gain")),
        k_r_(c.parameters().get_double("orientation_gain")),
        feedforward_(c.parameters().get_bool("feedforward")),
        slack_(c.parameters().get_double("slack_weight")),
        error_scaling_(c.parameters().get_bool("error_scaling")),
        error_floor_(c.parameters().get_double("error_floor")),
        joint_weight_(c.parameters().get_double("joint_weight")),
        linear_weight_(c.parameters().get_double("linear_weight")),
        angular_weight_(c.parameters().get_double("angular_weight")),
        lambda_m_(c.parameters().get_double("manipulability_gain")),
        base_weight_(c.parameters().get_double("base_tracking_weight")),
        along_gain_(c.parameters().get_double("base_along_gain")),
        cross_gain_(c.parameters().get_double("base_cross_gain")),
        heading_gain_(c.parameters().get_double("base_heading_gain")),
        joint_influence_(c.parameters().get_double("joint_influence")),
        joint_stop_(c.parameters().get_double("joint_stop")),
        joint_gain_(c.parameters().get_double("joint_damper_gain")),
        xi_(c.parameters().get_double("obstacle_damper_gain")),
        ee_influence_(c.parameters().get_double("ee_influence")),
        ee_stop_(c.parameters().get_double("ee_stop")),
        base_influence_(c.parameters().get_double("base_influence")),
        base_stop_(c.parameters().get_double("base_stop")),
        v_max_(c.parameters().get_double("v_max")),
        omega_max_(c.parameters().get_double("omega_max")),
        linear_accel_(c.parameters().get_double("linear_acceleration_max")),
        angular_accel_(c.parameters().get_double("angular_acceleration_max")),
        joint_accel_(c.parameters().get_double("joint_acceleration_max")),
        max_error_(c.parameters().get_double("max_position_error")) {
    if (model_ == nullptr)
      throw std::runtime_error("redyn needs the robot model (load it through a manifest)");
    if (model_->dof() < 6) throw std::runtime_error("redyn: the arm needs at least 6 joints");
    if (!(joint_stop_ < joint_influence_) || !(ee_stop_ < ee_influence_) || !(base_stop_ < base_influence_))
      throw std::runtime_error("redyn: every stop distance must be below its influence distance");
    field_ = find_field(c, "redyn");
    base_points_ = read_base_points(c, "redyn");
  }

  std::uint8_t channels() const noexcept override { return kChannelBase | kChannelArm; }

  std::unique_ptr<Workspace> make_workspace() const override {
    auto w = std::make_unique<RedynWorkspace>();
    w->qp.resize(model_->dof() + 2, 0);
    w->last.setZero(model_->dof() + 2);
    return w;
  }

  Status reset(const PathView& reference, Workspace& workspace) const override {
    auto& w = static_cast<RedynWorkspace&>(workspace);
    if (reference.size < 1) return Status::kInvalidInput;
    w.path = reference;
    w.cursor.reset();
    w.last.setZero();
    w.started = false;
    return Status::kOk;
  }

  Status tick(const ControllerInput& in, ControllerOutput& out,
              Workspace& workspace) const noexcept override {
    const auto start = std::chrono::steady_clock::now();
    auto& w = static_cast<RedynWorkspace&>(workspace);
    const int n = model_->dof(), nx = n + 2;
    out.channels = kChannelBase | kChannelArm;
    out.qdot_command.setZero(n);
    out.v = out.omega = 0.0;
    // Sensor guard: a NaN or Inf anywhere stops chassis and arm this tick.
    if (!input_is_finite(in, n)) return Status::kDiverged;
    w.cursor.sample(w.path, in.t, w.reference);
    const ReferenceSample& r = w.reference;

    // Whole-body Jacobian in the world frame at the EE origin: arm joints, then v and omega.
    Eigen::Isometry3d arm_base_T_ee;
    Jacobian arm;
    model_->fk_jacobian(in.q, arm_base_T_ee, arm, JacobianFrame::kArmBase);
    const Eigen::Isometry3d world_T_arm_base = in.world_T_chassis * model_->chassis_T_arm_base();
    const Eigen::Isometry3d world_T_ee = world_T_arm_base * arm_base_T_ee;
    const Eigen::Matrix3d& rotation = world_T_arm_base.linear();
    const Eigen::Vector3d chassis = in.world_T_chassis.translation();
    const Eigen::Vector3d forward = in.world_T_chassis.linear().col(0),
                          up = in.world_T_chassis.linear().col(2);
    WholeBodyJacobian j(6, nx);
    j.topLeftCorner(3, n).noalias() = rotation * arm.topRows<3>();
    j.bottomLeftCorner(3, n).noalias() = rotation * arm.bottomRows<3>();
    j.col(n) << forward, Eigen::Vector3d::Zero();
    j.col(n + 1) << up.cross(world_T_ee.translation() - chassis), up;

    // The EE servo: nu = twist_ref + K [position error; rotation vector of R_ref R'].
    const Eigen::Vector3d position_error = r.ee.translation() - world_T_ee.translation();
    if (!(position_error.norm() <= max_error_)) return Status::kDiverged;
    const so3::AngleAxis rotation_error =
        so3::log_angle_axis(r.ee.linear() * world_T_ee.linear().transpose());
    Twist nu;
    nu << k_p_ * position_error, k_r_ * rotation_error.angle * rotation_error.axis;
    if (feedforward_) nu += r.ee_twist;

    // Cost: W + S J'J, c - S J' nu (the slack eliminated); with error_scaling Haviland's S = 1/e and the
    // chassis' weights over e (the base takes over far from the target, the arm close to it).
    const double scale =
        error_scaling_
            ? 1.0 / std::max(error_floor_, (world_T_ee.linear().transpose() * position_error).lpNorm<1>())
            : 1.0;
    const double slack = slack_ * scale;
    Qp& qp = w.qp;
    qp.resize(nx, 0);
    qp.H.noalias() = slack * j.transpose() * j;
    qp.H.diagonal().head(n).array() += joint_weight_;
    qp.H(n, n) += linear_weight_ * scale;
    qp.H(n + 1, n + 1) += angular_weight_ * scale;
    qp.g.noalias() = -slack * j.transpose() * nu;
    if (lambda_m_ > 0.0) {
      const double m = manipulability(arm);
      JointVector q = in.q;
      for (int i = 0; i < n; ++i) {
        q[i] += kManipulabilityStep;
        qp.g[i] -= lambda_m_ * (manipulability(model_->jacobian(q)) - m) / kManipulabilityStep;
        q[i] = in.q[i];
      }
    }
    // The tracking term scales with the chassis' weights: near the target the base keeps to its own path
    // (Limerick's chassis driving on) instead of Haviland's reaching base coming to rest.
    if (base_weight_ > 0.0) add_base_tracking(in.world_T_chassis, r, n, base_weight_ * scale, qp);

    // Bounds: speed limits and joint-limit dampers (Haviland), then the acceleration limits per tick.
    for (int i = 0; i < n; ++i) {
      const double limit = model_->velocity_limits()[i] > 0.0 ? model_->velocity_limits()[i] : HUGE_VAL;
      double lo = -limit, hi = limit;
      const double to_lower = in.q[i] - model_->lower_limits()[i];
      const double to_upper = model_->upper_limits()[i] - in.q[i];
      const double scale = joint_gain_ / (joint_influence_ - joint_stop_);
      if (to_upper < joint_influence_) hi = std::min(hi, scale * (to_upper - joint_stop_));
      if (to_lower < joint_influence_) lo = std::max(lo, -scale * (to_lower - joint_stop_));
      // Past a stop the damper may ask for more than the speed limit (or both sides meet): the limit wins.
      hi = std::max(std::min(hi, limit), -limit);
      lo = std::min(std::max(lo, -limit), hi);
      qp.lb[i] = lo;
      qp.ub[i] = hi;
    }
    qp.lb[n] = -v_max_;
    qp.ub[n] = v_max_;
    qp.lb[n + 1] = -omega_max_;
    qp.ub[n + 1] = omega_max_;
    w.lb = qp.lb;
    w.ub = qp.ub;
    const double dt = w.started ? in.t - w.last_t : 0.0;
    if (dt > 0.0) {
      for (int i = 0; i < nx; ++i) {
        const double rate = i < n ? joint_accel_ : i == n ? linear_accel_ : angular_accel_;
        double lo = std::max(qp.lb[i], w.last[i] - rate * dt);
        double hi = std::min(qp.ub[i], w.last[i] + rate * dt);
        // A band wholly beyond a bound (a damper tightened faster than the joint may brake): the bound wins.
        if (lo > hi) lo = hi = w.last[i] > qp.ub[i] ? qp.ub[i] : qp.lb[i];
        qp.lb[i] = lo;
        qp.ub[i] = hi;
      }
    }

    // Distance dampers, -grad' p_dot <= xi (d - d_s) / (d_i - d_s), at the EE and the hull's points.
    if (field_ != nullptr) {
      Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxVariables> a(1, nx);
      Eigen::Vector3d gradient;
      const Eigen::Vector3d ee = world_T_ee.translation();
      double d = field_->distance_and_gradient(ee, gradient);
      if (d < ee_influence_ && gradient.squaredNorm() > 0.25) {
        a.noalias() = -gradient.transpose() * j.topRows<3>();
        qp.add_row(a, xi_ * (d - ee_stop_) / (ee_influence_ - ee_stop_));
      }
      for (const Eigen::Vector3d& point : base_points_) {
        const Eigen::Vector3d p = in.world_T_chassis * point;
        d = field_->distance_and_gradient(p, gradient);
        if (!(d < base_influence_) || gradient.squaredNorm() <= 0.25) continue;
        a.setZero();
        a[n] = -gradient.dot(forward);
        a[n + 1] = -gradient.dot(up.cross(p - chassis));
        qp.add_row(a, xi_ * (d - base_stop_) / (base_influence_ - base_stop_));
      }
    }

    Status status = Status::kOk;
    Qp::Result result = qp.solve(kMaxIterations);
    if (result == Qp::Result::kInfeasible) {
      // The dampers only forbid approaching, and the acceleration limits give way.
      status = Status::kNotConverged;
      qp.lb = w.lb;
      qp.ub = w.ub;
      for (int k = 0; k < qp.rows; ++k) qp.b[k] = std::max(qp.b[k], 0.0);
      result = qp.solve(kMaxIterations);
    }
    if (result != Qp::Result::kOptimal) {  // the bounds alone are always consistent
      status = Status::kNotConverged;
      qp.rows = 0;
      result = qp.solve(kMaxIterations);
      if (result != Qp::Result::kOptimal) qp.x = qp.x.cwiseMax(qp.lb).cwiseMin(qp.ub);
    }
    if (!qp.x.allFinite()) return Status::kDiverged;
    w.last = qp.x;
    w.last_t = in.t;
    w.started = true;
    out.qdot_command = qp.x.head(n);
    out.v = qp.x[n];
    out.omega = qp.x[n + 1];
    out.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return status;
  }

 private:
  // 0.5 w ((v - v_d)^2 + (omega - omega_d)^2) towards the tracking law on the reference's base path
  // (Kanayama et al. 1990, with a heading term that acts also at v_ref = 0).
  void add_base_tracking(const Eigen::Isometry3d& world_T_chassis, const ReferenceSample& r, int n,
                         double weight, Qp& qp) const {
    const Eigen::Matrix3d& rc = world_T_chassis.linear();
    const double yaw = std::atan2(rc(1, 0), rc(0, 0));
    const double c = std::cos(yaw), s = std::sin(yaw);
    const double dx = r.base.x - world_T_chassis.translation().x();
    const double dy = r.base.y - world_T_chassis.translation().y();
    const double along = c * dx + s * dy, cross = -s * dx + c * dy;
    const double heading = wrap_angle(r.base.yaw - yaw);
    const double v_ref = std::cos(r.base.yaw) * r.base_rate.x() + std::sin(r.base.yaw) * r.base_rate.y();
    const double v_d = v_ref * std::cos(heading) + along_gain_ * along;
    const double omega_d = r.base_rate.z() + cross_gain_ * v_ref * cross + heading_gain_ * std::sin(heading);
    qp.H(n, n) += weight;
    qp.H(n + 1, n + 1) += weight;
    qp.g[n] -= weight * v_d;
    qp.g[n + 1] -= weight * omega_d;
  }

  const RobotModel* model_;
  const DistanceField* field_ = nullptr;
  std::vector<Eigen::Vector3d> base_points_;  // chassis frame
  double k_p_, k_r_;
  bool feedforward_;
  double slack_;
  bool error_scaling_;
  double error_floor_;
  double joint_weight_, linear_weight_, angular_weight_, lambda_m_;
  double base_weight_, along_gain_, cross_gain_, heading_gain_;
  double joint_influence_, joint_stop_, joint_gain_;
  double xi_, ee_influence_, ee_stop_, base_influence_, base_stop_;
  double v_max_, omega_max_, linear_accel_, angular_accel_, joint_accel_, max_error_;
};

const PluginDescriptor kPlugins[] = {describe<Redyn>(
    "redyn",
    "ReDyn baseline: whole-body reactive QP (Haviland's holistic controller, tracked base as v and omega): "
    "EE servo with slack, manipulability gradient, joint-limit and EE/base distance dampers",
    redyn::kParams)};

}  // namespace
}  // namespace emma

EMMA_PLUGIN_LIBRARY("0.1.0", emma::kPlugins)
