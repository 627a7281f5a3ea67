// A feedback controller ticking at the control rate: base MPC, the F3B arm controller (Eq. 22-26), or a
// whole-body baseline. tick() is real-time code: bounded time, no allocation, no locks, no I/O, no throw.
#pragma once

#include <cmath>
#include <cstdint>

#include "emma/path.hpp"
#include "emma/plugin.hpp"

namespace emma {

enum ControlChannel : std::uint8_t {
  kChannelBase = 1u << 0,  // (v, omega) of the chassis
  kChannelArm = 1u << 1,   // joint velocities
};

struct ControllerInput {
  double t = 0.0;                                                     // s
  Eigen::Isometry3d world_T_chassis = Eigen::Isometry3d::Identity();  // measured SE(3) base pose
  Twist chassis_twist = Twist::Zero();                                // measured base twist, world frame
  JointVector q;                                                      // encoders
  JointVector qdot;
};

struct ControllerOutput {
  JointVector qdot_command;
  double v = 0.0;              // m/s, chassis forward
  double omega = 0.0;          // rad/s, chassis yaw rate
  std::uint8_t channels = 0;   // which of the above this controller set
  double solve_seconds = 0.0;  // time spent in the tick's optimiser, if any
};

// The sensor guard every controller applies first: sizes right for `dof` joints and no NaN/Inf anywhere.
inline bool input_is_finite(const ControllerInput& in, int dof) noexcept {
  return std::isfinite(in.t) && in.q.size() == dof && in.qdot.size() == dof && in.q.allFinite() &&
         in.qdot.allFinite() && in.world_T_chassis.matrix().allFinite() && in.chassis_twist.allFinite();
}

class EMMA_INTERFACE Controller : public Plugin {
 public:
  static constexpr PluginKind kKind = PluginKind::kController;
  PluginKind kind() const noexcept final { return kKind; }
  virtual std::uint8_t channels() const noexcept = 0;
  virtual std::unique_ptr<Workspace> make_workspace() const = 0;
  // Takes the timed reference path; the path must outlive the run. May size buffers (not real-time).
  virtual Status reset(const PathView& reference, Workspace& workspace) const = 0;
  // Switches a running controller to a new timed reference (a replan mid-run; the same lifetime rule),
  // keeping what it has learnt and its feedback state (integrators, filters, estimated slip) so that the
  // command stays continuous. Not real-time. The default restarts the controller as reset() does.
  virtual Status switch_reference(const PathView& reference, Workspace& workspace) const {
    return reset(reference, workspace);
  }
  // Should not throw (an in-tree controller's is noexcept); the execution loop catches what escapes, at
  // this boundary, and brings the robot to rest.
  virtual Status tick(const ControllerInput& input, ControllerOutput& output, Workspace& workspace) const = 0;
};

}  // namespace emma
