// What the loop knows of the robot at each tick (execution.cpp): the newest delivered measurement of each
// sensor, and across a gap (a motion-capture dropout, measurements held back) its last value carried on: the
// base pose with the measured twist, the joints with the loop's own command. A burst of late frames is
// replayed in order.
#pragma once

#include "emma/controller.hpp"
#include "execution_faults.hpp"
#include "twist_estimator.hpp"

namespace emma::loop {

struct MeasurementStatus {
  bool pose_ok = true, joints_ok = true;    // finite
  double pose_age = 0.0, joints_age = 0.0;  // s since the newest frame of each was captured
  int replayed = 0;                         // frames delivered this tick beyond one (a burst)
  bool bridged() const { return pose_age > 0.0 || joints_age > 0.0; }
};

class MeasurementBridge {
 public:
  MeasurementBridge(const ExecutionSettings& settings, double dt);

  // The controllers' input at t from this tick's frames and, for bridged joints, the command of the tick
  // before (`last_command`, the joint velocities the servos were told).
  MeasurementStatus update(double t, const SensorDelivery& delivery, const JointVector& last_command,
                           ControllerInput& input);

 private:
  bool twist_from_poses_;
  double dt_;
  TwistEstimator estimator_;
  SensorFrame pose_frame_, joints_frame_;  // the newest of each
  JointVector q_bridged_;
};

}  // namespace emma::loop
