// A simulated robot (tracked chassis + arm) integrated at its own fixed time step; all randomness from the
// seed given to make_workspace, so a run repeats exactly.
#pragma once

#include <cstdint>

#include "emma/plugin.hpp"
#include "emma/types.hpp"

namespace emma {

struct PlantCommand {
  JointVector qdot;    // rad/s
  double v = 0.0;      // m/s
  double omega = 0.0;  // rad/s
};

struct PlantState {
  double t = 0.0;
  Eigen::Isometry3d world_T_chassis =
      Eigen::Isometry3d::Identity();    // true SE(3) pose (z/roll/pitch from terrain)
  Twist chassis_twist = Twist::Zero();  // world frame
  JointVector q;
  JointVector qdot;
};

struct PlantMeasurement {
  double t = 0.0;
  Eigen::Isometry3d world_T_chassis = Eigen::Isometry3d::Identity();  // as a motion-capture system reports it
  JointVector q;                                                      // encoders
  JointVector qdot;
  // The chassis twist (world frame, at the chassis origin) as an on-board IMU fused with track odometry
  // reports it: what a controller's feedforward should use rather than differentiated poses. Only when
  // has_twist; a plant without such a sensor leaves it false and the loop estimates the twist from poses.
  Twist chassis_twist = Twist::Zero();
  bool has_twist = false;
};

class EMMA_INTERFACE Plant : public Plugin {
 public:
  static constexpr PluginKind kKind = PluginKind::kPlant;
  PluginKind kind() const noexcept final { return kKind; }
  virtual double time_step() const noexcept = 0;  // s
  virtual std::unique_ptr<Workspace> make_workspace(std::uint64_t seed) const = 0;
  virtual Status reset(const PlantState& initial, Workspace& workspace) const noexcept = 0;
  virtual Status step(const PlantCommand& command, Workspace& workspace) const noexcept = 0;
  virtual void state(const Workspace& workspace, PlantState& out) const noexcept = 0;
  virtual void measure(const Workspace& workspace, PlantMeasurement& out) const noexcept = 0;
};

}  // namespace emma
