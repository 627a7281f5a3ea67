// A hard constraint on the path (paper Sec. III-A). Equalities of the fixed-pose kind, Eq. (13), are enforced
// by holding the EE vertices of their window fixed (as in g2o); inequalities, Eq. (12), are penalised by a
// cost and evaluated here so the planner can report what is still violated.
#pragma once

#include "emma/path.hpp"
#include "emma/plugin.hpp"

namespace emma {

enum class ConstraintSense {
  kFixedPose,  // h(x_i) = 0 by fixing the EE vertex to fixed_pose(i)
  kLessEqual,  // h(x_i) <= 0
};

class EMMA_INTERFACE Constraint : public Plugin {
 public:
  static constexpr PluginKind kKind = PluginKind::kConstraint;
  PluginKind kind() const noexcept final { return kKind; }
  virtual ConstraintSense sense() const noexcept = 0;
  virtual int dimension() const noexcept = 0;
  // Whether waypoint i of an N-waypoint path is constrained.
  virtual bool applies(int i, int path_size) const noexcept = 0;
  // For kFixedPose: the world_T_ee the vertex is held at.
  virtual Eigen::Isometry3d fixed_pose(int /*i*/) const noexcept { return Eigen::Isometry3d::Identity(); }
  // h(x_i) into h[dimension()].
  virtual Status evaluate(const Waypoint& x, int i, double* h) const noexcept = 0;
};

}  // namespace emma
