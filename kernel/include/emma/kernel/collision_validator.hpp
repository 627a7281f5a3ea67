// Whole-body collision validation with FCL: the robot's URDF collision geometry at a full SE(3) base pose and
// joint configuration against the world (primitives as FCL shapes, terrain and OctoMap occupancy as an
// fcl::OcTree). Success of a plan or a run is judged on this, against the manifest's clearances (Table I).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "emma/collision_envelope.hpp"
#include "emma/sdk/export.hpp"
#include "emma/kernel/manifest.hpp"
#include "emma/sdk/robot_model.hpp"
#include "emma/sdk/world.hpp"
#include "emma/path.hpp"

namespace emma {

struct LinkClearance {
  std::string link;
  BodyPart part = BodyPart::kBase;
  double distance = 0.0;  // m to the nearest obstacle; 0 when in contact or penetrating
  std::string nearest_obstacle;
};

struct CollisionPair {
  std::string link;
  std::string obstacle;  // the shape's name (or "shape <i>"), or "occupancy" for terrain / OctoMap cells
  double penetration_depth = 0.0;  // m, as FCL estimates it
};

struct CollisionReport {
  bool collision = false;
  std::vector<CollisionPair> pairs;
  std::vector<LinkClearance> links;        // every link with collision geometry
  std::array<double, 3> part_clearance{};  // min distance per BodyPart (base, arm, EE), m
};

struct PathValidation {
  bool collision_free = true;
  bool clearances_respected = true;  // every part at least its Table I clearance from the world
  int first_violation = -1;  // waypoint index of the first collision or clearance shortfall, -1 if none
  std::string first_violation_reason;
  int first_collision = -1;  // waypoint index of the first contact, -1 if none (a shortfall is not one)
  std::string first_collision_reason;
  std::array<double, 3> min_clearance{};  // over the path, per BodyPart, m
  std::array<int, 3> min_clearance_at{};  // waypoint index of each minimum
};

EMMA_API const char* body_part_name(BodyPart part);

class EMMA_API CollisionValidator {
 public:
  // Throws emma::Error if a link uses mesh geometry (not supported yet) .
  CollisionValidator(const RobotModel& model, const World& world, const Clearances& clearances);
  ~CollisionValidator();
  CollisionValidator(const CollisionValidator&) = delete;
  CollisionValidator& operator=(const CollisionValidator&) = delete;

  // Which body part a link belongs to: the EE is the last chain link and what hangs below it, the arm the
  // rest of the chain, the base everything else.
  BodyPart part_of(int link) const;

  CollisionReport check(const Eigen::Isometry3d& world_T_chassis, const JointVector& q) const;
  // Each waypoint with its planar base pose lifted to SE(3).
  PathValidation validate(const Path& path) const;
  // The same on full SE(3) chassis poses (an executed run), index-aligned with the joint vectors; the
  // indices reported are theirs.
  PathValidation validate_states(const std::vector<Eigen::Isometry3d>& chassis,
                                 const std::vector<JointVector>& q) const;
  // check() at each state with each part's distances exact only below `below[part]` (a part farther from
  // everything reports that bound) and no per-link rows: cheap where the bound is small.
  std::vector<CollisionReport> check_states(const std::vector<Eigen::Isometry3d>& chassis,
                                            const std::vector<JointVector>& q,
                                            const std::array<double, 3>& below) const;
  const Clearances& clearances() const;
  const RobotModel& model() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace emma
