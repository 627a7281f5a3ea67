// Plugin tracked_plant (Plant): the simulated Raigor-class heavy tracked chassis (~150 kg) carrying a UR5e,
// integrated at a fixed rate (1 kHz by default).
//
// Chassis. The commanded (v, omega) drive x, y, yaw through the lags, slip and skid-steer ICR model of
// plugins/common/track_drive.hpp (shared with mujoco_plant). z, roll, pitch rest on the terrain: a
// least-squares plane through heightmap samples under both tracks (the paper's bounded z/roll/pitch
// hypothesis, Sec. III-A: the planner plans in SE(2), the ground tilts the executed run), plus track-cleat
// vibration: a bump per cleat passing, its phase the distance each track has run, its amplitude growing with
// track speed and each cleat's height scaled by a seeded random gain, so the hull does not vibrate standing
// still.
//
// Arm. Each joint velocity command reaches the servos after a dead time (the controller's transport and
// interpolation delay), then the velocity follows it through a first-order servo lag, limited in
// acceleration and to the URDF velocity limit (the UR5e data-sheet speeds); positions integrate and stop at
// the limits.
//
// Sensors. plugins/common/plant_sensors.hpp (shared with mujoco_plant): the base pose as a motion-capture
// system reports it (latency, noise), the IMU/odometry twist and the joint encoders (noise, quantisation).
//
// step() is the real-time path: no allocation, no throw, bounded time. All randomness comes from the seed
// given to make_workspace (reset() re-seeds), so the same seed and commands give the same bytes.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "delay_line.hpp"
#include "emma/kernel/math/so3.hpp"
#include "emma/kernel/robot_model.hpp"
#include "emma/kernel/world.hpp"
#include "emma/plant.hpp"
#include "emma/plugin_export.hpp"
#include "plant_sensors.hpp"
#include "seeded_random.hpp"
#include "track_drive.hpp"

namespace emma {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;

const ParamSpec kParams[] = {
    {"rate_hz", ParamType::kDouble, "1000", 10.0, 100000.0, 0, nullptr, "Hz",
     "integration rate, time_step() = 1 / rate_hz; 1 kHz resolves the 20 ms arm servo lag and the cleat "
     "vibration (< 20 Hz below 2 m/s)"},
    EMMA_TRACK_DRIVE_PARAMS,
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
    EMMA_JOINT_COMMAND_DELAY_PARAM,
    {"joint_time_constant", ParamType::kDouble, "0.02", 1e-4, 1.0, 0, nullptr, "s",
     "first-order lag of each joint velocity behind its command (a UR joint servo answers speed commands "
     "within a few of its 2 ms control cycles)"},
    {"joint_acceleration_limit", ParamType::kDouble, "10.0", 1e-3, 1000.0, 0, nullptr, "rad/s^2",
     "largest joint acceleration; the data sheet gives speeds only (taken from the URDF velocity limits); "
     "10 rad/s^2 reaches the UR5e's 3.14 rad/s in about 0.3 s"},
    EMMA_PLANT_SENSOR_PARAMS,
};

// One cleat-bump signal: the cleat under it (index) and that cleat's random height gain.
struct CleatChannel {
  long long index = 0;
  double gain = 1.0;
};

class PlantWorkspace final : public Workspace {
 public:
  std::uint64_t seed = 0;
  SeededRandom terrain_random;  // cleat gains and phases: independent of the sensor settings
  SensorState sensors;
  // Chassis.
  TrackDriveState drive;
  double right_phase = 0.0;                      // right track's cleat phase offset, in pitches
  double ground_roll = 0.0, ground_pitch = 0.0;  // of the terrain plane (no vibration), rad
  CleatChannel cleats[4];                        // left, right heave; left, right pitch (quadrature)
  long long steps = 0;
  double t0 = 0.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Twist twist = Twist::Zero();
  // Arm: the joint velocity commands of the last command_delay_steps steps.
  JointVector q, qdot;
  DelayLine<JointVector> commands;
};

class TrackedPlant final : public Plant {
 public:
  explicit TrackedPlant(const PluginContext& c)
      : model_(c.robot()),
        dt_(1.0 / c.parameters().get_double("rate_hz")),
        drive_(c.parameters(), dt_, "tracked_plant"),
        sensors_(c.parameters(), dt_) {
    if (model_ == nullptr)
      throw std::runtime_error("tracked_plant needs the robot model (load it through a manifest)");
    const ParameterSet& p = c.parameters();
    cleat_pitch_ = p.get_double("cleat_pitch");
    vibration_z_ = p.get_double("vibration_z");
    vibration_roll_ = p.get_double("vibration_roll");
    vibration_pitch_ = p.get_double("vibration_pitch");
    vibration_randomness_ = p.get_double("vibration_randomness");
    vibration_full_speed_ = p.get_double("vibration_full_speed");
    command_delay_steps_ = whole_steps(p.get_double("joint_command_delay"), dt_);
    joint_alpha_ = 1.0 - std::exp(-dt_ / p.get_double("joint_time_constant"));
    joint_delta_ = p.get_double("joint_acceleration_limit") * dt_;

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
    set_up_contact(drive_.footprint_length(), drive_.track_width(),
                   static_cast<int>(p.get_int("terrain_points_along")),
                   static_cast<int>(p.get_int("terrain_points_across")));
  }

  double time_step() const noexcept override { return dt_; }

  std::unique_ptr<Workspace> make_workspace(std::uint64_t seed) const override {
    auto ws = std::make_unique<PlantWorkspace>();
    ws->seed = seed;
    sensors_.make(ws->sensors);
    ws->commands.assign(command_delay_steps_, JointVector::Zero(model_->dof()));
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
    ws.terrain_random.seed(splitmix64(ws.seed));
    // The chassis starts at rest (its initial twist is not taken): only x, y and yaw of the pose count; z,
    // roll and pitch come from the terrain there.
    TrackDrive::reset(ws.drive, initial.world_T_chassis.translation().x(),
                      initial.world_T_chassis.translation().y(),
                      rotation_to_rpy(initial.world_T_chassis.linear()).z());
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
    ws.pose = chassis_pose(ws, false);
    ws.twist.setZero();
    sensors_.reset(ws.sensors, ws.seed, ws.pose);
    ws.commands.fill(ws.qdot);  // as if it had been commanded what it does
    sensors_.update(ws.sensors, time(ws), ws.twist, ws.q, ws.qdot);
    return Status::kOk;
  }

  Status step(const PlantCommand& command, Workspace& workspace) const noexcept override {
    auto& ws = static_cast<PlantWorkspace&>(workspace);
    const int n = model_->dof();
    if (!std::isfinite(command.v) || !std::isfinite(command.omega) || command.qdot.size() != n ||
        !command.qdot.allFinite())
      return Status::kInvalidInput;

    drive_.step(ws.drive, command.v, command.omega, ws.ground_roll, ws.ground_pitch);
    const Eigen::Isometry3d previous = ws.pose;
    ws.pose = chassis_pose(ws, true);
    // World-frame twist of the chassis origin, differenced from the poses so it agrees with them (z, roll
    // and pitch rates included).
    ws.twist.head<3>() = (ws.pose.translation() - previous.translation()) / dt_;
    ws.twist.tail<3>() = so3::log(ws.pose.linear() * previous.linear().transpose()) / dt_;

    // Arm servos, on the command of command_delay_steps ago.
    ws.commands.push(command.qdot);
    const JointVector& servo_command = ws.commands.oldest();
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
    sensors_.record(ws.sensors, ws.pose);
    sensors_.update(ws.sensors, time(ws), ws.twist, ws.q, ws.qdot);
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
    out = static_cast<const PlantWorkspace&>(workspace).sensors.measurement;
  }

 private:
  // A heightmap sample point under a track (chassis heading frame) and its least-squares weights.
  struct ContactPoint {
    double x, y;        // m, in the heading frame (yaw only) at the chassis origin
    double w0, wx, wy;  // rows of (A^T A)^-1 A^T for the plane h = h0 + hx x + hy y
  };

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
          c.y = (side == 0 ? drive_.half_gauge() : -drive_.half_gauge()) - 0.5 * track_width +
                (j + 0.5) * track_width / across;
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

  // The chassis pose: x, y, yaw integrated; z, roll, pitch of the terrain plane under the tracks plus, when
  // `moving`, the cleat vibration at the last step's belt speeds. Updates the terrain angles and the cleats.
  Eigen::Isometry3d chassis_pose(PlantWorkspace& ws, bool moving) const noexcept {
    const TrackDriveState& d = ws.drive;
    const double belt_left = moving ? d.belt_left : 0.0, belt_right = moving ? d.belt_right : 0.0;
    double z = 0.0, roll = 0.0, pitch = 0.0;
    if (terrain_ != nullptr) {
      const double c = std::cos(d.yaw), s = std::sin(d.yaw);
      double h0 = 0.0, hx = 0.0, hy = 0.0;
      for (const ContactPoint& p : contact_) {
        const double h = terrain_->height(d.x + c * p.x - s * p.y, d.y + s * p.x + c * p.y);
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
      const double u_left = d.left_travel / cleat_pitch_;
      const double u_right = d.right_travel / cleat_pitch_ + ws.right_phase;
      const double heave_left = left * cleat(ws.cleats[0], u_left, ws.terrain_random);
      const double heave_right = right * cleat(ws.cleats[1], u_right, ws.terrain_random);
      const double pitch_left = left * cleat(ws.cleats[2], u_left - 0.25, ws.terrain_random);
      const double pitch_right = right * cleat(ws.cleats[3], u_right - 0.25, ws.terrain_random);
      z += vibration_z_ * 0.5 * (heave_left + heave_right);
      roll += vibration_roll_ * 0.5 * (heave_left - heave_right);  // left track up: positive roll
      pitch += vibration_pitch_ * 0.5 * (pitch_left + pitch_right);
    }
    return make_pose(Eigen::Vector3d(d.x, d.y, z), Eigen::Vector3d(roll, pitch, d.yaw));
  }

  double vibration_envelope(double belt_speed) const noexcept {
    return std::min(1.0, std::abs(belt_speed) / vibration_full_speed_);
  }

  // One bump per cleat, u in pitches: zero where one cleat hands over to the next, so a new cleat's random
  // gain starts without a jump.
  double cleat(CleatChannel& channel, double u, SeededRandom& random) const noexcept {
    const double cell = std::floor(u);
    const auto index = static_cast<long long>(cell);
    if (index != channel.index) {
      channel.index = index;
      channel.gain = 1.0 - vibration_randomness_ * random.uniform();
    }
    return channel.gain * std::sin(kTwoPi * (u - cell));
  }

  const RobotModel* model_;
  const Terrain* terrain_ = nullptr;  // nullptr: flat ground at z = 0
  double dt_;
  TrackDrive drive_;
  PlantSensors sensors_;
  double cleat_pitch_ = 0.1, vibration_z_ = 0.0, vibration_roll_ = 0.0, vibration_pitch_ = 0.0;
  double vibration_randomness_ = 0.0, vibration_full_speed_ = 1.0;
  double joint_alpha_ = 0.0, joint_delta_ = 0.0;
  JointVector velocity_limit_;
  std::size_t command_delay_steps_ = 0;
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
