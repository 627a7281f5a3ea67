// Plugin base_mpc (Controller): the chassis follows the optimised base path X*_base with a model predictive
// controller (paper Sec. III-D: "the mobile base executes the path-tracking task using a model predictive
// controller to follow the optimized base path").
//
// Formulation, one real-time iteration of sequential quadratic programming per solve:
//  * Prediction model: the unicycle x' = v cos(yaw), y' = v sin(yaw), yaw' = omega behind the first-order
//    velocity lag of a heavy tracked hull (the ICR skid-steer model), v_actual' = (v_command - v_actual) /
//    tau_v and likewise omega with tau_omega; state s = [x, y, yaw, v_actual, omega_actual], input u = [v,
//    omega] commands. Discretised with the command held over each step: the lag exactly, the pose with the
//    step's mean velocity at the heading of the step's middle. tau = 0 makes the command the velocity.
//  * Time grid: the first step lasts until the next solve replaces its command (1 / rate_hz, at most dt), the
//    other N - 1 are dt long; between solves the controller plays the solved sequence on that grid.
//  * Linearisation about the nominal inputs (the previous solution moved to the new grid): the nonlinear
//    roll-out gives the nominal states and its sensitivities dS/dU condense the states out, so the QP has the
//    2N commands as its only variables.
//  * Cost, at the end of each step k = 1..N: the position error split into along-track and cross-track parts
//    in the reference's frame, the wrapped heading error (a terminal factor at k = N); the command's distance
//    to the reference command (the reference velocity led by the lag, so tracking the path exactly costs
//    nothing); the command's change from one step to the next beyond the reference command's change, starting
//    from the command being executed (smoothness for the heavy hull).
//  * Constraints: |v| <= v_max, |omega| <= omega_max (hardware limits) and the command's change within the
//    acceleration limits. ChainQp solves the box-and-rate QP by a warm-started primal active set, so even an
//    iterate cut off by the iteration budget is within the limits.
// The lag states start from the model's response to the commands already sent (lag_state: command) rather
// than from the measured twist, which a runner differentiates from noisy, delayed motion capture; `twist`
// uses input.chassis_twist instead. A skid-steered hull moves slower and turns less than commanded (track
// slip, the ICR model of Martinez et al. 2005): the model's ground gains k_v, k_omega (hull motion over
// lagged command) are estimated online from the measured motion (slip_adaptation_time), which gives
// offset-free tracking on steady slip. After the reference's end the reference stands at its last pose
// (ReferenceCursor), so the MPC brings the chassis to rest there.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "chain_qp.hpp"
#include "emma/controller.hpp"
#include "emma/kernel/reference.hpp"
#include "emma/plugin_export.hpp"

namespace emma {
namespace {

constexpr int kMaxHorizon = 50;
constexpr int kMaxInputs = 2 * kMaxHorizon;

const char* const kLagStateChoices[] = {"command", "twist", nullptr};

// Slip adaptation: the estimated ground gains stay within these (a hull that turns at half its command or
// faster than commanded is a fault, not slip), and are only updated from windows that saw at least this much
// motion (m/s for the speed, rad/s for the yaw rate).
constexpr double kMinGain = 0.5, kMaxGain = 1.5;
constexpr double kMinAdaptationRate = 0.02;
// Stall guard: the windows are also checked in blocks of at least this much commanded travel (m, rad: well
// above the pose noise), and a block over which the hull made less than kMinGain / 2 of it is a stall
// (blocked tracks, a drive held at rest), not slip: the gain holds while a block looks like one, and its
// windows are taken back out of the estimate, which would otherwise fall to kMinGain and have the MPC sprint
// once the hull moves again. A hull that stays that slow over more than kStallLimitTravel of commanded travel
// in a row (3 m: 5 s at the default v_max) is taken at its word (mud, a failing drive): its blocks count
// again, and the estimate goes to kMinGain.
constexpr double kStallBlockTravel[2] = {0.02, 0.05};
constexpr double kStallLimitTravel[2] = {3.0, 5.0};

// One channel's stall-guard block: sums over its windows, and the estimate as it was at its start.
struct StallBlock {
  double travel = 0.0, num = 0.0, den = 0.0;  // commanded travel, sum(measured model), sum(model^2)
  double start_num = 0.0, start_den = 0.0, start_gain = 1.0;
  double stalled_travel = 0.0;  // commanded travel of the blocks taken back in a row
  bool below_a_quarter() const { return num < 0.5 * kMinGain * den; }
  // Whether the block, judged now, would be taken back: below a quarter, within the limit of stalled travel.
  bool taken_back(double limit) const { return below_a_quarter() && stalled_travel + travel <= limit; }
};

const ParamSpec kParams[] = {
    {"horizon", ParamType::kInt, "20", 1, kMaxHorizon, 0, nullptr, "steps", "prediction horizon N"},
    {"dt", ParamType::kDouble, "0.1", 1e-3, 1.0, 0, nullptr, "s", "prediction step; the horizon spans N dt"},
    {"rate_hz", ParamType::kDouble, "50", 0.1, 1e4, 0, nullptr, "Hz",
     "re-solve rate; ticks in between step through the last solution"},
    {"v_max", ParamType::kDouble, "0.6", 1e-3, 10.0, 0, nullptr, "m/s", "hardware limit |v|"},
    {"omega_max", ParamType::kDouble, "0.8", 1e-3, 10.0, 0, nullptr, "rad/s", "hardware limit |omega|"},
    {"linear_acceleration_max", ParamType::kDouble, "0.5", 1e-3, HUGE_VAL, 0, nullptr, "m/s^2",
     "largest change rate of the commanded v"},
    {"angular_acceleration_max", ParamType::kDouble, "1.0", 1e-3, HUGE_VAL, 0, nullptr, "rad/s^2",
     "largest change rate of the commanded omega"},
    {"velocity_time_constant", ParamType::kDouble, "0.25", 0.0, 10.0, 0, nullptr, "s",
     "first-order lag of the chassis forward speed to its command in the prediction model; 0 = none"},
    {"yaw_rate_time_constant", ParamType::kDouble, "0.3", 0.0, 10.0, 0, nullptr, "s",
     "first-order lag of the chassis yaw rate to its command in the prediction model; 0 = none"},
    {"lag_state", ParamType::kString, "command", 0, 0, 0, kLagStateChoices, "",
     "where the lag states start each solve: the model's response to the commands sent, or the measured "
     "twist"},
    {"slip_adaptation_time", ParamType::kDouble, "3.0", 0.0, 1000.0, 0, nullptr, "s",
     "forgetting time of the online estimate of the ground's speed and yaw-rate gains (track slip, ICR "
     "skid); "
     "0 = gains fixed at 1"},
    {"weight_along_track", ParamType::kDouble, "20", 0.0, HUGE_VAL, 0, nullptr, "1/m^2",
     "position error along the reference heading, per step"},
    {"weight_cross_track", ParamType::kDouble, "200", 0.0, HUGE_VAL, 0, nullptr, "1/m^2",
     "position error across the reference heading, per step"},
    {"weight_heading", ParamType::kDouble, "20", 0.0, HUGE_VAL, 0, nullptr, "1/rad^2",
     "heading error, per step"},
    {"terminal_factor", ParamType::kDouble, "10", 0.0, HUGE_VAL, 0, nullptr, "",
     "multiplies the tracking weights at the horizon's last step"},
    {"weight_v", ParamType::kDouble, "1", 1e-9, HUGE_VAL, 0, nullptr, "s^2/m^2",
     "command v away from the reference command (the path's forward speed led by the lag), per step"},
    {"weight_omega", ParamType::kDouble, "1", 1e-9, HUGE_VAL, 0, nullptr, "s^2/rad^2",
     "command omega away from the reference command (the path's yaw rate led by the lag), per step"},
    {"weight_dv", ParamType::kDouble, "10", 0.0, HUGE_VAL, 0, nullptr, "s^2/m^2",
     "change of the commanded v between steps, beyond the reference command's"},
    {"weight_domega", ParamType::kDouble, "5", 0.0, HUGE_VAL, 0, nullptr, "s^2/rad^2",
     "change of the commanded omega between steps, beyond the reference command's"},
    {"max_qp_iterations", ParamType::kInt, "200", 1, 100000, 0, nullptr, "",
     "active-set iteration budget per solve (kNotConverged when reached)"},
};

using Qp = base_mpc::ChainQp<kMaxInputs>;

// One prediction step of length h with the command held, per channel (v, omega): the lag's exact
// discretisation, v+ = a v + (1 - a) u, and the step's mean velocity b v + (1 - b) u.
struct StepModel {
  double h = 0.0;
  double a[2] = {0.0, 0.0}, b[2] = {0.0, 0.0};
  StepModel(double length, const double (&tau)[2]) : h(length) {
    for (int c = 0; c < 2; ++c) {
      a[c] = tau[c] > 0.0 ? std::exp(-length / tau[c]) : 0.0;
      b[c] = tau[c] > 0.0 ? tau[c] / length * (1.0 - a[c]) : 0.0;
    }
  }
};
using State = Eigen::Matrix<double, 5, 1>;  // x, y, yaw, v_actual, omega_actual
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
  // Slip adaptation: the hull's actual over commanded speed and yaw rate, from the measured motion between
  // solves against the model's (gain 1) travel, by exponentially forgetting least squares.
  double gain[2] = {1.0, 1.0};
  double gain_num[2] = {}, gain_den[2] = {};
  double model_travel[2] = {};  // m, rad travelled by the lag states since adapt_time
  StallBlock block[2];
  Pose2 adapt_pose;  // measured at adapt_time
  double adapt_time = 0.0;
  bool adapt_valid = false;

  Pose2 reference_pose[kMaxHorizon + 1];          // at the start of step k = 0..N (k = N: the horizon's end)
  Pose2 grid_pose[kMaxHorizon + 5];               // index j + 2: at t + j dt, j = -2..N+2
  double grid_velocity[kMaxHorizon + 4][2] = {};  // index j + 2: over [t + j dt, t + (j + 1) dt]
  double reference_command[kMaxHorizon + 1][2] = {};  // index k + 1: for step k = -1..N-1
  Sensitivity s, s_next;
  Rows3 rows;
  Qp qp;
};

bool finite(const ControllerInput& in) {
  return std::isfinite(in.t) && in.world_T_chassis.matrix().allFinite() && in.chassis_twist.allFinite();
}

class BaseMpc final : public Controller {
 public:
  explicit BaseMpc(const PluginContext& c)
      : horizon_(static_cast<int>(c.parameters().get_int("horizon"))),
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
    ws.adapt_valid = false;
    for (int c = 0; c < 2; ++c) {
      ws.gain[c] = 1.0;
      ws.gain_num[c] = ws.gain_den[c] = 0.0;
      ws.block[c] = StallBlock{};
    }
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
    if (!ws.has_reference || !finite(input)) {
      // Stop, and plan afresh from the measured state once the input is sane again.
      output.v = output.omega = 0.0;
      ws.has_solution = false;
      ws.has_command = false;
      return Status::kInvalidInput;
    }
    // The lag states (in command units, before the ground gains): the commands sent so far through the lag,
    // from the measured twist on the first tick. Their travel feeds the slip adaptation.
    const Pose2 pose = planar_pose(input.world_T_chassis);
    const double measured[2] = {
        (input.chassis_twist[0] * std::cos(pose.yaw) + input.chassis_twist[1] * std::sin(pose.yaw)) /
            ws.gain[0],
        input.chassis_twist[5] / ws.gain[1]};
    const bool continuing = ws.has_command && input.t >= ws.lag_time;
    if (!continuing) ws.adapt_valid = false;
    for (int c = 0; c < 2; ++c) {
      if (!continuing) {
        ws.lag_state[c] = measured[c];
        continue;
      }
      // Exact for the command held since the last tick: l -> u + (l - u) e^(-elapsed / tau).
      const double elapsed = input.t - ws.lag_time, u = ws.last_command[c], l = ws.lag_state[c];
      const double decay = tau_[c] > 0.0 ? std::exp(-elapsed / tau_[c]) : 0.0;
      ws.model_travel[c] += u * elapsed + (l - u) * tau_[c] * (1.0 - decay);
      ws.lag_state[c] = u + (l - u) * decay;
    }
    ws.lag_time = input.t;

    Status status = Status::kOk;
    // Solve when due; a clock that went backwards (a new run) also asks for a fresh solve.
    const bool due = !ws.has_solution || input.t < ws.solve_time || input.t - ws.solve_time >= period_ - 1e-9;
    if (due) {
      const auto start = std::chrono::steady_clock::now();
      if (adaptation_time_ > 0.0) adapt(input.t, pose, ws);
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
  // One step of the discrete prediction model, with its Jacobians A = df/ds, B = df/du. The ground gains k
  // scale the lagged command into the hull's motion: mean speed k_v (b l + (1 - b) u) over the step.
  static void step(const StepModel& m, const double (&k)[2], const State& s, double v, double omega,
                   State& next, Eigen::Matrix<double, 5, 5>& a, Eigen::Matrix<double, 5, 2>& b) {
    const double h = m.h;
    const double v_l = k[0] * m.b[0], v_u = k[0] * (1.0 - m.b[0]);  // d v_mean / d (lag state, command)
    const double w_l = k[1] * m.b[1], w_u = k[1] * (1.0 - m.b[1]);
    const double v_mean = v_l * s[3] + v_u * v;
    const double omega_mean = w_l * s[4] + w_u * omega;
    const double heading = s[2] + 0.5 * h * omega_mean;
    const double c = std::cos(heading), sn = std::sin(heading);
    next[0] = s[0] + h * v_mean * c;
    next[1] = s[1] + h * v_mean * sn;
    next[2] = s[2] + h * omega_mean;
    next[3] = m.a[0] * s[3] + (1.0 - m.a[0]) * v;
    next[4] = m.a[1] * s[4] + (1.0 - m.a[1]) * omega;
    // d heading / d (yaw, omega lag state, omega command) = (1, h/2 w_l, h/2 w_u).
    const double dx_dheading = -h * v_mean * sn, dy_dheading = h * v_mean * c;
    a.setZero();
    a(0, 0) = 1.0;
    a(0, 2) = dx_dheading;
    a(0, 3) = h * v_l * c;
    a(0, 4) = dx_dheading * 0.5 * h * w_l;
    a(1, 1) = 1.0;
    a(1, 2) = dy_dheading;
    a(1, 3) = h * v_l * sn;
    a(1, 4) = dy_dheading * 0.5 * h * w_l;
    a(2, 2) = 1.0;
    a(2, 4) = h * w_l;
    a(3, 3) = m.a[0];
    a(4, 4) = m.a[1];
    b.setZero();
    b(0, 0) = h * v_u * c;
    b(0, 1) = dx_dheading * 0.5 * h * w_u;
    b(1, 0) = h * v_u * sn;
    b(1, 1) = dy_dheading * 0.5 * h * w_u;
    b(2, 1) = h * w_u;
    b(3, 0) = 1.0 - m.a[0];
    b(4, 1) = 1.0 - m.a[1];
  }

  // Slip adaptation, once per solve: the measured travel since the last solve (forward distance along the
  // mean heading, yaw change) against the travel of the model's lag states with unit gains; the gain of each
  // channel is sum(measured model) / sum(model^2) with exponential forgetting, updated once the window holds
  // enough motion to see it through the pose noise. Motion capture latency shifts both sums alike over the
  // window, so it does not bias the ratio of a steady motion.
  void adapt(double t, const Pose2& pose, MpcWorkspace& ws) const {
    if (ws.adapt_valid && t > ws.adapt_time) {
      const double dyaw = wrap_angle(pose.yaw - ws.adapt_pose.yaw);
      const double mid = ws.adapt_pose.yaw + 0.5 * dyaw;
      const double travel[2] = {
          (pose.x - ws.adapt_pose.x) * std::cos(mid) + (pose.y - ws.adapt_pose.y) * std::sin(mid), dyaw};
      const double forget = std::exp(-(t - ws.adapt_time) / adaptation_time_);
      for (int c = 0; c < 2; ++c) {
        StallBlock& b = ws.block[c];
        if (b.travel == 0.0) {  // a new stall-guard block starts: remember the estimate
          b.start_num = ws.gain_num[c];
          b.start_den = ws.gain_den[c];
          b.start_gain = ws.gain[c];
        }
        b.travel += std::abs(ws.model_travel[c]);
        b.num += travel[c] * ws.model_travel[c];
        b.den += ws.model_travel[c] * ws.model_travel[c];
        ws.gain_num[c] = forget * ws.gain_num[c] + travel[c] * ws.model_travel[c];
        ws.gain_den[c] = forget * ws.gain_den[c] + ws.model_travel[c] * ws.model_travel[c];
        // A block that looks like a stall after half its travel (before, the pose noise can make any block
        // look like one) holds the gain where it was until it is judged. Enough motion: as much as
        // kMinAdaptationRate (m/s, rad/s) held over the forgetting window gives (rate window)^2 *
        // (time / window) in the denominator.
        const bool stalling = b.travel >= 0.5 * kStallBlockTravel[c] && b.taken_back(kStallLimitTravel[c]);
        const double window = t - ws.adapt_time;
        if (!stalling && ws.gain_den[c] > kMinAdaptationRate * kMinAdaptationRate * window * adaptation_time_)
          ws.gain[c] = std::clamp(ws.gain_num[c] / ws.gain_den[c], kMinGain, kMaxGain);
        if (b.travel < kStallBlockTravel[c]) continue;
        if (b.taken_back(kStallLimitTravel[c])) {
          ws.gain_num[c] = b.start_num;  // a stall: back to the block's start
          ws.gain_den[c] = b.start_den;
          ws.gain[c] = b.start_gain;
        }
        b.stalled_travel = b.below_a_quarter() ? b.stalled_travel + b.travel : 0.0;
        b.travel = b.num = b.den = 0.0;
      }
    }
    ws.adapt_pose = pose;
    ws.adapt_time = t;
    ws.adapt_valid = true;
    ws.model_travel[0] = ws.model_travel[1] = 0.0;
  }

  // Step k of the horizon (k = -1: the one the executed command began): its model and its start (s, from the
  // solve).
  const StepModel& model(int k) const { return k <= 0 ? first_ : later_; }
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
        ws.reference_command[k + 1][c] = (w0 + u * (w1 - w0) + tau_[c] * (w1 - w0) / dt_) / ws.gain[c];
      }
    }
    const Pose2* reference_pose = ws.reference_pose;
    const auto* reference_command = ws.reference_command + 1;  // [k][c]: over step k, k = -1..N-1

    // Initial state: the planar part of the measured SE(3) pose, its yaw on the reference's branch; the lag
    // states.
    const Eigen::Matrix3d& r = input.world_T_chassis.linear();
    const double yaw_measured = std::atan2(r(1, 0), r(0, 0));
    State s0;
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
    State s = s0, next;
    Eigen::Matrix<double, 5, 5> a;
    Eigen::Matrix<double, 5, 2> b;
    for (int k = 0; k < n_steps; ++k) {
      const int m = 2 * (k + 1);  // inputs u_0..u_k influence s_(k+1)
      step(model(k), ws.gain, s, qp.x[2 * k], qp.x[2 * k + 1], next, a, b);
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
  StepModel first_;
  StepModel later_;
};

const PluginDescriptor kPlugins[] = {describe<BaseMpc>(
    PluginKind::kController, "base_mpc",
    "MPC on the unicycle model with velocity lag: tracks the planned base path within v_max / omega_max",
    kParams)};

}  // namespace
}  // namespace emma

EMMA_PLUGIN_LIBRARY("0.1.0", emma::kPlugins)
