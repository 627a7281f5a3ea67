// Plugin f3b (Controller, arm channel): the feedforward-feedback arm controller of the paper's isolated
// holistic control (Sec. III-D, Eq. 22-26): q_des by IK of the reference EE pose from the measured chassis
// pose, PID on q_err (Eq. 25) plus the feedforward of the base-induced EE velocity shaped by Eq. (26)'s N0
// (Eq. 22-24). README.md beside this file gives the readings chosen where the paper is silent and the
// parameters.
#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "emma/controller.hpp"
#include "emma/ik_solver.hpp"
#include "emma/param_spec.hpp"
#include "emma/plugin_export.hpp"
#include "emma/sdk/reference.hpp"
#include "emma/sdk/robot_model.hpp"

namespace emma {
namespace {

const char* const kReadings[] = {"lead", "gain", nullptr};

const ParamSpec kParams[] = {
    real_param("kp", "3.0", "1/s", "proportional gain on q_err (Table I)").range(0.0, 1e4),
    real_param("ki", "0.0", "1/s^2", "integral gain on q_err (the paper's PID; 0 as Table I gives none)")
        .range(0.0, 1e4),
    real_param("kd", "0.1", "", "derivative gain on q_err (Table I), on the filtered error rate")
        .range(0.0, 1e3),
    real_param("n0", "-0.3", "s (lead) or none (gain)",
               "DFF gain of Eq. (26) (Table I), read as n0_reading says")
        .range(-10.0, 10.0),
    string_param("n0_reading", "lead",
                 "Eq. (26): lead = -qdot_ind + n0 * d(qdot_ind)/dt; gain = n0 * qdot_ind")
        .choices(kReadings),
    bool_param("feedforward", "true", "false: feedback only (the FB controller of the ablation, Sec. V-C)"),
    string_param("ik", "iterative_ik",
                 "IkSolver instance (listed earlier in the manifest) giving q_des from its seed"),
    real_param("derivative_time_constant", "0.1", "s",
               "first-order filter on the error rate and on d(qdot_ind)/dt (0 = raw differences)")
        .range(0.0, 1.0),
    real_param(
        "twist_time_constant", "0.02", "s",
        "first-order filter on the measured chassis twist before Eq. (22) (0 = none): trades lag for noise")
        .range(0.0, 1.0),
    real_param("pinv_damping", "1e-3", "", "lambda of the damped pseudo-inverse of the arm Jacobian")
        .range(0.0, 1.0),
    real_param("singular_damping", "0.05", "",
               "lambda added as the arm nears a singularity: lambda^2 += singular_damping^2 (1 - (s / "
               "singular_threshold)^2) where the Jacobian's smallest singular value s is below the threshold")
        .range(0.0, 1.0),
    real_param("singular_threshold", "0.05", "",
               "smallest singular value of the arm Jacobian below which the added damping starts (0: never)")
        .range(0.0, 10.0),
    real_param("branch_jump", "0.3", "rad",
               "an IK solution seeded by q*_r this far from q in any joint is re-solved from the last q_des")
        .range(1e-3, 10.0),
    real_param("max_joint_error", "0.5", "rad",
               "divergence guard: a joint further than this from q_des stops the arm")
        .range(1e-3, 10.0),
};

// One step of a first-order low-pass filter (time constant tau) of x towards target over dt.
template <class X, class Target>
void low_pass(X& x, const Target& target, double dt, double tau) {
  x += dt / (tau + dt) * (target - x);
}

class F3bWorkspace final : public Workspace {
 public:
  std::unique_ptr<Workspace> ik_workspace;
  IkSolutions solutions;
  ReferenceCursor cursor;
  ReferenceSample reference;
  PathView path;
  JointVector q_des, error, error_rate, integral, qdot_ind, qdot_ind_rate;
  Twist twist = Twist::Zero();  // the measured chassis twist, filtered
  // Unit estimate of the eigenvector of J J^T with the smallest eigenvalue (see the singularity damping),
  // found on the first tick after a reset (started false).
  Eigen::Matrix<double, 6, 1> singular_direction;
  double last_t = 0.0;
  bool started = false;
};

class F3b final : public Controller {
 public:
  explicit F3b(const PluginContext& c)
      : model_(c.robot()),
        kp_(c.parameters().get_double("kp")),
        ki_(c.parameters().get_double("ki")),
        kd_(c.parameters().get_double("kd")),
        n0_(c.parameters().get_double("n0")),
        gain_reading_(c.parameters().get_string("n0_reading") == "gain"),
        feedforward_(c.parameters().get_bool("feedforward")),
        filter_tau_(c.parameters().get_double("derivative_time_constant")),
        twist_tau_(c.parameters().get_double("twist_time_constant")),
        damping_(c.parameters().get_double("pinv_damping")),
        singular_damping_(c.parameters().get_double("singular_damping")),
        singular_threshold_(c.parameters().get_double("singular_threshold")),
        branch_jump_(c.parameters().get_double("branch_jump")),
        max_error_(c.parameters().get_double("max_joint_error")) {
    if (model_ == nullptr) throw std::runtime_error("f3b needs the robot model (load it through a manifest)");
    const std::string& ik_name = c.parameters().get_string("ik");
    ik_ = static_cast<const IkSolver*>(c.find_instance(PluginKind::kIkSolver, ik_name));
    if (ik_ == nullptr)
      throw std::runtime_error("f3b: no IkSolver instance '" + ik_name +
                               "' listed before it in the manifest");
    if (ik_->dof() != model_->dof())
      throw std::runtime_error("f3b: IkSolver '" + ik_name + "' has another dof");
  }

  std::uint8_t channels() const noexcept override { return kChannelArm; }

  std::unique_ptr<Workspace> make_workspace() const override {
    auto w = std::make_unique<F3bWorkspace>();
    w->ik_workspace = ik_->make_workspace();
    const int n = model_->dof();
    for (JointVector* v :
         {&w->q_des, &w->error, &w->error_rate, &w->integral, &w->qdot_ind, &w->qdot_ind_rate})
      v->setZero(n);
    return w;
  }

  Status reset(const PathView& reference, Workspace& workspace) const override {
    auto& w = static_cast<F3bWorkspace&>(workspace);
    if (reference.size < 1) return Status::kInvalidInput;
    w.path = reference;
    w.cursor.reset();
    for (JointVector* v : {&w.error_rate, &w.integral, &w.qdot_ind, &w.qdot_ind_rate}) v->setZero();
    w.q_des = reference[0].q;
    w.started = false;
    return Status::kOk;
  }

  // Keeps q_des, the PID state and the twist filter: the new path starts at the measured state.
  Status switch_reference(const PathView& reference, Workspace& workspace) const override {
    auto& w = static_cast<F3bWorkspace&>(workspace);
    if (reference.size < 1) return Status::kInvalidInput;
    w.path = reference;
    w.cursor.reset();
    return Status::kOk;
  }

  Status tick(const ControllerInput& in, ControllerOutput& out,
              Workspace& workspace) const noexcept override {
    const auto start = std::chrono::steady_clock::now();
    auto& w = static_cast<F3bWorkspace&>(workspace);
    const int n = model_->dof();
    out.channels = kChannelArm;
    out.qdot_command.setZero(n);
    // Sensor guard: a NaN or Inf anywhere stops the arm this tick (zero velocity; the servos brake).
    if (!input_is_finite(in, n)) return Status::kDiverged;

    w.cursor.sample(w.path, in.t, w.reference);
    const ReferenceSample& r = w.reference;
    const Eigen::Isometry3d world_T_arm_base = in.world_T_chassis * model_->chassis_T_arm_base();

    // q_des: iterative IK from the reference EE pose and the measured base, seeded by q*_r (Sec. III-D).
    IkRequest request;
    request.target = world_T_arm_base.inverse() * r.ee;
    const auto solve_from = [&](const JointVector& seed) {
      request.seed = &seed;
      return ik_->solve(request, w.solutions, *w.ik_workspace) == Status::kOk;
    };
    // Where the chassis is off its planned pose, the solution nearest q*_r can be another IK branch than the
    // arm's (an elbow flip through full extension). Then, or when there is none, solve again from the last
    // q_des and keep the branch the arm is on. Failing both (the reference out of reach from the measured
    // base, as at full extension with the chassis behind its plan), q_des is the plan's own q*_r while the
    // arm is on its branch, so the EE stays off by the chassis' error rather than stopping; else the last
    // q_des stays. Either way the tick says not converged.
    bool solved = solve_from(r.q);
    JointVector q_des = w.solutions.items[0].q;
    if ((!solved || (q_des - in.q).cwiseAbs().maxCoeff() > branch_jump_) && solve_from(w.q_des)) {
      q_des = w.solutions.items[0].q;
      solved = true;
    }
    if (solved)
      w.q_des = q_des;
    else if ((r.q - in.q).cwiseAbs().maxCoeff() <= branch_jump_)
      w.q_des = r.q;

    // Feedback, Eq. (25): PID on q_err with the filtered error rate.
    const double dt = w.started ? in.t - w.last_t : 0.0;
    const JointVector error = w.q_des - in.q;
    if (dt > 0.0) {
      low_pass(w.error_rate, (error - w.error) / dt, dt, filter_tau_);
      w.integral += dt * error;
    }
    w.error = error;
    if ((error.cwiseAbs().array() > max_error_).any()) return Status::kDiverged;
    JointVector command = kp_ * error + ki_ * w.integral + kd_ * w.error_rate;

    if (feedforward_) {
      // Eq. (22): the EE twist the chassis induces, in the chassis frame; the chassis twist is measured in
      // the world frame at the chassis origin.
      Eigen::Isometry3d chassis_T_ee;
      Jacobian jacobian;
      model_->fk_jacobian(in.q, chassis_T_ee, jacobian, JacobianFrame::kChassis);
      chassis_T_ee = model_->chassis_T_arm_base() * chassis_T_ee;
      const Eigen::Matrix3d chassis_R_world = in.world_T_chassis.linear().transpose();
      if (!w.started)
        w.twist = in.chassis_twist;
      else if (dt > 0.0)
        low_pass(w.twist, in.chassis_twist, dt, twist_tau_);
      const Eigen::Vector3d linear = chassis_R_world * w.twist.head<3>();
      const Eigen::Vector3d angular = chassis_R_world * w.twist.tail<3>();
      Twist induced;
      induced << linear + angular.cross(chassis_T_ee.translation()), angular;
      Twist reference;
      reference << chassis_R_world * r.ee_twist.head<3>(), chassis_R_world * r.ee_twist.tail<3>();
      // Eq. (23) by the damped right pseudo-inverse: one factorisation for both twists. Near a singularity
      // (an elbow flip through full extension, which Algorithm 2 plans with the EE held) J^+ grows as 1 / s
      // and turns the measured chassis twist's noise into joint commands that swamp the feedback: the damping
      // grows there (Nakamura and Hanafusa's singularity-robust inverse), so the feedforward fades and the
      // feedback carries the arm through along q_des.
      // s^2 is read as the Rayleigh quotient of J J^T along w.singular_direction, its smallest eigenvector
      // as tracked by one step of inverse iteration per tick (the arm moves little in a millisecond): an
      // eigen-solve per tick would double the tick's time.
      Eigen::Matrix<double, 6, 6> jjt = jacobian * jacobian.transpose();
      double lambda2 = damping_ * damping_;
      if (!w.started)  // the first tick finds the direction exactly; later ticks follow it
        w.singular_direction =
            Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(jjt).eigenvectors().col(0);
      const double s2 = w.singular_direction.dot(jjt * w.singular_direction);
      const double t2 = singular_threshold_ * singular_threshold_;
      if (s2 < t2) lambda2 += singular_damping_ * singular_damping_ * (1.0 - s2 / t2);
      jjt.diagonal().array() += lambda2;
      const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> factor(jjt);
      const Eigen::Matrix<double, 6, 1> next = factor.solve(w.singular_direction);
      if (next.allFinite() && next.norm() > 0.0) w.singular_direction = next.normalized();
      const JointVector qdot_ind = jacobian.transpose() * factor.solve(induced);
      const JointVector qdot_ref = jacobian.transpose() * factor.solve(reference);
      if (dt > 0.0) low_pass(w.qdot_ind_rate, (qdot_ind - w.qdot_ind) / dt, dt, filter_tau_);
      w.qdot_ind = qdot_ind;
      // Eq. (24), (26): the compensation as n0_reading reads it, and the reference's own motion.
      command += qdot_ref;
      if (gain_reading_)
        command += n0_ * qdot_ind;
      else
        command += n0_ * w.qdot_ind_rate - qdot_ind;
    }
    w.last_t = in.t;
    w.started = true;
    if (!command.allFinite()) return Status::kDiverged;
    // Joint speed limits: scale the whole command (keeps the EE direction) rather than clip joint by joint.
    double scale = 1.0;
    for (int j = 0; j < n; ++j) {
      const double limit = model_->velocity_limits()[j];
      if (limit > 0.0 && std::abs(command[j]) * scale > limit) scale = limit / std::abs(command[j]);
    }
    out.qdot_command = scale * command;
    out.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return solved ? Status::kOk : Status::kNotConverged;
  }

 private:
  const RobotModel* model_;
  const IkSolver* ik_ = nullptr;
  double kp_, ki_, kd_, n0_;
  bool gain_reading_;  // Eq. (26): u_ff = n0 qdot_ind; otherwise the lead reading
  bool feedforward_;
  double filter_tau_, twist_tau_, damping_, singular_damping_, singular_threshold_, branch_jump_, max_error_;
};

const PluginDescriptor kPlugins[] = {describe<F3b>(
    "f3b", "F3B arm control (Eq. 22-26): IK q_des, PID on q_err, feedforward of the base-induced EE velocity",
    kParams)};

}  // namespace
}  // namespace emma

EMMA_PLUGIN_LIBRARY("0.1.0", emma::kPlugins)
