// The coordinated path of the paper: waypoints x_i = [EE pose in SE(3) | base pose in SE(2)] (Sec. III-A),
// with the joint configuration derived for each, not optimised.
#pragma once

#include <cstdint>
#include <vector>

#include "emma/types.hpp"

namespace emma {

// Tangent of one waypoint, the 9 optimisation variables per waypoint of Eq. (1):
//   [0..2] EE position increment (world), [3..5] EE rotation increment (world frame, R <- Exp(d) R),
//   [6..8] base x, y, yaw increments.
inline constexpr int kWaypointTangentDim = 9;

enum WaypointFlags : std::uint8_t {
  kWaypointFixed = 1u << 0,     // EE vertex held fixed, Eq. (13)
  kWaypointMarked = 1u << 1,    // marked by Algorithm 1 for obstacle terms
  kWaypointInserted = 1u << 2,  // inserted by Algorithm 2
  kWaypointHeld = 1u << 3,      // EE and base held: a replan's waypoints beyond its re-join stretch
};

struct Waypoint {
  Eigen::Isometry3d ee = Eigen::Isometry3d::Identity();  // world_T_ee
  Pose2 base;                                            // chassis pose in the plane
  JointVector q;                                         // arm joints at this waypoint
  double t = 0.0;                                        // time stamp, s
  std::uint8_t flags = 0;
};

using Path = std::vector<Waypoint>;

// x <- x (+) delta for one waypoint's 9-D tangent (the convention above): the one definition solvers, costs
// and their tests share.
inline void retract(Waypoint& x, const double* delta) {
  x.ee.translation() += Eigen::Vector3d(delta[0], delta[1], delta[2]);
  const Eigen::Vector3d rotation(delta[3], delta[4], delta[5]);
  const double angle = rotation.norm();
  if (angle > 0.0)
    x.ee.linear() = Eigen::AngleAxisd(angle, rotation / angle).toRotationMatrix() * x.ee.linear();
  x.base.x += delta[6];
  x.base.y += delta[7];
  x.base.yaw += delta[8];
}

// Read-only view of a path, for interfaces that must not own or resize it.
struct PathView {
  const Waypoint* data = nullptr;
  int size = 0;
  const Waypoint& operator[](int i) const { return data[i]; }
};

inline PathView view(const Path& p) {
  return PathView{p.data(), static_cast<int>(p.size())};
}

}  // namespace emma
