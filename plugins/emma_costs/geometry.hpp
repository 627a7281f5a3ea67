// Shared pieces of the EMMa costs: the arm's shoulder point from the base pose, and SO(3) log and its
// Jacobian.
#pragma once

#include <cmath>

#include "emma/kernel/robot_model.hpp"
#include "emma/path.hpp"

namespace emma::costs {

// Where the arm's shoulder (the second chain joint's origin, where the upper arm turns) sits on the chassis,
// from the URDF at q = 0: the paper measures the EE's distance D from the base (Eq. 5, 7, 12) with h_b its
// height; we measure from this point, which for the Raigor is 0.25 m ahead of the chassis origin.
struct Shoulder {
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();  // chassis-frame x, y
  double height = 0.0;                               // h_b, m above the chassis frame
};
Shoulder shoulder_of(const RobotModel& model);

// World position of the shoulder for a planar base pose, and its derivative with respect to the base yaw.
inline Eigen::Vector2d shoulder_xy(const Shoulder& s, const Pose2& base, Eigen::Vector2d* d_yaw = nullptr) {
  const double c = std::cos(base.yaw), sn = std::sin(base.yaw);
  if (d_yaw != nullptr)
    *d_yaw = Eigen::Vector2d(-sn * s.offset.x() - c * s.offset.y(), c * s.offset.x() - sn * s.offset.y());
  return Eigen::Vector2d(base.x + c * s.offset.x() - sn * s.offset.y(),
                         base.y + sn * s.offset.x() + c * s.offset.y());
}

inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Rotation vector of r (|result| <= pi).
inline Eigen::Vector3d so3_log(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

// Inverse of the left Jacobian of SO(3) at phi: Log(Exp(d) Exp(phi)) = phi + J_l^-1(phi) d + O(d^2), and
// Log(Exp(phi) Exp(d)) = phi + J_l^-1(-phi) d (the right Jacobian inverse).
inline Eigen::Matrix3d so3_left_jacobian_inverse(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d w = skew(phi);
  if (theta < 1e-6) return Eigen::Matrix3d::Identity() - 0.5 * w + w * w / 12.0;
  const double half = 0.5 * theta;
  const double coefficient = (1.0 - half * std::cos(half) / std::sin(half)) / (theta * theta);
  return Eigen::Matrix3d::Identity() - 0.5 * w + coefficient * w * w;
}

}  // namespace emma::costs
