// What the nullspace_interpolator tests share: the UR5e robot's interpolator and IK, waypoints consistent
// with FK, SE(3) interpolation and pose distances, and the consistency measures of a refined path.
#pragma once

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <memory>
#include <string>

#include "emma/ik_solver.hpp"
#include "emma/interpolator.hpp"
#include "emma/kernel/robot.hpp"
#include "nullspace_projection.hpp"

namespace emma::nullspace_test {

inline const std::string kSource = EMMA_SOURCE_DIR;
inline const std::string kManifest = kSource + "/robots/raigor_ur5e/manifest.yaml";

inline Eigen::Isometry3d chassis_T_ee(const RobotModel& m, const JointVector& q) {
  return m.chassis_T_arm_base() * m.fk(q);
}

// A waypoint whose EE is its base (+) FK(q), as a planner hands them over.
inline Waypoint consistent(const RobotModel& m, const Pose2& base, const JointVector& q, double t) {
  Waypoint w;
  w.base = base;
  w.q = q;
  w.t = t;
  w.ee = to_isometry(base) * chassis_T_ee(m, q);
  return w;
}

inline JointVector joints(std::initializer_list<double> values) {
  JointVector q(static_cast<int>(values.size()));
  int i = 0;
  for (double v : values) q[i++] = v;
  return q;
}

// Uniform SE(3) interpolation: position linear, rotation R_a Exp(s Log(R_a^T R_b)).
inline Eigen::Isometry3d se3_interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s) {
  const Eigen::AngleAxisd rel(a.linear().transpose() * b.linear());
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = a.linear() * Eigen::AngleAxisd(s * rel.angle(), rel.axis()).toRotationMatrix();
  out.translation() = (1 - s) * a.translation() + s * b.translation();
  return out;
}

inline double pose_distance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return std::max((a.translation() - b.translation()).norm(),
                  Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle());
}

inline double max_step(const Waypoint& a, const Waypoint& b) {
  return (b.q - a.q).cwiseAbs().maxCoeff();
}

struct Loaded {
  std::unique_ptr<Robot> robot;
  const Interpolator* interpolator = nullptr;
  const IkSolver* ik = nullptr;
};

inline Loaded load(const RobotLoadOptions& options = {}, const std::string& manifest = kManifest) {
  Loaded l;
  l.robot = Robot::load(manifest, options);
  l.interpolator = l.robot->find<Interpolator>("interpolator");
  l.ik = l.robot->find<IkSolver>("ik");
  return l;
}

// The paper's first-order step alone (no planar correction).
inline Loaded load_first_order(const std::string& manifest = kManifest) {
  RobotLoadOptions options;
  options.overrides.push_back({"interpolator", RawParameter{"correction_iterations", "0", "test", {}}});
  return load(options, manifest);
}

// What test (2) measures over a refined path.
struct Consistency {
  double plane = 0.0;        // max |z|, |roll|, |pitch| of world_T_chassis = EE (+) FK(q)^-1
  double ee_vs_base = 0.0;   // max distance between EE and to_isometry(base) (+) FK(q)
  double plane_step = 0.0;   // max change of z/roll/pitch between neighbours
  double joint_step = 0.0;   // max joint step between neighbours
  double base_offset = 0.0;  // max |(x, y)| distance of an inserted base from the first waypoint's
  double yaw_offset = 0.0;
  double lateral = 0.0;  // max sideways base step into an inserted waypoint (nullspace::lateral_residual), m
};

inline Consistency measure(const RobotModel& m, const Path& path) {
  Consistency c;
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Waypoint& w = path[i];
    const Eigen::Isometry3d chassis = nullspace::chassis_pose(m, w.ee, w.q);
    const Eigen::Vector3d rpy = rotation_to_rpy(chassis.linear());
    const Eigen::Vector3d plane(chassis.translation().z(), rpy.x(), rpy.y());
    if (i > 0) {
      c.plane_step = std::max(c.plane_step, (plane - previous).cwiseAbs().maxCoeff());
      c.joint_step = std::max(c.joint_step, max_step(path[i - 1], w));
    }
    previous = plane;
    if ((w.flags & kWaypointInserted) == 0) continue;
    c.lateral = std::max(c.lateral, std::abs(nullspace::lateral_residual(chassis, path[i - 1].base)));
    c.plane = std::max(c.plane, plane.cwiseAbs().maxCoeff());
    c.ee_vs_base = std::max(c.ee_vs_base, pose_distance(w.ee, to_isometry(w.base) * chassis_T_ee(m, w.q)));
    c.base_offset =
        std::max(c.base_offset, std::hypot(w.base.x - path.front().base.x, w.base.y - path.front().base.y));
    c.yaw_offset = std::max(c.yaw_offset, std::abs(w.base.yaw - path.front().base.yaw));
  }
  return c;
}

}  // namespace emma::nullspace_test
