// Plugin tracked_plant (Plant): the simulated Raigor-class heavy tracked chassis (~150 kg) carrying a UR5e,
// integrated at a fixed rate (1 kHz by default).
//
// Chassis. The commanded (v, omega) pass a first-order lag (the heavy hull on its drive motors) with
// acceleration limits; the drive turns them into belt speeds V_l, V_r with the nominal track gauge B, the
// belts' ground speeds lose a longitudinal slip ratio s, and the body twist follows the skid-steer ICR
// model of Martinez et al. (2005): with the tracks' instantaneous centres of rotation at y_l > 0 > y_r and
// the hull's at x_icr,
//     vx = (V_r y_l - V_l y_r) / (y_l - y_r),  omega = (V_r - V_l) / (y_l - y_r),  vy = -x_icr omega,
// so a skidding hull (|y_l|, |y_r| > B / 2) turns less than commanded and slides sideways by x_icr.
// x, y, yaw integrate by the SE(2) exponential of that twist (exact for a constant twist over a step).
// z, roll, pitch rest on the terrain: a least-squares plane through heightmap samples under both tracks
// (the paper's bounded z/roll/pitch hypothesis, Sec. III-A: the planner plans in SE(2), the ground tilts the
// executed run), plus track-cleat vibration: a bump per cleat passing, its phase the distance each track has
// run, its amplitude growing with track speed and each cleat's height scaled by a seeded random gain, so
// the hull does not vibrate standing still.
//
// Arm. Each joint velocity command reaches the servos after a dead time (the controller's transport and
// interpolation delay), then the velocity follows it through a first-order servo lag, limited in
// acceleration and to the URDF velocity limit (the UR5e data-sheet speeds); positions integrate and stop at
// the limits.
//
// Sensors. The base pose as a motion-capture system reports it (delayed by a fixed latency through a ring
// buffer sized in make_workspace, with Gaussian position and angle noise) and the joint encoders (noise,
// quantisation). Noise is drawn in step(), so measure() only copies.
//
// step() is the real-time path: no allocation, no throw, bounded time. All randomness comes from the seed
// given to make_workspace (reset() re-seeds), so the same seed and commands give the same bytes.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "emma/kernel/math/so3.hpp"
#include "emma/kernel/robot_model.hpp"
#include "emma/kernel/world.hpp"
#include "emma/plant.hpp"
#include "emma/plugin_export.hpp"

namespace emma {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;

const ParamSpec kParams[] = {
    {"rate_hz", ParamType::kDouble, "1000", 10.0, 100000.0, 0, nullptr, "Hz",
     "integration rate, time_step() = 1 / rate_hz; 1 kHz resolves the 20 ms arm servo lag and the cleat "
     "vibration (< 20 Hz below 2 m/s)"},
    // Chassis drive.
    {"velocity_time_constant", ParamType::kDouble, "0.25", 1e-4, 10.0, 0, nullptr, "s",
     "first-order lag of the forward speed: a ~150 kg hull on its track motors answers in a few hundred ms"},
    {"yaw_rate_time_constant", ParamType::kDouble, "0.3", 1e-4, 10.0, 0, nullptr, "s",
     "first-order lag of the yaw rate: slower than surge, since turning scrubs the tracks sideways"},
    {"linear_acceleration_limit", ParamType::kDouble, "1.0", 1e-3, 100.0, 0, nullptr, "m/s^2",
     "largest change rate of the lagged forward speed: about what a heavy tracked hull manages on firm "
     "ground before its tracks spin"},
    {"angular_acceleration_limit", ParamType::kDouble, "2.0", 1e-3, 100.0, 0, nullptr, "rad/s^2",
     "largest change rate of the lagged yaw rate (the same 1 m/s^2 at the tracks, over half the gauge "
     "0.36 m, is ~2.8 rad/s^2; skid resistance takes some)"},
    // Slip: the ICR model of Martinez et al. (2005).
    {"y_icr_left", ParamType::kDouble, "1.2", 0.5, 10.0, 0, nullptr, "",
     "left track's ICR at y_l = y_icr_left * gauge / 2; 1 = no skid, > 1 the hull turns less than "
     "commanded (skid-steer vehicles on firm ground show values of about 1.1-1.5)"},
    {"y_icr_right", ParamType::kDouble, "1.2", 0.5, 10.0, 0, nullptr, "",
     "right track's ICR at y_r = -y_icr_right * gauge / 2; unequal values make the hull drift to one side"},
    {"x_icr", ParamType::kDouble, "0.03", -1.0, 1.0, 0, nullptr, "m",
     "hull ICR ahead of the footprint centre: lateral skid vy = -x_icr * omega when turning; nonzero as the "
     "arm, mounted 0.25 m forward, moves the centre of mass ahead"},
    {"longitudinal_slip", ParamType::kDouble, "0.03", 0.0, 0.9, 0, nullptr, "",
     "slip ratio s: a track's ground speed is (1 - s) times its belt speed; a few percent on firm ground"},
    // Track footprint and terrain contact.
    {"footprint_length", ParamType::kDouble, "1.1", 0.1, 10.0, 0, nullptr, "m",
     "tracks' outer length, the contact length (the Raigor hull, URDF track links)"},
    {"footprint_width", ParamType::kDouble, "0.88", 0.1, 10.0, 0, nullptr, "m",
     "outer width over both tracks; the track gauge (centre to centre) is footprint_width - track_width"},
    {"track_width", ParamType::kDouble, "0.16", 0.01, 5.0, 0, nullptr, "m",
     "width of one track, as the URDF's track links (gauge 0.72 m, tracks at y = +-0.36 m)"},
    {"terrain_points_along", ParamType::kInt, "6", 2, 64, 0, nullptr, "",
     "heightmap samples along each track for the contact plane (least squares over both tracks)"},
    {"terrain_points_across", ParamType::kInt, "1", 1, 8, 0, nullptr, "",
     "heightmap samples across each track (1 = its centre line)"},
    // Track-cleat vibration.
    {"cleat_pitch", ParamType::kDouble, "0.1", 0.005, 1.0, 0, nullptr, "m",
     "distance between the track's cleats (grousers): one bump per pitch run"},
    {"vibration_z", ParamType::kDouble, "0.002", 0.0, 0.1, 0, nullptr, "m",
     "peak heave of the cleat vibration at or above vibration_full_speed (a few mm on a rubber-padded "
     "track); 0 = off"},
    {"vibration_roll", ParamType::kDouble, "0.002", 0.0, 0.1, 0, nullptr, "rad",
     "peak roll of the cleat vibration (the two tracks' bumps out of phase); 0 = off"},
    {"vibration_pitch", ParamType::kDouble, "0.002", 0.0, 0.1, 0, nullptr, "rad",
     "peak pitch of the cleat vibration (a cleat entering at the front as one leaves at the back); 0 = off"},
    {"vibration_randomness", ParamType::kDouble, "0.5", 0.0, 1.0, 0, nullptr, "",
     "each cleat's bump is scaled by a seeded uniform gain in [1 - r, 1] (worn cleats, grit); 0 = periodic"},
    {"vibration_full_speed", ParamType::kDouble, "0.2", 1e-3, 10.0, 0, nullptr, "m/s",
     "track speed at which the vibration reaches its peak; below it grows linearly from none standing still"},
    // Arm servos.
    {"joint_command_delay", ParamType::kDouble, "0.0", 0.0, 1.0, 0, nullptr, "s",
     "dead time from a joint velocity command to the servo acting on it (transport, the controller's "
     "interpolation), rounded to whole steps; the manifests give the measured figures (docs/eq26.md)"},
    {"joint_time_constant", ParamType::kDouble, "0.02", 1e-4, 1.0, 0, nullptr, "s",
     "first-order lag of each joint velocity behind its command (a UR joint servo answers speed commands "
     "within a few of its 2 ms control cycles)"},
    {"joint_acceleration_limit", ParamType::kDouble, "10.0", 1e-3, 1000.0, 0, nullptr, "rad/s^2",
     "largest joint acceleration; the data sheet gives speeds only (taken from the URDF velocity limits); "
     "10 rad/s^2 reaches the UR5e's 3.14 rad/s in about 0.3 s"},
    // Sensors.
    {"mocap_position_noise", ParamType::kDouble, "0.0005", 0.0, 1.0, 0, nullptr, "m",
     "standard deviation of the motion-capture position, per axis (optical systems: sub-millimetre)"},
    {"mocap_angle_noise", ParamType::kDouble, "0.001", 0.0, 1.0, 0, nullptr, "rad",
     "standard deviation of the motion-capture orientation, per axis of a world-frame rotation vector (a "
     "marker plate some 0.2 m across)"},
    {"mocap_latency", ParamType::kDouble, "0.01", 0.0, 1.0, 0, nullptr, "s",
     "age of the motion-capture pose when it arrives (capture, processing and network), rounded to whole "
     "steps"},
    {"imu_twist", ParamType::kBool, "true", 0, 0, 0, nullptr, "",
     "report the chassis twist as an on-board IMU + track odometry would (false: poses only)"},
    {"imu_linear_noise", ParamType::kDouble, "0.005", 0.0, 10.0, 0, nullptr, "m/s",
     "standard deviation per axis of the reported linear velocity (a fused odometry/IMU estimate)"},
    {"imu_angular_noise", ParamType::kDouble, "0.002", 0.0, 10.0, 0, nullptr, "rad/s",
     "standard deviation per axis of the reported angular velocity (a MEMS gyro, ~0.1 deg/s at 1 kHz)"},
    {"encoder_noise", ParamType::kDouble, "0.0", 0.0, 1.0, 0, nullptr, "rad",
     "standard deviation of the joint-position readings before quantisation (UR encoders: quantisation "
     "dominates)"},
    {"encoder_resolution", ParamType::kDouble, "6.0e-6", 0.0, 1.0, 0, nullptr, "rad",
     "joint-position quantum (about 2 pi / 2^20, a 20-bit absolute encoder); 0 = none"},
    {"encoder_velocity_noise", ParamType::kDouble, "0.0", 0.0, 10.0, 0, nullptr, "rad/s",
     "standard deviation of the joint-velocity readings"},
};

// Deterministic random numbers whatever the standard library: mt19937_64 is fully specified, and the
// uniform and Gaussian transforms are written here (Box-Muller, bounded time).
class Random {
 public:
  void seed(std::uint64_t s) {
    engine_.seed(s);
    has_spare_ = false;
  }
  double uniform() noexcept { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double normal() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1]: the log stays finite
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(kTwoPi * u2);
    has_spare_ = true;
    return r * std::cos(kTwoPi * u2);
  }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// One cleat-bump signal: the cleat under it (index) and that cleat's random height gain.
struct CleatChannel {
  long long index = 0;
  double gain = 1.0;
};

class PlantWorkspace final : public Workspace {
 public:
  std::uint64_t seed = 0;
  Random terrain_random;  // cleat gains and phases: independent of the sensor settings
  Random sensor_random;   // measurement noise
  // Chassis.
  double x = 0.0, y = 0.0, yaw = 0.0;            // yaw continuous (not wrapped)
  double v = 0.0, omega = 0.0;                   // lagged commands, m/s and rad/s
  double left_travel = 0.0, right_travel = 0.0;  // belt run, m (signed)
  double right_phase = 0.0;                      // right track's cleat phase offset, in pitches
  double ground_roll = 0.0, ground_pitch = 0.0;  // of the terrain plane (no vibration), rad
  CleatChannel cleats[4];                        // left, right heave; left, right pitch (quadrature)
  long long steps = 0;
  double t0 = 0.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Twist twist = Twist::Zero();
  // Arm.
  JointVector q, qdot;
  // The last command_delay_steps + 1 joint velocity commands, newest at `command_head`.
  std::vector<JointVector> commands;
  std::size_t command_head = 0;
  // Motion capture: the last latency_steps + 1 true poses, newest at `head`.
  std::vector<Eigen::Isometry3d> history;
  std::size_t head = 0;
  PlantMeasurement measurement;
};

// A first-order lag step x -> target (alpha = 1 - exp(-dt / tau), exact for a target held over the step),
// its change clipped to +-max_delta (the acceleration limit times dt).
double lag(double x, double target, double alpha, double max_delta) noexcept {
  return x + std::clamp(alpha * (target - x), -max_delta, max_delta);
}

class TrackedPlant final : public Plant {
 public:
  explicit TrackedPlant(const PluginContext& c) : model_(c.robot()) {
    if (model_ == nullptr)
      throw std::runtime_error("tracked_plant needs the robot model (load it through a manifest)");
    const ParameterSet& p = c.parameters();
    dt_ = 1.0 / p.get_double("rate_hz");
    v_alpha_ = 1.0 - std::exp(-dt_ / p.get_double("velocity_time_constant"));
    omega_alpha_ = 1.0 - std::exp(-dt_ / p.get_double("yaw_rate_time_constant"));
    v_delta_ = p.get_double("linear_acceleration_limit") * dt_;
    omega_delta_ = p.get_double("angular_acceleration_limit") * dt_;
    const double footprint_width = p.get_double("footprint_width");
    const double track_width = p.get_double("track_width");
    if (track_width >= footprint_width)
      throw std::runtime_error("tracked_plant: track_width (" + std::to_string(track_width) +
                               " m) must be less than footprint_width (" + std::to_string(footprint_width) +
                               " m)");
    half_gauge_ = 0.5 * (footprint_width - track_width);
    y_left_ = p.get_double("y_icr_left") * half_gauge_;
    y_right_ = -p.get_double("y_icr_right") * half_gauge_;
    x_icr_ = p.get_double("x_icr");
    ground_ratio_ = 1.0 - p.get_double("longitudinal_slip");
    cleat_pitch_ = p.get_double("cleat_pitch");
    vibration_z_ = p.get_double("vibration_z");
    vibration_roll_ = p.get_double("vibration_roll");
    vibration_pitch_ = p.get_double("vibration_pitch");
    vibration_randomness_ = p.get_double("vibration_randomness");
    vibration_full_speed_ = p.get_double("vibration_full_speed");
    command_delay_steps_ = static_cast<std::size_t>(std::llround(p.get_double("joint_command_delay") / dt_));
    joint_alpha_ = 1.0 - std::exp(-dt_ / p.get_double("joint_time_constant"));
    joint_delta_ = p.get_double("joint_acceleration_limit") * dt_;
    mocap_position_noise_ = p.get_double("mocap_position_noise");
    mocap_angle_noise_ = p.get_double("mocap_angle_noise");
    latency_steps_ = static_cast<std::size_t>(std::llround(p.get_double("mocap_latency") / dt_));
    imu_twist_ = p.get_bool("imu_twist");
    imu_linear_noise_ = p.get_double("imu_linear_noise");
    imu_angular_noise_ = p.get_double("imu_angular_noise");
    encoder_noise_ = p.get_double("encoder_noise");
    encoder_resolution_ = p.get_double("encoder_resolution");
    encoder_velocity_noise_ = p.get_double("encoder_velocity_noise");

    const int n = model_->dof();
    if (n > kMaxDof) throw std::runtime_error("tracked_plant: the arm has more than kMaxDof joints");
    velocity_limit_ = model_->velocity_limits();
    for (int i = 0; i < n; ++i)  // 0 = the URDF gives none
      if (!(velocity_limit_[i] > 0.0)) velocity_limit_[i] = std::numeric_limits<double>::infinity();

    if (const World* world = c.world(); world != nullptr && !world->terrain.empty()) {
      if (!(world->terrain.resolution > 0.0))
        throw std::runtime_error("tracked_plant: the world's terrain has no resolution");
      terrain_ = &world->terrain;
    }
    set_up_contact(p.get_double("footprint_length"), track_width,
                   static_cast<int>(p.get_int("terrain_points_along")),
                   static_cast<int>(p.get_int("terrain_points_across")));
  }

  double time_step() const noexcept override { return dt_; }

  std::unique_ptr<Workspace> make_workspace(std::uint64_t seed) const override {
    auto ws = std::make_unique<PlantWorkspace>();
    ws->seed = seed;
    ws->history.assign(latency_steps_ + 1, Eigen::Isometry3d::Identity());
    ws->commands.assign(command_delay_steps_ + 1, JointVector::Zero(model_->dof()));
    PlantState initial;
    initial.q =
        JointVector::Zero(model_->dof()).cwiseMax(model_->lower_limits()).cwiseMin(model_->upper_limits());
    initial.qdot = JointVector::Zero(model_->dof());
    reset(initial, *ws);
    return ws;
  }

  Status reset(const PlantState& initial, Workspace& workspace) const noexcept override {
    auto& ws = static_cast<PlantWorkspace&>(workspace);
    const int n = model_->dof();
    if (initial.q.size() != n || !initial.q.allFinite()) return Status::kInvalidInput;
    if (initial.qdot.size() != 0 && (initial.qdot.size() != n || !initial.qdot.allFinite()))
      return Status::kInvalidInput;
    if (!initial.world_T_chassis.matrix().allFinite() || !std::isfinite(initial.t))
      return Status::kInvalidInput;

    // Seeds as splitmix64 of the workspace seed, so the two streams differ even for seed 0.
    ws.terrain_random.seed(mix(ws.seed));
    ws.sensor_random.seed(mix(ws.seed ^ 0x5EA5'0B5E'D5EE'D000ull));
    // The chassis starts at rest (its initial twist is not taken): only x, y and yaw of the pose count; z,
    // roll and pitch come from the terrain there.
    ws.x = initial.world_T_chassis.translation().x();
    ws.y = initial.world_T_chassis.translation().y();
    ws.yaw = rotation_to_rpy(initial.world_T_chassis.linear()).z();
    ws.v = 0.0;
    ws.omega = 0.0;
    ws.left_travel = 0.0;
    ws.right_travel = 0.0;
    ws.right_phase = ws.terrain_random.uniform();  // the tracks' cleats are not in step
    for (int k = 0; k < 4; ++k) {
      ws.cleats[k].index = 0;
      ws.cleats[k].gain = 1.0 - vibration_randomness_ * ws.terrain_random.uniform();
    }
    ws.cleats[1].index = static_cast<long long>(std::floor(ws.right_phase));
    ws.cleats[2].index = -1;  // the quadrature channels start a quarter pitch behind
    ws.cleats[3].index = static_cast<long long>(std::floor(ws.right_phase - 0.25));
    ws.steps = 0;
    ws.t0 = initial.t;
    ws.q = initial.q.cwiseMax(model_->lower_limits()).cwiseMin(model_->upper_limits());
    if (initial.qdot.size() == n)
      ws.qdot = initial.qdot.cwiseMax(-velocity_limit_.head(n)).cwiseMin(velocity_limit_.head(n));
    else
      ws.qdot = JointVector::Zero(n);
    ws.pose = chassis_pose(ws);
    ws.twist.setZero();
    for (Eigen::Isometry3d& h : ws.history) h = ws.pose;  // as if it had stood there
    ws.head = 0;
    for (JointVector& c : ws.commands) c = ws.qdot;  // as if it had been commanded what it does
    ws.command_head = 0;
    update_measurement(ws);
    return Status::kOk;
  }

  Status step(const PlantCommand& command, Workspace& workspace) const noexcept override {
    auto& ws = static_cast<PlantWorkspace&>(workspace);
    const int n = model_->dof();
    if (!std::isfinite(command.v) || !std::isfinite(command.omega) || command.qdot.size() != n ||
        !command.qdot.allFinite())
      return Status::kInvalidInput;

    // Drive: lag and acceleration limits, then belt speeds with the nominal gauge.
    ws.v = lag(ws.v, command.v, v_alpha_, v_delta_);
    ws.omega = lag(ws.omega, command.omega, omega_alpha_, omega_delta_);
    const double belt_left = ws.v - ws.omega * half_gauge_;
    const double belt_right = ws.v + ws.omega * half_gauge_;
    // Ground: longitudinal slip, then the ICR kinematics of Martinez et al. (2005).
    const double ground_left = ground_ratio_ * belt_left;
    const double ground_right = ground_ratio_ * belt_right;
    const double spread = y_left_ - y_right_;
    const double vx = (ground_right * y_left_ - ground_left * y_right_) / spread;
    const double omega = (ground_right - ground_left) / spread;
    const double vy = -x_icr_ * omega;
    // The body velocity lies in the contact plane: its horizontal part is what moves x, y (on flat ground,
    // vx and vy themselves).
    const double cr = std::cos(ws.ground_roll), sr = std::sin(ws.ground_roll);
    const double cp = std::cos(ws.ground_pitch), sp = std::sin(ws.ground_pitch);
    const double hx = vx * cp + vy * sp * sr;
    const double hy = vy * cr;
    // SE(2) exponential of the twist held over dt: the chord of the arc, at the mean heading.
    const double half = 0.5 * omega * dt_;
    const double sinc = std::abs(half) < 1e-4 ? 1.0 - half * half / 6.0 : std::sin(half) / half;
    const double heading = ws.yaw + half;
    const double ch = std::cos(heading), sh = std::sin(heading);
    ws.x += dt_ * sinc * (ch * hx - sh * hy);
    ws.y += dt_ * sinc * (sh * hx + ch * hy);
    ws.yaw += 2.0 * half;
    ws.left_travel += belt_left * dt_;
    ws.right_travel += belt_right * dt_;

    const Eigen::Isometry3d previous = ws.pose;
    ws.pose = chassis_pose(ws, belt_left, belt_right);
    // World-frame twist of the chassis origin, differenced from the poses so it agrees with them (z, roll
    // and pitch rates included).
    ws.twist.head<3>() = (ws.pose.translation() - previous.translation()) / dt_;
    ws.twist.tail<3>() = so3::log(ws.pose.linear() * previous.linear().transpose()) / dt_;

    // Arm servos, on the command of command_delay_steps ago.
    ws.command_head = (ws.command_head + 1) % ws.commands.size();
    ws.commands[ws.command_head] = command.qdot;
    const JointVector& servo_command = ws.commands[(ws.command_head + 1) % ws.commands.size()];
    const JointVector& lower = model_->lower_limits();
    const JointVector& upper = model_->upper_limits();
    for (int i = 0; i < n; ++i) {
      double qd = lag(ws.qdot[i], servo_command[i], joint_alpha_, joint_delta_);
      qd = std::clamp(qd, -velocity_limit_[i], velocity_limit_[i]);
      double q = ws.q[i] + qd * dt_;
      if (q > upper[i]) {
        q = upper[i];
        qd = 0.0;
      } else if (q < lower[i]) {
        q = lower[i];
        qd = 0.0;
      }
      ws.q[i] = q;
      ws.qdot[i] = qd;
    }

    ++ws.steps;
    ws.head = (ws.head + 1) % ws.history.size();
    ws.history[ws.head] = ws.pose;
    update_measurement(ws);
    return Status::kOk;
  }

  void state(const Workspace& workspace, PlantState& out) const noexcept override {
    const auto& ws = static_cast<const PlantWorkspace&>(workspace);
    out.t = time(ws);
    out.world_T_chassis = ws.pose;
    out.chassis_twist = ws.twist;
    out.q = ws.q;
    out.qdot = ws.qdot;
  }

  void measure(const Workspace& workspace, PlantMeasurement& out) const noexcept override {
    out = static_cast<const PlantWorkspace&>(workspace).measurement;
  }

 private:
  // A heightmap sample point under a track (chassis heading frame) and its least-squares weights.
  struct ContactPoint {
    double x, y;        // m, in the heading frame (yaw only) at the chassis origin
    double w0, wx, wy;  // rows of (A^T A)^-1 A^T for the plane h = h0 + hx x + hy y
  };

  static std::uint64_t mix(std::uint64_t z) noexcept {  // splitmix64
    z += 0x9E37'79B9'7F4A'7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58'476D'1CE4'E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D0'49BB'1331'11EBull;
    return z ^ (z >> 31);
  }

  double time(const PlantWorkspace& ws) const noexcept { return ws.t0 + static_cast<double>(ws.steps) * dt_; }

  // Samples spread evenly over each track's contact patch; the plane fit's weights are fixed by their
  // layout, so each step is one dot product per coefficient.
  void set_up_contact(double length, double track_width, int along, int across) {
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    for (int side = 0; side < 2; ++side)
      for (int i = 0; i < along; ++i)
        for (int j = 0; j < across; ++j) {
          ContactPoint c{};
          c.x = -0.5 * length + (i + 0.5) * length / along;
          c.y =
              (side == 0 ? half_gauge_ : -half_gauge_) - 0.5 * track_width + (j + 0.5) * track_width / across;
          contact_.push_back(c);
          const Eigen::Vector3d a(1.0, c.x, c.y);
          normal += a * a.transpose();
        }
    const Eigen::Matrix3d inverse = normal.inverse();
    for (ContactPoint& c : contact_) {
      const Eigen::Vector3d w = inverse * Eigen::Vector3d(1.0, c.x, c.y);
      c.w0 = w[0];
      c.wx = w[1];
      c.wy = w[2];
    }
  }

  // The chassis pose: x, y, yaw integrated; z, roll, pitch of the terrain plane under the tracks plus the
  // cleat vibration (belt speeds 0: none). Updates the terrain angles and the cleat channels.
  Eigen::Isometry3d chassis_pose(PlantWorkspace& ws, double belt_left = 0.0,
                                 double belt_right = 0.0) const noexcept {
    double z = 0.0, roll = 0.0, pitch = 0.0;
    if (terrain_ != nullptr) {
      const double c = std::cos(ws.yaw), s = std::sin(ws.yaw);
      double h0 = 0.0, hx = 0.0, hy = 0.0;
      for (const ContactPoint& p : contact_) {
        const double h = terrain_->height(ws.x + c * p.x - s * p.y, ws.y + s * p.x + c * p.y);
        h0 += p.w0 * h;
        hx += p.wx * h;
        hy += p.wy * h;
      }
      // The plane z = h0 + hx x' + hy y' (heading frame) holds the body x and y axes of
      // R = Rz(yaw) Ry(pitch) Rx(roll): -tan(pitch) = hx, tan(roll) = hy cos(pitch).
      z = h0;
      pitch = -std::atan(hx);
      roll = std::atan(hy * std::cos(pitch));
    }
    ws.ground_roll = roll;
    ws.ground_pitch = pitch;
    if (belt_left != 0.0 || belt_right != 0.0) {
      const double left = vibration_envelope(belt_left), right = vibration_envelope(belt_right);
      const double u_left = ws.left_travel / cleat_pitch_;
      const double u_right = ws.right_travel / cleat_pitch_ + ws.right_phase;
      const double heave_left = left * cleat(ws.cleats[0], u_left, ws.terrain_random);
      const double heave_right = right * cleat(ws.cleats[1], u_right, ws.terrain_random);
      const double pitch_left = left * cleat(ws.cleats[2], u_left - 0.25, ws.terrain_random);
      const double pitch_right = right * cleat(ws.cleats[3], u_right - 0.25, ws.terrain_random);
      z += vibration_z_ * 0.5 * (heave_left + heave_right);
      roll += vibration_roll_ * 0.5 * (heave_left - heave_right);  // left track up: positive roll
      pitch += vibration_pitch_ * 0.5 * (pitch_left + pitch_right);
    }
    return make_pose(Eigen::Vector3d(ws.x, ws.y, z), Eigen::Vector3d(roll, pitch, ws.yaw));
  }

  double vibration_envelope(double belt_speed) const noexcept {
    return std::min(1.0, std::abs(belt_speed) / vibration_full_speed_);
  }

  // One bump per cleat, u in pitches: zero where one cleat hands over to the next, so a new cleat's random
  // gain starts without a jump.
  double cleat(CleatChannel& channel, double u, Random& random) const noexcept {
    const double cell = std::floor(u);
    const auto index = static_cast<long long>(cell);
    if (index != channel.index) {
      channel.index = index;
      channel.gain = 1.0 - vibration_randomness_ * random.uniform();
    }
    return channel.gain * std::sin(kTwoPi * (u - cell));
  }

  void update_measurement(PlantWorkspace& ws) const noexcept {
    PlantMeasurement& m = ws.measurement;
    Random& random = ws.sensor_random;
    // t is when the readings arrive (now); the pose among them is the oldest held, latency_steps old.
    m.t = time(ws);
    const Eigen::Isometry3d& seen = ws.history[(ws.head + 1) % ws.history.size()];
    m.world_T_chassis = seen;
    if (mocap_position_noise_ > 0.0) {
      const Eigen::Vector3d e(random.normal(), random.normal(), random.normal());
      m.world_T_chassis.translation() += mocap_position_noise_ * e;
    }
    if (mocap_angle_noise_ > 0.0) {
      const Eigen::Vector3d e =
          mocap_angle_noise_ * Eigen::Vector3d(random.normal(), random.normal(), random.normal());
      const double angle = e.norm();
      if (angle > 0.0) m.world_T_chassis.linear() = so3::exp(e) * seen.linear();
    }
    // The IMU/odometry twist: current (no latency), with its own noise.
    m.has_twist = imu_twist_;
    m.chassis_twist = ws.twist;
    if (imu_twist_) {
      for (int i = 0; i < 3; ++i) {
        if (imu_linear_noise_ > 0.0) m.chassis_twist[i] += imu_linear_noise_ * random.normal();
        if (imu_angular_noise_ > 0.0) m.chassis_twist[3 + i] += imu_angular_noise_ * random.normal();
      }
    } else {
      m.chassis_twist.setZero();
    }
    const int n = static_cast<int>(ws.q.size());
    m.q = ws.q;
    m.qdot = ws.qdot;
    for (int i = 0; i < n; ++i) {
      if (encoder_noise_ > 0.0) m.q[i] += encoder_noise_ * random.normal();
      if (encoder_resolution_ > 0.0) m.q[i] = encoder_resolution_ * std::round(m.q[i] / encoder_resolution_);
      if (encoder_velocity_noise_ > 0.0) m.qdot[i] += encoder_velocity_noise_ * random.normal();
    }
  }

  const RobotModel* model_;
  const Terrain* terrain_ = nullptr;  // nullptr: flat ground at z = 0
  double dt_ = 1e-3;
  double v_alpha_ = 0.0, omega_alpha_ = 0.0, v_delta_ = 0.0, omega_delta_ = 0.0;
  double half_gauge_ = 0.0, y_left_ = 0.0, y_right_ = 0.0, x_icr_ = 0.0, ground_ratio_ = 1.0;
  double cleat_pitch_ = 0.1, vibration_z_ = 0.0, vibration_roll_ = 0.0, vibration_pitch_ = 0.0;
  double vibration_randomness_ = 0.0, vibration_full_speed_ = 1.0;
  double joint_alpha_ = 0.0, joint_delta_ = 0.0;
  JointVector velocity_limit_;
  double mocap_position_noise_ = 0.0, mocap_angle_noise_ = 0.0;
  std::size_t latency_steps_ = 0;
  std::size_t command_delay_steps_ = 0;
  double encoder_noise_ = 0.0, encoder_resolution_ = 0.0, encoder_velocity_noise_ = 0.0;
  bool imu_twist_ = true;
  double imu_linear_noise_ = 0.0, imu_angular_noise_ = 0.0;
  std::vector<ContactPoint> contact_;
};

const PluginDescriptor kPlugins[] = {describe<TrackedPlant>(
    PluginKind::kPlant, "tracked_plant",
    "heavy tracked chassis (first-order lag, ICR skid-steer slip, terrain contact, cleat vibration) with a "
    "lagged arm servo, motion capture and encoders, at 1 kHz",
    kParams)};

}  // namespace
}  // namespace emma

EMMA_PLUGIN_LIBRARY("0.1.0", emma::kPlugins)
