// Plugin tracked_plant (Plant): the simulated Raigor-class heavy tracked chassis (~150 kg) carrying the arm,
// at a fixed rate (1 kHz by default): the drive, cleat vibration, servo shaping, sensors and Plant plumbing
// of plugins/common (shared with mujoco_plant), and here the chassis resting on a least-squares plane through
// the terrain under its tracks and the arm's joints integrated within their limits. README.md beside this
// file says what is simulated and why, and lists the parameters.
//
// step() is the real-time path: no allocation, no throw, bounded time. All randomness comes from the seed
// given to make_workspace (reset() re-seeds), so the same seed and commands give the same bytes.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "emma/param_spec.hpp"
#include "emma/plugin_common/simulated_plant.hpp"
#include "emma/plugin_export.hpp"
#include "emma/sdk/world.hpp"

namespace emma {
namespace {

const ParamSpec kParams[] = {
    real_param("rate_hz", "1000", "Hz",
               "integration rate, time_step() = 1 / rate_hz; 1 kHz resolves the 20 ms arm servo lag and the "
               "cleat vibration (< 20 Hz below 2 m/s)")
        .range(10.0, 100000.0),
    EMMA_TRACK_DRIVE_PARAMS,
    int_param("terrain_points_along", "6", "",
              "heightmap samples along each track for the contact plane (least squares over both tracks)")
        .range(2, 64),
    int_param("terrain_points_across", "1", "", "heightmap samples across each track (1 = its centre line)")
        .range(1, 8),
    EMMA_CLEAT_VIBRATION_PARAMS,
    EMMA_JOINT_SERVO_PARAMS,
    EMMA_PLANT_SENSOR_PARAMS,
};

class PlantWorkspace final : public SimulatedPlantWorkspace {
 public:
  double ground_roll = 0.0, ground_pitch = 0.0;  // of the terrain plane (no vibration), rad
};

class TrackedPlant final : public SimulatedPlant {
 public:
  explicit TrackedPlant(const PluginContext& c) : SimulatedPlant(c, "tracked_plant") {
    const ParameterSet& p = c.parameters();
    if (const World* world = c.world(); world != nullptr && !world->terrain.empty()) {
      if (!(world->terrain.resolution > 0.0))
        throw std::runtime_error("tracked_plant: the world's terrain has no resolution");
      terrain_ = &world->terrain;
    }
    set_up_contact(drive_.footprint_length(), drive_.track_width(),
                   static_cast<int>(p.get_int("terrain_points_along")),
                   static_cast<int>(p.get_int("terrain_points_across")));
  }

  std::unique_ptr<Workspace> make_workspace(std::uint64_t seed) const override {
    auto ws = std::make_unique<PlantWorkspace>();
    reset(prepare(*ws, seed), *ws);
    return ws;
  }

  Status reset(const PlantState& initial, Workspace& workspace) const noexcept override {
    auto& ws = static_cast<PlantWorkspace&>(workspace);
    if (!valid(initial)) return Status::kInvalidInput;
    // The chassis starts at rest (its initial twist is not taken): only x, y and yaw of the pose count; z,
    // roll and pitch come from the terrain there.
    start_drive(ws, initial.world_T_chassis);
    ws.q = initial.q.cwiseMax(robot_->lower_limits()).cwiseMin(robot_->upper_limits());
    if (initial.qdot.size() == robot_->dof())
      ws.qdot = initial.qdot.cwiseMax(-servo_.velocity_limits()).cwiseMin(servo_.velocity_limits());
    else
      ws.qdot = JointVector::Zero(robot_->dof());
    ws.pose = chassis_pose(ws, false);
    ws.commands.fill(ws.qdot);  // as if it had been commanded what it does
    start_clock(ws, initial.t);
    return Status::kOk;
  }

  Status step(const PlantCommand& command, Workspace& workspace) const noexcept override {
    auto& ws = static_cast<PlantWorkspace&>(workspace);
    if (!valid(command)) return Status::kInvalidInput;

    drive_.step(ws.drive, command.v, command.omega, ws.ground_roll, ws.ground_pitch);
    const Eigen::Isometry3d previous = ws.pose;
    ws.pose = chassis_pose(ws, true);

    // Arm servos, on the command of command_delay_steps ago.
    ws.commands.push(command.qdot);
    const JointVector& servo_command = ws.commands.oldest();
    const JointVector& lower = robot_->lower_limits();
    const JointVector& upper = robot_->upper_limits();
    for (int i = 0; i < robot_->dof(); ++i) {
      double qd = servo_.next(i, ws.qdot[i], servo_command[i]);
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
    finish_step(ws, previous);
    return Status::kOk;
  }

 private:
  // A heightmap sample point under a track (chassis heading frame) and its least-squares weights.
  struct ContactPoint {
    double x, y;        // m, in the heading frame (yaw only) at the chassis origin
    double w0, wx, wy;  // rows of (A^T A)^-1 A^T for the plane h = h0 + hx x + hy y
  };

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
    if (moving) vibration_.offsets(ws.vibration, d, z, roll, pitch);
    return make_pose(Eigen::Vector3d(d.x, d.y, z), Eigen::Vector3d(roll, pitch, d.yaw));
  }

  const Terrain* terrain_ = nullptr;  // nullptr: flat ground at z = 0
  std::vector<ContactPoint> contact_;
};

const PluginDescriptor kPlugins[] = {describe<TrackedPlant>(
    "tracked_plant",
    "heavy tracked chassis (first-order lag, ICR skid-steer slip, terrain contact, cleat vibration) with a "
    "lagged arm servo, motion capture and encoders, at 1 kHz",
    kParams)};

}  // namespace
}  // namespace emma

EMMA_PLUGIN_LIBRARY("0.1.0", emma::kPlugins)
