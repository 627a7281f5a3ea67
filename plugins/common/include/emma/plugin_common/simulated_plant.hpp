// The Plant plumbing the simulated tracked robots share (tracked_plant, mujoco_plant): the workspace's true
// state, drive, vibration and sensors; the checks on reset() and step() input; state() and measure(); and
// the end of a step (the chassis twist from the poses, the clock, the sensors' reading). What each plant
// simulates between those stays its own. Header-only; nothing here allocates after make_workspace.
#pragma once

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "emma/plant.hpp"
#include "emma/plugin_common/cleat_vibration.hpp"
#include "emma/plugin_common/delay_line.hpp"
#include "emma/plugin_common/joint_servo.hpp"
#include "emma/plugin_common/plant_sensors.hpp"
#include "emma/plugin_common/track_drive.hpp"
#include "emma/sdk/math/so3.hpp"
#include "emma/sdk/robot_model.hpp"

namespace emma {

// What every simulated plant's workspace holds; a plant derives its own with what it adds.
class SimulatedPlantWorkspace : public Workspace {
 public:
  std::uint64_t seed = 0;  // make_workspace's: reset() re-seeds the vibration and the sensors from it
  TrackDriveState drive;
  CleatState vibration;
  SensorState sensors;
  DelayLine<JointVector> commands;                         // the joint speed commands of the dead time
  JointVector q, qdot;                                     // the joints' true state
  long long steps = 0;                                     // since reset
  double t0 = 0.0;                                         // the clock at reset
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // the chassis' true pose
  Twist twist = Twist::Zero();                             // its world-frame twist at the chassis origin
};

class SimulatedPlant : public Plant {
 public:
  double time_step() const noexcept final { return dt_; }

  void state(const Workspace& workspace, PlantState& out) const noexcept final {
    const auto& ws = static_cast<const SimulatedPlantWorkspace&>(workspace);
    out.t = time(ws);
    out.world_T_chassis = ws.pose;
    out.chassis_twist = ws.twist;
    out.q = ws.q;
    out.qdot = ws.qdot;
  }

  void measure(const Workspace& workspace, PlantMeasurement& out) const noexcept final {
    out = static_cast<const SimulatedPlantWorkspace&>(workspace).sensors.measurement;
  }

 protected:
  // `name` (the plugin's) heads the errors: no robot model, more joints than kMaxDof.
  SimulatedPlant(const PluginContext& c, const char* name)
      : robot_(c.robot()),
        dt_(1.0 / c.parameters().get_double("rate_hz")),
        drive_(c.parameters(), dt_, name),
        sensors_(c.parameters(), dt_),
        servo_(c.parameters(), dt_, c.robot() != nullptr ? c.robot()->velocity_limits() : JointVector()),
        vibration_(c.parameters()) {
    if (robot_ == nullptr)
      throw std::runtime_error(std::string(name) + " needs the robot model (load it through a manifest)");
    if (robot_->dof() > kMaxDof)
      throw std::runtime_error(std::string(name) + ": the arm has more than kMaxDof joints");
  }

  // Sizes the sensors' pose history and the command delay (allocates: make_workspace) and returns the start
  // make_workspace resets to: at rest, the joints at zero within their limits.
  PlantState prepare(SimulatedPlantWorkspace& ws, std::uint64_t seed) const {
    const int n = robot_->dof();
    ws.seed = seed;
    sensors_.make(ws.sensors);
    ws.commands.assign(servo_.delay_steps(), JointVector::Zero(n));
    PlantState initial;
    initial.q = JointVector::Zero(n).cwiseMax(robot_->lower_limits()).cwiseMin(robot_->upper_limits());
    initial.qdot = JointVector::Zero(n);
    return initial;
  }

  // reset()'s input: joints of the arm's size (qdot may be empty), all finite.
  bool valid(const PlantState& initial) const noexcept {
    const int n = robot_->dof();
    return initial.q.size() == n && initial.q.allFinite() &&
           (initial.qdot.size() == 0 || (initial.qdot.size() == n && initial.qdot.allFinite())) &&
           initial.world_T_chassis.matrix().allFinite() && std::isfinite(initial.t);
  }

  // step()'s input: finite, one speed per joint.
  bool valid(const PlantCommand& command) const noexcept {
    return std::isfinite(command.v) && std::isfinite(command.omega) && command.qdot.size() == robot_->dof() &&
           command.qdot.allFinite();
  }

  // The drive at rest at the pose's x, y and yaw (its z, roll and pitch are the ground's), the vibration's
  // stream re-seeded (the sensors' is seeded in start_clock).
  void start_drive(SimulatedPlantWorkspace& ws, const Eigen::Isometry3d& world_T_chassis) const noexcept {
    vibration_.reset(ws.vibration, ws.seed);
    TrackDrive::reset(ws.drive, world_T_chassis.translation().x(), world_T_chassis.translation().y(),
                      rotation_to_rpy(world_T_chassis.linear()).z());
  }

  // The end of reset(), once ws.pose, q and qdot hold the start: the clock at t0, the chassis at rest, the
  // sensors seeded, their history filled with the pose, and their first reading.
  void start_clock(SimulatedPlantWorkspace& ws, double t0) const noexcept {
    ws.steps = 0;
    ws.t0 = t0;
    ws.twist.setZero();
    sensors_.reset(ws.sensors, ws.seed, ws.pose);
    sensors_.update(ws.sensors, time(ws), ws.twist, ws.q, ws.qdot);
  }

  // The end of step(), once ws.pose, q and qdot hold the new state: the world-frame twist differenced from
  // the poses (so it agrees with them, z, roll and pitch rates included), the clock, the sensors' reading.
  void finish_step(SimulatedPlantWorkspace& ws, const Eigen::Isometry3d& previous) const noexcept {
    ws.twist.head<3>() = (ws.pose.translation() - previous.translation()) / dt_;
    ws.twist.tail<3>() = so3::log(ws.pose.linear() * previous.linear().transpose()) / dt_;
    ++ws.steps;
    sensors_.record(ws.sensors, ws.pose);
    sensors_.update(ws.sensors, time(ws), ws.twist, ws.q, ws.qdot);
  }

  double time(const SimulatedPlantWorkspace& ws) const noexcept {
    return ws.t0 + static_cast<double>(ws.steps) * dt_;
  }

  const RobotModel* robot_;
  double dt_;
  TrackDrive drive_;
  PlantSensors sensors_;
  JointSpeedShaping servo_;
  CleatVibration vibration_;
};

}  // namespace emma
