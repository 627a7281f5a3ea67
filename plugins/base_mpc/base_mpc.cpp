// Plugin base_mpc (Controller, chassis): the chassis follows the optimised base path X*_base with a model
// predictive controller (paper Sec. III-D), one real-time iteration of SQP per solve on the unicycle behind
// the hull's first-order velocity lags, condensed to a QP over the 2N commands and solved by ChainQp, with an
// online slip estimate (slip_estimator.hpp). README.md beside this file gives the model, the cost, the
// constraints and the parameters.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "base_mpc_params.hpp"
#include "chain_qp.hpp"
#include "emma/controller.hpp"
#include "emma/plugin_common/solve_schedule.hpp"
#include "emma/plugin_export.hpp"
#include "emma/sdk/reference.hpp"
#include "emma/sdk/robot_model.hpp"
#include "prediction_model.hpp"
#include "slip_estimator.hpp"

namespace emma {
namespace {

using base_mpc::kMaxHorizon;
using base_mpc::kMaxInputs;

using Qp = base_mpc::ChainQp<kMaxInputs>;

using Sensitivity = Eigen::Matrix<double, 5, Eigen::Dynamic, Eigen::ColMajor, 5, kMaxInputs>;
using Rows3 = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, kMaxInputs>;

struct MpcWorkspace final : Workspace {
  PathView reference;
  bool has_reference = false;
  ReferenceCursor cursor_now;  // at the tick's time: the horizon's cursor starts from it
  ReferenceCursor cursor;
  ReferenceSample sample;

  bool has_solution = false;
  double solve_time = 0.0;    // s, input.t of the last solve
  double u[kMaxInputs] = {};  // the last solution [v0, omega0, v1, omega1, ...]
  std::int8_t bound_side[kMaxInputs] = {}, rate_side[kMaxInputs] = {};  // its active set
  bool has_command = false;     // false until the first command after reset
  double last_command[2] = {};  // v, omega
  double lag_state[2] = {};     // the model's v_actual, omega_actual at lag_time, driven by the commands sent
  double lag_time = 0.0;
  base_mpc::SlipEstimator slip;  // the hull's actual over commanded speed and yaw rate

  Pose2 reference_pose[kMaxHorizon + 1];          // at the start of step k = 0..N (k = N: the horizon's end)
  Pose2 grid_pose[kMaxHorizon + 5];               // index j + 2: at t + j dt, j = -2..N+2
  double grid_velocity[kMaxHorizon + 4][2] = {};  // index j + 2: over [t + j dt, t + (j + 1) dt]
  double reference_command[kMaxHorizon + 1][2] = {};  // index k + 1: for step k = -1..N-1
  Sensitivity s, s_next;
  Rows3 rows;
  Qp qp;
};

class BaseMpc final : public Controller {
 public:
  explicit BaseMpc(const PluginContext& c)
      : dof_(c.robot() != nullptr ? c.robot()->dof() : -1),
        horizon_(static_cast<int>(c.parameters().get_int("horizon"))),
        dt_(c.parameters().get_double("dt")),
        period_(1.0 / c.parameters().get_double("rate_hz")),
        v_max_(c.parameters().get_double("v_max")),
        omega_max_(c.parameters().get_double("omega_max")),
        accel_max_{c.parameters().get_double("linear_acceleration_max"),
                   c.parameters().get_double("angular_acceleration_max")},
        tau_{c.parameters().get_double("velocity_time_constant"),
             c.parameters().get_double("yaw_rate_time_constant")},
        lag_from_twist_(c.parameters().get_string("lag_state") == "twist"),
        adaptation_time_(c.parameters().get_double("slip_adaptation_time")),
        weight_along_(c.parameters().get_double("weight_along_track")),
        weight_cross_(c.parameters().get_double("weight_cross_track")),
        weight_heading_(c.parameters().get_double("weight_heading")),
        terminal_factor_(c.parameters().get_double("terminal_factor")),
        weight_u_{c.parameters().get_double("weight_v"), c.parameters().get_double("weight_omega")},
        weight_du_{c.parameters().get_double("weight_dv"), c.parameters().get_double("weight_domega")},
        max_qp_iterations_(static_cast<int>(c.parameters().get_int("max_qp_iterations"))),
        first_(std::min(dt_, period_), tau_),
        later_(dt_, tau_) {}

  std::uint8_t channels() const noexcept override { return kChannelBase; }
  std::unique_ptr<Workspace> make_workspace() const override { return std::make_unique<MpcWorkspace>(); }

  Status reset(const PathView& reference, Workspace& workspace) const override {
    auto& ws = static_cast<MpcWorkspace&>(workspace);
    ws.has_command = false;
    ws.slip.reset();
    return switch_reference(reference, workspace);
  }

  // Keeps the lag states, the last command and the slip estimate; the next tick solves on the new path.
  Status switch_reference(const PathView& reference, Workspace& workspace) const override {
    auto& ws = static_cast<MpcWorkspace&>(workspace);
    ws.has_reference = false;
    ws.has_solution = false;
    if (reference.data == nullptr || reference.size < 1) return Status::kInvalidInput;
    for (int i = 0; i < reference.size; ++i) {
      const Waypoint& w = reference[i];
      if (!std::isfinite(w.t) || !std::isfinite(w.base.x) || !std::isfinite(w.base.y) ||
          !std::isfinite(w.base.yaw) || (i > 0 && w.t < reference[i - 1].t))
        return Status::kInvalidInput;
    }
    ws.reference = reference;
    ws.has_reference = true;
    ws.cursor_now.reset();
    ws.cursor.reset();
    return Status::kOk;
  }

  Status tick(const ControllerInput& input, ControllerOutput& output,
              Workspace& workspace) const noexcept override {
    auto& ws = static_cast<MpcWorkspace&>(workspace);
    output.channels = kChannelBase;
    output.solve_seconds = 0.0;
    // The sensor guard of every controller (emma/controller.hpp), the encoders included: the MPC reads none
    // of them, but a NaN joint reading means the robot's state is unknown.
    const int dof = dof_ >= 0 ? dof_ : static_cast<int>(input.q.size());
    if (!ws.has_reference || !input_is_finite(input, dof)) {
      // Stop, and plan afresh from the measured state once the input is sane again.
      output.v = output.omega = 0.0;
      ws.has_solution = false;
      ws.has_command = false;
      return Status::kInvalidInput;
    }
    // The lag states (in command units, before the ground gains): the commands sent so far through the lag,
    // from the measured twist on the first tick. Their travel feeds the slip adaptation.
    const Pose2 pose = planar_pose(input.world_T_chassis);
    const double(&gain)[2] = ws.slip.gains();
    const double measured[2] = {
        (input.chassis_twist[0] * std::cos(pose.yaw) + input.chassis_twist[1] * std::sin(pose.yaw)) / gain[0],
        input.chassis_twist[5] / gain[1]};
    const bool continuing = ws.has_command && input.t >= ws.lag_time;
    if (!continuing) ws.slip.restart_window();
    for (int c = 0; c < 2; ++c) {
      if (!continuing) {
        ws.lag_state[c] = measured[c];
        continue;
      }
      // Exact for the command held since the last tick: l -> u + (l - u) e^(-elapsed / tau).
      const double elapsed = input.t - ws.lag_time, u = ws.last_command[c], l = ws.lag_state[c];
      const double decay = tau_[c] > 0.0 ? std::exp(-elapsed / tau_[c]) : 0.0;
      ws.slip.add_model_travel(c, u * elapsed + (l - u) * tau_[c] * (1.0 - decay));
      ws.lag_state[c] = u + (l - u) * decay;
    }
    ws.lag_time = input.t;

    Status status = Status::kOk;
    if (solve_due(ws.has_solution, ws.solve_time, input.t, period_)) {
      const auto start = std::chrono::steady_clock::now();
      if (adaptation_time_ > 0.0) ws.slip.update(input.t, pose, adaptation_time_);
      status = solve(input, lag_from_twist_ ? measured : ws.lag_state, ws);
      output.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (status != Status::kOk && status != Status::kNotConverged) {
        output.v = output.omega = 0.0;
        ws.has_solution = false;
        ws.has_command = false;
        return status;
      }
    }
    // Step through the solution in real time (only when the re-solve period is longer than dt).
    const int j = step_at(input.t - ws.solve_time);
    // The QP's iterates are feasible; the clamp only guards the hardware limits against round-off.
    output.v = std::clamp(ws.u[2 * j], -v_max_, v_max_);
    output.omega = std::clamp(ws.u[2 * j + 1], -omega_max_, omega_max_);
    ws.last_command[0] = output.v;
    ws.last_command[1] = output.omega;
    ws.has_command = true;
    return status;
  }

 private:
  // Step k of the horizon (k = -1: the one the executed command began): its model and its start (s, from the
  // solve).
  const base_mpc::StepModel& model(int k) const { return k <= 0 ? first_ : later_; }
  double step_start(int k) const { return k <= 0 ? k * first_.h : first_.h + (k - 1) * dt_; }

  // The step of the solution that is executed `elapsed` seconds after its solve.
  int step_at(double elapsed) const {
    if (elapsed < first_.h - 1e-9) return 0;
    const int k = 1 + static_cast<int>(std::floor((elapsed - first_.h) / dt_ + 1e-9));
    return std::clamp(k, 0, horizon_ - 1);
  }

  Status solve(const ControllerInput& input, const double (&lag_state)[2], MpcWorkspace& ws) const noexcept {
    const int n_steps = horizon_;
    const int n = 2 * n_steps;
    Qp& qp = ws.qp;

    // Reference poses at the step boundaries, for the tracking terms.
    ws.cursor_now.sample(ws.reference, input.t, ws.sample);  // keeps the cursor's segment near the present
    ws.cursor = ws.cursor_now;
    for (int k = 0; k <= n_steps; ++k) {
      ws.cursor.sample(ws.reference, input.t + step_start(k), ws.sample);
      ws.reference_pose[k] = ws.sample.base;
      if (k > 0)  // continuous over the horizon even if the path's yaw wraps
        ws.reference_pose[k].yaw =
            ws.reference_pose[k - 1].yaw + wrap_angle(ws.sample.base.yaw - ws.reference_pose[k - 1].yaw);
    }
    // The reference command, for the command terms: the velocity that moves the model from one reference
    // pose to the next over steps of dt (averages out the velocity steps a path of straight segments has at
    // its waypoints), interpolated to each step's middle, led by the lag, u = (v + tau dv/dt) / k with the
    // ground gain k, so that neither a lagging or slipping hull nor a short first step is pulled behind the
    // path.
    ws.cursor = ws.cursor_now;
    for (int j = -2; j <= n_steps + 2; ++j) {
      ws.cursor.sample(ws.reference, input.t + j * dt_, ws.sample);
      Pose2& q = ws.grid_pose[j + 2];
      q = ws.sample.base;
      if (j == -2) continue;
      const Pose2& p = ws.grid_pose[j + 1];
      const double dyaw = wrap_angle(q.yaw - p.yaw);
      q.yaw = p.yaw + dyaw;
      const double mid = p.yaw + 0.5 * dyaw;
      ws.grid_velocity[j + 1][0] = ((q.x - p.x) * std::cos(mid) + (q.y - p.y) * std::sin(mid)) / dt_;
      ws.grid_velocity[j + 1][1] = dyaw / dt_;
    }
    for (int k = -1; k < n_steps; ++k) {
      const double middle = step_start(k) + 0.5 * model(k).h;  // s after t
      // Grid velocity j lives at (j + 1/2) dt; interpolate between j and j + 1.
      const int j = std::clamp(static_cast<int>(std::floor(middle / dt_ - 0.5)), -2, n_steps);
      const double u = middle / dt_ - 0.5 - j;
      for (int c = 0; c < 2; ++c) {
        const double w0 = ws.grid_velocity[j + 2][c], w1 = ws.grid_velocity[j + 3][c];
        ws.reference_command[k + 1][c] =
            (w0 + u * (w1 - w0) + tau_[c] * (w1 - w0) / dt_) / ws.slip.gains()[c];
      }
    }
    const Pose2* reference_pose = ws.reference_pose;
    const auto* reference_command = ws.reference_command + 1;  // [k][c]: over step k, k = -1..N-1

    // Initial state: the planar part of the measured SE(3) pose, its yaw on the reference's branch; the lag
    // states.
    const Eigen::Matrix3d& r = input.world_T_chassis.linear();
    const double yaw_measured = std::atan2(r(1, 0), r(0, 0));
    base_mpc::State s0;
    s0[0] = input.world_T_chassis.translation().x();
    s0[1] = input.world_T_chassis.translation().y();
    s0[2] = reference_pose[0].yaw + wrap_angle(yaw_measured - reference_pose[0].yaw);
    s0[3] = lag_state[0];
    s0[4] = lag_state[1];

    // The command being executed: the rate limits of the first step are taken against it. Before the first
    // command, the lag state (what the hull is doing) stands in.
    const double limit[2] = {v_max_, omega_max_};
    double previous[2];
    for (int c = 0; c < 2; ++c)
      previous[c] = std::clamp(ws.has_command ? ws.last_command[c] : lag_state[c], -limit[c], limit[c]);

    qp.resize(n, 2);
    // Bounds, and the acceleration limits as bounds on the change between successive commands over the time
    // between their midpoints. The first command replaces the executed one after one step: that limit merges
    // into its box (so no two rows constrain one variable alike), which then lies inside the others.
    for (int c = 0; c < 2; ++c) {
      for (int k = 0; k < n_steps; ++k) {
        const int i = 2 * k + c;
        qp.lb[i] = -limit[c];
        qp.ub[i] = limit[c];
        const double change = accel_max_[c] * 0.5 * (model(k - 1).h + model(k).h);
        // A rate band at least as wide as the box cannot bind: leave it out (also keeps the rows
        // independent).
        if (k > 0 && change < 2.0 * limit[c]) qp.rate[i] = change;
      }
      const double first_change = accel_max_[c] * first_.h;
      qp.lb[c] = std::max(-limit[c], previous[c] - first_change);
      qp.ub[c] = std::min(limit[c], previous[c] + first_change);
    }

    // Nominal inputs (the linearisation point and the QP's start): the last solution moved to the new time
    // grid, or the reference velocities on the first solve. The working set guess moves with it.
    if (ws.has_solution) {
      const double elapsed = input.t - ws.solve_time;
      for (int k = 0; k < n_steps; ++k) {
        const int from = step_at(elapsed + step_start(k) + 0.5 * model(k).h);
        for (int c = 0; c < 2; ++c) {
          qp.x[2 * k + c] = ws.u[2 * from + c];
          qp.bound_side[2 * k + c] = ws.bound_side[2 * from + c];
          qp.rate_side[2 * k + c] = ws.rate_side[2 * from + c];
        }
      }
    } else {
      for (int k = 0; k < n_steps; ++k) {
        qp.x[2 * k] = reference_command[k][0];
        qp.x[2 * k + 1] = reference_command[k][1];
      }
    }
    qp.make_feasible();

    // Roll the model out along the nominal inputs, accumulating the condensed tracking cost
    // sum_k |L_k (e_k + E_k S_k (U - U_nominal))|^2 into H and g.
    ws.s.setZero(5, n);
    ws.s_next.setZero(5, n);
    base_mpc::State s = s0, next;
    Eigen::Matrix<double, 5, 5> a;
    Eigen::Matrix<double, 5, 2> b;
    for (int k = 0; k < n_steps; ++k) {
      const int m = 2 * (k + 1);  // inputs u_0..u_k influence s_(k+1)
      base_mpc::predict_step(model(k), ws.slip.gains(), s, qp.x[2 * k], qp.x[2 * k + 1], next, a, b);
      ws.s_next.leftCols(m - 2).noalias() = a * ws.s.leftCols(m - 2);
      ws.s_next.middleCols(m - 2, 2) = b;
      ws.s.leftCols(m) = ws.s_next.leftCols(m);
      s = next;
      if (!s.allFinite()) return Status::kDiverged;

      const Pose2& ref = reference_pose[k + 1];  // the step's end
      const double c = std::cos(ref.yaw), sn = std::sin(ref.yaw);
      const double dx = s[0] - ref.x, dy = s[1] - ref.y;
      // Weights per unit time (the first step is short), the terminal factor on the last.
      const double factor = (k + 1 == n_steps ? terminal_factor_ : 1.0) * model(k).h / dt_;
      const double w[3] = {std::sqrt(weight_along_ * factor), std::sqrt(weight_cross_ * factor),
                           std::sqrt(weight_heading_ * factor)};
      const double error[3] = {w[0] * (c * dx + sn * dy), w[1] * (-sn * dx + c * dy),
                               w[2] * wrap_angle(s[2] - ref.yaw)};
      ws.rows.resize(3, m);
      ws.rows.row(0) = w[0] * (c * ws.s.row(0).head(m) + sn * ws.s.row(1).head(m));
      ws.rows.row(1) = w[1] * (-sn * ws.s.row(0).head(m) + c * ws.s.row(1).head(m));
      ws.rows.row(2) = w[2] * ws.s.row(2).head(m);
      qp.H.topLeftCorner(m, m).noalias() += ws.rows.transpose() * ws.rows;
      // Residual at U: error + rows (U - U_nominal), so g gets rows' (error - rows U_nominal).
      for (int e = 0; e < 3; ++e) {
        const double offset = error[e] - ws.rows.row(e).dot(qp.x.head(m));
        qp.g.head(m) += offset * ws.rows.row(e).transpose();
      }
    }
    // Command terms: the distance to the reference command, and the change from the previous step's command
    // beyond the change the reference command makes (smoothness that does not lag a smooth reference). The
    // first step's change is from the command being executed.
    for (int k = 0; k < n_steps; ++k) {
      for (int c = 0; c < 2; ++c) {
        const double reference_u = reference_command[k][c];
        const double reference_change = reference_command[k][c] - reference_command[k - 1][c];
        const int i = 2 * k + c;
        qp.H(i, i) += weight_u_[c] + weight_du_[c];
        qp.g[i] -= weight_u_[c] * reference_u;
        if (k == 0) {
          qp.g[i] -= weight_du_[c] * (previous[c] + reference_change);
        } else {
          qp.H(i - 2, i - 2) += weight_du_[c];
          qp.H(i, i - 2) -= weight_du_[c];
          qp.H(i - 2, i) -= weight_du_[c];
          qp.g[i] -= weight_du_[c] * reference_change;
          qp.g[i - 2] += weight_du_[c] * reference_change;
        }
      }
    }

    const Qp::Result result = qp.solve(max_qp_iterations_);
    if (result == Qp::Result::kNotPositiveDefinite || !qp.x.head(n).allFinite())
      return Status::kInternalError;
    for (int i = 0; i < n; ++i) {
      ws.u[i] = qp.x[i];
      ws.bound_side[i] = qp.bound_side[i];
      ws.rate_side[i] = qp.rate_side[i];
    }
    ws.has_solution = true;
    ws.solve_time = input.t;
    return result == Qp::Result::kOptimal ? Status::kOk : Status::kNotConverged;
  }

  int dof_;  // the manifest's arm, or -1 without a robot: the encoders' size is not checked
  int horizon_;
  double dt_;
  double period_;
  double v_max_;
  double omega_max_;
  double accel_max_[2];
  double tau_[2];
  bool lag_from_twist_;
  double adaptation_time_;
  double weight_along_;
  double weight_cross_;
  double weight_heading_;
  double terminal_factor_;
  double weight_u_[2];
  double weight_du_[2];
  int max_qp_iterations_;
  // The first step lasts until the next solve replaces its command (the re-solve period, at most dt); the
  // others are dt long.
  base_mpc::StepModel first_;
  base_mpc::StepModel later_;
};

const PluginDescriptor kPlugins[] = {describe<BaseMpc>(
    "base_mpc",
    "MPC on the unicycle model with velocity lag: tracks the planned base path within v_max / omega_max",
    base_mpc::kParams)};

}  // namespace
}  // namespace emma

EMMA_PLUGIN_LIBRARY("0.1.0", emma::kPlugins)
