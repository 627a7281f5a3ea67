// The world as the collision validator's FCL objects (collision_validator.cpp): primitives as FCL shapes,
// terrain and OctoMap occupancy as one octree.
#pragma once

#include <fcl/fcl.h>
#include <octomap/OcTree.h>

#include <memory>

#include "emma/kernel/world.hpp"

namespace emma::collision_detail {

fcl::Transform3d to_fcl(const Eigen::Isometry3d& t);

// The FCL geometry of a world shape and, into `pose`, where it sits (a plane is a slab or a half-space).
std::shared_ptr<fcl::CollisionGeometryd> world_geometry(const WorldShape& s, Eigen::Isometry3d& pose);

// Terrain and OctoMap occupancy as an octree of its surface cells (interior cells cannot be reached first);
// null when the world has neither.
std::shared_ptr<octomap::OcTree> occupancy_octree(const World& world);

}  // namespace emma::collision_detail
