#include "collision_world.hpp"

namespace emma::collision_detail {

fcl::Transform3d to_fcl(const Eigen::Isometry3d& t) {
  fcl::Transform3d out = fcl::Transform3d::Identity();
  out.linear() = t.linear();
  out.translation() = t.translation();
  return out;
}

std::shared_ptr<fcl::CollisionGeometryd> world_geometry(const WorldShape& s, Eigen::Isometry3d& pose) {
  pose = s.pose;
  switch (s.type) {
    case WorldShape::Type::kBox:
      return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
    case WorldShape::Type::kCylinder:
      return std::make_shared<fcl::Cylinderd>(s.size[0], s.size[1]);
    case WorldShape::Type::kSphere:
      return std::make_shared<fcl::Sphered>(s.size[0]);
    case WorldShape::Type::kPlane:
      if (s.size[0] == 0.0) {  // half-space below the plane: FCL keeps n . x <= d, in world coordinates
        const Eigen::Vector3d n = s.pose.linear().col(2);
        pose = Eigen::Isometry3d::Identity();
        return std::make_shared<fcl::Halfspaced>(n, n.dot(s.pose.translation()));
      }
      pose = s.pose * Eigen::Translation3d(0, 0, -s.size[2] / 2);
      return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
  }
  return nullptr;
}

std::shared_ptr<octomap::OcTree> occupancy_octree(const World& world) {
  if (world.terrain.empty() && !world.octomap) return nullptr;
  World without_shapes = world;
  without_shapes.shapes.clear();
  const OccupancyGrid g = rasterize(without_shapes);
  auto tree = std::make_shared<octomap::OcTree>(g.resolution);
  bool any = false;
  for (int iz = 0; iz < g.nz; ++iz)
    for (int iy = 0; iy < g.ny; ++iy)
      for (int ix = 0; ix < g.nx; ++ix) {
        if (g.cells[g.index(ix, iy, iz)] != OccupancyGrid::kOccupied) continue;
        const auto solid = [&](int x, int y, int z) {
          return x < 0 || y < 0 || z < 0 || x >= g.nx || y >= g.ny || z >= g.nz ||
                 g.cells[g.index(x, y, z)] == OccupancyGrid::kOccupied;
        };
        if (solid(ix - 1, iy, iz) && solid(ix + 1, iy, iz) && solid(ix, iy - 1, iz) &&
            solid(ix, iy + 1, iz) && solid(ix, iy, iz - 1) && solid(ix, iy, iz + 1)) {
          continue;
        }
        const Eigen::Vector3d c = g.centre(ix, iy, iz);
        tree->updateNode(
            octomap::point3d(static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z())),
            true, true);
        any = true;
      }
  if (!any) return nullptr;
  tree->updateInnerOccupancy();
  return tree;
}

}  // namespace emma::collision_detail
