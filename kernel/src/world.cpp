// World geometry: exact distances of primitives, terrain heights, rasterisation, OctoMap export.
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>

#include "emma/kernel/files.hpp"
#include "emma/kernel/world.hpp"

namespace emma {
namespace {

// Calls f(ix, iy, iz) for every cell whose centre may lie in [lo, hi] (the index range, clipped to the grid).
template <class F>
void for_cells_in_box(const OccupancyGrid& g, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                      const F& f) {
  int a[3], b[3];
  const int n[3] = {g.nx, g.ny, g.nz};
  for (int k = 0; k < 3; ++k) {
    a[k] = std::max(0, static_cast<int>(std::floor((lo[k] - g.origin[k]) / g.resolution - 0.5)));
    b[k] = std::min(n[k] - 1, static_cast<int>(std::ceil((hi[k] - g.origin[k]) / g.resolution - 0.5)));
  }
  for (int iz = a[2]; iz <= b[2]; ++iz)
    for (int iy = a[1]; iy <= b[1]; ++iy)
      for (int ix = a[0]; ix <= b[0]; ++ix) f(ix, iy, iz);
}

}  // namespace

double signed_distance(const WorldShape& s, const Eigen::Vector3d& p) {
  return signed_distance_local(s, s.pose.inverse() * p);
}

double signed_distance_local(const WorldShape& s, const Eigen::Vector3d& point) {
  Eigen::Vector3d local = point;
  const auto box_distance = [](const Eigen::Vector3d& q) {
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
  };
  switch (s.type) {
    case WorldShape::Type::kBox:
      return box_distance(local.cwiseAbs() - s.size / 2);
    case WorldShape::Type::kSphere:
      return local.norm() - s.size[0];
    case WorldShape::Type::kCylinder: {
      const Eigen::Vector2d q(std::hypot(local.x(), local.y()) - s.size[0],
                              std::abs(local.z()) - s.size[1] / 2);
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case WorldShape::Type::kPlane:
      if (s.size[0] == 0.0) return local.z();  // half-space below the plane
      local.z() += s.size[2] / 2;
      return box_distance(local.cwiseAbs() - s.size / 2);
  }
  return 0.0;
}

namespace {

// Gradient of a box's signed distance, local frame: towards the nearest face region outside, along the axis
// of the nearest face inside.
Eigen::Vector3d box_gradient(const Eigen::Vector3d& local, const Eigen::Vector3d& half) {
  const Eigen::Vector3d q = local.cwiseAbs() - half;
  const Eigen::Vector3d sign = local.unaryExpr([](double v) { return v < 0.0 ? -1.0 : 1.0; });
  if ((q.array() > 0.0).any()) {
    const Eigen::Vector3d outside = q.cwiseMax(0.0).cwiseProduct(sign);
    return outside.normalized();
  }
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  int axis = 0;
  q.maxCoeff(&axis);
  g[axis] = sign[axis];
  return g;
}

}  // namespace

Eigen::Vector3d signed_distance_gradient_local(const WorldShape& s, const Eigen::Vector3d& local) {
  switch (s.type) {
    case WorldShape::Type::kBox:
      return box_gradient(local, s.size / 2);
    case WorldShape::Type::kSphere: {
      const double n = local.norm();
      return n > 1e-12 ? Eigen::Vector3d(local / n) : Eigen::Vector3d::Zero();
    }
    case WorldShape::Type::kCylinder: {
      const double r = std::hypot(local.x(), local.y());
      const Eigen::Vector2d radial =
          r > 1e-12 ? Eigen::Vector2d(local.x() / r, local.y() / r) : Eigen::Vector2d::Zero();
      const Eigen::Vector2d q(r - s.size[0], std::abs(local.z()) - s.size[1] / 2);
      const double axial_sign = local.z() < 0.0 ? -1.0 : 1.0;
      Eigen::Vector2d g2;  // (radial, axial) components
      if ((q.array() > 0.0).any()) {
        g2 = q.cwiseMax(0.0).normalized();
      } else {
        g2 = q.x() > q.y() ? Eigen::Vector2d(1, 0) : Eigen::Vector2d(0, 1);
      }
      return Eigen::Vector3d(g2.x() * radial.x(), g2.x() * radial.y(), g2.y() * axial_sign);
    }
    case WorldShape::Type::kPlane:
      if (s.size[0] == 0.0) return Eigen::Vector3d::UnitZ();
      return box_gradient(local + Eigen::Vector3d(0, 0, s.size[2] / 2), s.size / 2);
  }
  return Eigen::Vector3d::Zero();
}

bool shape_box(const WorldShape& s, double margin, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  Eigen::Vector3d half = Eigen::Vector3d::Zero(), centre_local = Eigen::Vector3d::Zero();
  switch (s.type) {
    case WorldShape::Type::kBox:
      half = s.size / 2;
      break;
    case WorldShape::Type::kCylinder:
      half = {s.size[0], s.size[0], s.size[1] / 2};
      break;
    case WorldShape::Type::kSphere:
      half = Eigen::Vector3d::Constant(s.size[0]);
      break;
    case WorldShape::Type::kPlane:
      if (s.size[0] == 0.0) return false;
      half = s.size / 2;
      centre_local.z() = -s.size[2] / 2;  // a slab hangs below its plane
      break;
  }
  const Eigen::Vector3d centre = s.pose * centre_local;
  const Eigen::Vector3d extent = s.pose.linear().cwiseAbs() * half + Eigen::Vector3d::Constant(margin);
  lo = centre - extent;
  hi = centre + extent;
  return true;
}

double Terrain::height(double x, double y) const {
  const double u = std::clamp((x - origin.x()) / resolution, 0.0, static_cast<double>(nx - 1));
  const double v = std::clamp((y - origin.y()) / resolution, 0.0, static_cast<double>(ny - 1));
  const int i0 = std::min(static_cast<int>(u), std::max(nx - 2, 0)),
            j0 = std::min(static_cast<int>(v), std::max(ny - 2, 0));
  const int i1 = std::min(i0 + 1, nx - 1), j1 = std::min(j0 + 1, ny - 1);
  const double tu = u - i0, tv = v - j0;
  const auto h = [&](int i, int j) { return heights[static_cast<std::size_t>(j) * nx + i]; };
  return (1 - tv) * ((1 - tu) * h(i0, j0) + tu * h(i1, j0)) + tv * ((1 - tu) * h(i0, j1) + tu * h(i1, j1));
}

OccupancyGrid rasterize(const World& w) {
  OccupancyGrid g;
  g.origin = w.bounds.min;
  g.resolution = w.resolution;
  const Eigen::Vector3d extent = (w.bounds.max - w.bounds.min) / w.resolution;
  g.nx = static_cast<int>(std::ceil(extent.x()));
  g.ny = static_cast<int>(std::ceil(extent.y()));
  g.nz = static_cast<int>(std::ceil(extent.z()));
  g.cells.assign(static_cast<std::size_t>(g.nx) * g.ny * g.nz, OccupancyGrid::kFree);
  if (w.octomap) {
    // Cells inside the map's extent start unknown; the map's leaves make them free or occupied.
    double x0, y0, z0, x1, y1, z1;
    w.octomap->getMetricMin(x0, y0, z0);
    w.octomap->getMetricMax(x1, y1, z1);
    for_cells_in_box(g, {x0, y0, z0}, {x1, y1, z1},
                     [&](int ix, int iy, int iz) { g.cells[g.index(ix, iy, iz)] = OccupancyGrid::kUnknown; });
    for (auto it = w.octomap->begin_leafs(), end = w.octomap->end_leafs(); it != end; ++it) {
      const double half = it.getSize() / 2;
      const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
      const std::uint8_t value =
          w.octomap->isNodeOccupied(*it) ? OccupancyGrid::kOccupied : OccupancyGrid::kFree;
      const Eigen::Vector3d lo = c.array() - half, hi = c.array() + half;
      for_cells_in_box(g, lo, hi, [&](int ix, int iy, int iz) {
        const Eigen::Vector3d p = g.centre(ix, iy, iz);
        if (((p - lo).array() >= 0).all() && ((hi - p).array() > 0).all())
          g.cells[g.index(ix, iy, iz)] = value;
      });
    }
  }
  if (!w.terrain.empty()) {
    for (int iy = 0; iy < g.ny; ++iy) {
      for (int ix = 0; ix < g.nx; ++ix) {
        const Eigen::Vector3d c = g.centre(ix, iy, 0);
        const double h = w.terrain.height(c.x(), c.y());
        const int top =
            std::min(g.nz - 1, static_cast<int>(std::floor((h - g.origin.z()) / g.resolution - 0.5)));
        for (int iz = 0; iz <= top; ++iz) g.cells[g.index(ix, iy, iz)] = OccupancyGrid::kOccupied;
      }
    }
  }
  for (const WorldShape& s : w.shapes) {
    Eigen::Vector3d lo = w.bounds.min, hi = w.bounds.max;
    shape_box(s, 0.0, lo, hi);
    for_cells_in_box(g, lo, hi, [&](int ix, int iy, int iz) {
      if (signed_distance(s, g.centre(ix, iy, iz)) <= 0.0)
        g.cells[g.index(ix, iy, iz)] = OccupancyGrid::kOccupied;
    });
  }
  return g;
}

std::shared_ptr<octomap::OcTree> to_octree(const OccupancyGrid& g) {
  auto tree = std::make_shared<octomap::OcTree>(g.resolution);
  for (int iz = 0; iz < g.nz; ++iz)
    for (int iy = 0; iy < g.ny; ++iy)
      for (int ix = 0; ix < g.nx; ++ix) {
        const std::uint8_t cell = g.cells[g.index(ix, iy, iz)];
        if (cell == OccupancyGrid::kUnknown) continue;
        const Eigen::Vector3d c = g.centre(ix, iy, iz);
        tree->updateNode(
            octomap::point3d(static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z())),
            cell == OccupancyGrid::kOccupied, true);
      }
  tree->updateInnerOccupancy();
  tree->prune();
  return tree;
}

void save_octree(const OccupancyGrid& grid, const std::string& path) {
  const std::shared_ptr<octomap::OcTree> tree = to_octree(grid);
  const bool binary = path.size() > 3 && path.compare(path.size() - 3, 3, ".bt") == 0;
  write_file_atomically(path, [&](std::ostream& out) {
    if (!(binary ? tree->writeBinary(out) : tree->write(out)))
      throw Error("cannot write OctoMap '" + path + "'");
  });
}

}  // namespace emma
