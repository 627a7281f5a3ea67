// Sample points on the robot's centre line (base - shoulder - elbow - wrist - EE, paper Fig. 4) at which the
// distance field is read, plus the chassis footprint and the elbow midline n_k used by Algorithm 1.
#pragma once

#include <cstdint>

#include "emma/plugin.hpp"
#include "emma/types.hpp"

namespace emma {

enum class BodyPart : std::uint8_t { kBase = 0, kArm = 1, kEndEffector = 2 };

struct EnvelopePoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world frame, m
  double radius = 0.0;                                 // m, to subtract from the field's distance
  BodyPart part = BodyPart::kArm;
};

struct EnvelopeSample {
  EnvelopePoint* points = nullptr;  // caller-owned, capacity = point_capacity()
  int count = 0;
  // Fig. 4: n_k, the unit vector from the midpoint of the base-EE line towards the elbow, and that midpoint
  // (where Algorithm 1 reads the ESDF gradient n_o).
  Eigen::Vector3d midline_origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d elbow_midline = Eigen::Vector3d::Zero();
};

class EMMA_INTERFACE CollisionEnvelope : public Plugin {
 public:
  static constexpr PluginKind kKind = PluginKind::kCollisionEnvelope;
  PluginKind kind() const noexcept final { return kKind; }
  virtual int point_capacity() const noexcept = 0;
  virtual std::unique_ptr<Workspace> make_workspace() const = 0;
  // world_T_chassis is the full SE(3) base pose; q the arm joints. Points of part kBase lie on the chassis:
  // they depend on world_T_chassis alone (Algorithm 1 reads them once for all IK branches of a waypoint).
  virtual Status sample(const Eigen::Isometry3d& world_T_chassis, const JointVector& q, EnvelopeSample& out,
                        Workspace& workspace) const noexcept = 0;
};

}  // namespace emma
