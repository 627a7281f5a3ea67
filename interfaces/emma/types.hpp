// Shared value types and the frame/angle conventions used everywhere in EMMa.
//
// Conventions (written once, here):
//  * SE(3) poses are Eigen::Isometry3d; "a_T_b" maps coordinates in frame b to frame a.
//  * Roll-pitch-yaw as in URDF: R = Rz(yaw) * Ry(pitch) * Rx(roll), angles in radians.
//  * The planar base pose (paper: x_b in SE(2)) is Pose2{x, y, yaw}; lifted to SE(3) with z = roll = pitch =
//  0.
//  * Twists are [linear; angular] (6-vector), geometric Jacobians likewise: rows 0-2 linear, 3-5 angular.
//  * Units: metres, radians, seconds.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace emma {

// Largest joint count the fixed-capacity joint types hold: hot paths use these to avoid heap allocation.
inline constexpr int kMaxDof = 12;

using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxDof, 1>;
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::ColMajor, 6, kMaxDof>;
using Twist = Eigen::Matrix<double, 6, 1>;

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

// Wraps an angle to [-pi, pi).
inline double wrap_angle(double a) {
  constexpr double kTwoPi = 2.0 * M_PI;
  a = std::fmod(a + M_PI, kTwoPi);
  if (a < 0.0) a += kTwoPi;
  return a - M_PI;
}

// The yaw halfway from `from` to `to` along the shorter turn: the heading of the chord of a step of constant
// curvature.
inline double mean_yaw(const Pose2& from, const Pose2& to) {
  return from.yaw + 0.5 * wrap_angle(to.yaw - from.yaw);
}

// The sideways offset (m) of `to` from `from` in the frame of their mean yaw, -sin(yaw_m) dx + cos(yaw_m) dy:
// zero on every step a skid-steer chassis drives without sliding (straight, arcs, turning on the spot,
// forwards or backwards).
inline double sideways_offset(const Pose2& from, const Pose2& to) {
  const double yaw = mean_yaw(from, to);
  return -std::sin(yaw) * (to.x - from.x) + std::cos(yaw) * (to.y - from.y);
}

// R = Rz(yaw) Ry(pitch) Rx(roll), the URDF convention.
inline Eigen::Matrix3d rpy_to_rotation(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// Inverse of rpy_to_rotation; returns (roll, pitch, yaw) with pitch in [-pi/2, pi/2].
inline Eigen::Vector3d rotation_to_rpy(const Eigen::Matrix3d& r) {
  const double pitch = std::atan2(-r(2, 0), std::hypot(r(0, 0), r(1, 0)));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return {roll, pitch, yaw};
}

inline Eigen::Isometry3d make_pose(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rpy_to_rotation(rpy.x(), rpy.y(), rpy.z());
  t.translation() = xyz;
  return t;
}

// The planar base pose lifted to SE(3) (z = roll = pitch = 0).
inline Eigen::Isometry3d to_isometry(const Pose2& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.x, p.y, 0.0);
  return t;
}

// The planar part of an SE(3) base pose: x, y and the yaw of its x axis (the inverse of to_isometry on the
// plane).
inline Pose2 planar_pose(const Eigen::Isometry3d& world_T_chassis) {
  const Eigen::Matrix3d& r = world_T_chassis.linear();
  return {world_T_chassis.translation().x(), world_T_chassis.translation().y(), std::atan2(r(1, 0), r(0, 0))};
}

// Status of a hot-path call (IK, cost evaluation, control tick). Hot paths never throw.
enum class Status : int {
  kOk = 0,
  kUnreachable,   // target outside the reachable set
  kSingular,      // at or too near a kinematic singularity to give a well-defined answer
  kNotConverged,  // iterative method ran out of budget
  kJointLimits,   // only solutions outside the joint limits exist
  kInvalidInput,  // NaN/Inf or wrong sizes in the input
  kDiverged,      // a guard tripped (NaN in state, runaway error)
  kInternalError,
};

inline const char* to_string(Status s) {
  switch (s) {
    case Status::kOk:
      return "ok";
    case Status::kUnreachable:
      return "unreachable";
    case Status::kSingular:
      return "singular";
    case Status::kNotConverged:
      return "not_converged";
    case Status::kJointLimits:
      return "joint_limits";
    case Status::kInvalidInput:
      return "invalid_input";
    case Status::kDiverged:
      return "diverged";
    case Status::kInternalError:
      return "internal_error";
  }
  return "unknown";
}

}  // namespace emma
