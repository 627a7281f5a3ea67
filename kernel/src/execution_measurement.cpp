#include "execution_measurement.hpp"

#include <cmath>

namespace emma::loop {

MeasurementBridge::MeasurementBridge(const ExecutionSettings& settings, double dt)
    : twist_from_poses_(settings.twist_from_poses),
      dt_(dt),
      estimator_(static_cast<int>(std::lround(settings.twist_window / dt)), dt) {
  pose_frame_.stamp = joints_frame_.stamp = -HUGE_VAL;  // nothing measured yet: older than any timeout
}

MeasurementStatus MeasurementBridge::update(double t, const SensorDelivery& delivery,
                                            const JointVector& last_command, ControllerInput& input) {
  MeasurementStatus status;
  status.replayed = std::max(0, delivery.count - 1);
  if (delivery.count > 1) estimator_.clear();  // the late frames replace what was carried on meanwhile
  for (int i = 0; i < delivery.count; ++i) {
    const SensorFrame& frame = delivery.frames[i];
    if (frame.has_pose) {
      pose_frame_ = frame;
      if (frame.measurement.world_T_chassis.matrix().allFinite())
        estimator_.add(frame.measurement.world_T_chassis);
    }
    joints_frame_ = frame;
  }
  const PlantMeasurement& joints = joints_frame_.measurement;
  // The twist an IMU with odometry reports, or the slope of the poses (carried-on ones included).
  const auto twist = [&] {
    return joints.has_twist && !twist_from_poses_ ? joints.chassis_twist : estimator_.twist();
  };
  input.t = t;
  status.pose_age = t - pose_frame_.stamp;
  if (status.pose_age <= 0.0) {
    input.world_T_chassis = pose_frame_.measurement.world_T_chassis;
  } else {  // carried on from the last pose with the twist over its age
    const Twist v = twist();
    const Eigen::Isometry3d& last = pose_frame_.measurement.world_T_chassis;
    const Eigen::Vector3d w = v.tail<3>() * status.pose_age;
    input.world_T_chassis.linear() =
        (w.norm() > 0.0 ? Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix()
                        : Eigen::Matrix3d::Identity()) *
        last.linear();
    input.world_T_chassis.translation() = last.translation() + v.head<3>() * status.pose_age;
    if (input.world_T_chassis.matrix().allFinite()) estimator_.add(input.world_T_chassis);
  }
  input.chassis_twist = twist();
  status.joints_age = t - joints_frame_.stamp;
  if (status.joints_age <= 0.0) {
    input.q = joints.q;
    input.qdot = joints.qdot;
    q_bridged_ = joints.q;
  } else {  // the joints moved as they were told
    q_bridged_ += last_command * dt_;
    input.q = q_bridged_;
    input.qdot = last_command;
  }
  status.pose_ok = input.world_T_chassis.matrix().allFinite();
  status.joints_ok = input.q.allFinite() && input.qdot.allFinite();
  return status;
}

}  // namespace emma::loop
