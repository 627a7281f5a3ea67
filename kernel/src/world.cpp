#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "emma/kernel/world.hpp"
#include "world_parser.hpp"

namespace emma {
namespace {

Eigen::Vector3d read_vector3(const yaml::Field& f) {
  f.expect_sequence();
  if (f.node.size() != 3) f.fail("expected 3 numbers, found " + std::to_string(f.node.size()));
  return {f.element(0).as_double(), f.element(1).as_double(), f.element(2).as_double()};
}

Eigen::Vector2d read_vector2(const yaml::Field& f) {
  f.expect_sequence();
  if (f.node.size() != 2) f.fail("expected 2 numbers, found " + std::to_string(f.node.size()));
  return {f.element(0).as_double(), f.element(1).as_double()};
}

double positive(const yaml::Field& f, const char* what) {
  const double v = f.as_double();
  if (!(v > 0.0)) f.fail(std::string(what) + " must be > 0, found " + f.node.Scalar());
  return v;
}

WorldShape parse_shape(const yaml::Field& f) {
  f.expect_map();
  WorldShape s;
  s.where = f.where();
  const std::string type = f.child("type").as_string();
  static const std::vector<std::string> kTypes = {"box", "cylinder", "sphere", "plane"};
  if (type == "box") {
    f.check_keys({"type", "name", "position", "rpy", "size"});
    s.type = WorldShape::Type::kBox;
    s.size = read_vector3(f.child("size"));
    for (int k = 0; k < 3; ++k) {
      if (!(s.size[k] > 0.0)) f.child("size").fail("box sizes must be > 0 m");
    }
  } else if (type == "cylinder") {
    f.check_keys({"type", "name", "position", "rpy", "radius", "length"});
    s.type = WorldShape::Type::kCylinder;
    s.size = {positive(f.child("radius"), "radius"), positive(f.child("length"), "length"), 0.0};
  } else if (type == "sphere") {
    f.check_keys({"type", "name", "position", "radius"});
    s.type = WorldShape::Type::kSphere;
    s.size = {positive(f.child("radius"), "radius"), 0.0, 0.0};
  } else if (type == "plane") {
    f.check_keys({"type", "name", "position", "rpy", "size", "thickness"});
    s.type = WorldShape::Type::kPlane;
    if (f.has("size")) {
      const Eigen::Vector2d extent = read_vector2(f.child("size"));
      if (!(extent.x() > 0.0 && extent.y() > 0.0)) f.child("size").fail("plane extents must be > 0 m");
      s.size = {extent.x(), extent.y(),
                f.has("thickness") ? positive(f.child("thickness"), "thickness") : 0.05};
    } else if (f.has("thickness")) {
      f.child("thickness").fail("an unbounded plane (no size) is a half-space and has no thickness");
    }
  } else {
    std::string message = "unknown obstacle type '" + type + "' (box, cylinder, sphere, plane)";
    const std::string hint = yaml::closest_match(type, kTypes);
    if (!hint.empty()) message += " - did you mean '" + hint + "'?";
    f.child("type").fail(message);
  }
  if (f.has("name")) s.name = f.child("name").as_string();
  const Eigen::Vector3d position =
      f.has("position") ? read_vector3(f.child("position")) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d rpy = f.has("rpy") ? read_vector3(f.child("rpy")) : Eigen::Vector3d::Zero();
  s.pose = make_pose(position, rpy);
  return s;
}

// Smooth radial profile: 1 at the centre, 0 at the rim (a raised cosine).
double radial_profile(const Eigen::Vector2d& p, const Eigen::Vector2d& centre, double radius) {
  const double r = (p - centre).norm();
  return r >= radius ? 0.0 : 0.5 * (1.0 + std::cos(M_PI * r / radius));
}

struct Feature {
  enum class Type { kPit, kBump, kRamp } type = Type::kPit;
  Eigen::Vector2d a = Eigen::Vector2d::Zero();  // centre (pit, bump) or start (ramp)
  Eigen::Vector2d b = Eigen::Vector2d::Zero();  // end (ramp)
  double radius_or_width = 0.0;
  double amount = 0.0;  // depth, height or rise
};

double feature_height(const Feature& f, const Eigen::Vector2d& p) {
  switch (f.type) {
    case Feature::Type::kPit:
      return -f.amount * radial_profile(p, f.a, f.radius_or_width);
    case Feature::Type::kBump:
      return f.amount * radial_profile(p, f.a, f.radius_or_width);
    case Feature::Type::kRamp: {  // a wedge rising from 0 at `a` to `amount` at `b`, width across
      const Eigen::Vector2d axis = f.b - f.a;
      const double t = (p - f.a).dot(axis) / axis.squaredNorm();
      const double lateral = std::abs((p - f.a).x() * axis.y() - (p - f.a).y() * axis.x()) / axis.norm();
      return (t >= 0.0 && t <= 1.0 && lateral <= f.radius_or_width / 2) ? f.amount * t : 0.0;
    }
  }
  return 0.0;
}

// Heights from a CSV (row iy = 0 first, one column per ix, metres) or a PGM (P2/P5; top image row is the
// largest y; height = value / maxval * max_height).
std::vector<double> read_height_file(const yaml::Field& field, const std::string& path, double max_height,
                                     int& nx, int& ny) {
  std::ifstream in(path, std::ios::binary);
  if (!in) field.fail("cannot open terrain file '" + path + "'");
  std::vector<double> heights;
  const bool pgm = path.size() > 4 && path.compare(path.size() - 4, 4, ".pgm") == 0;
  if (!pgm) {
    std::string line;
    int row = 0;
    nx = -1;
    while (std::getline(in, line)) {
      ++row;
      if (line.empty() || line[0] == '#') continue;
      std::stringstream cells(line);
      std::string cell;
      int columns = 0;
      while (std::getline(cells, cell, ',')) {
        std::size_t used = 0;
        double v = 0.0;
        try {
          v = std::stod(cell, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || !std::isfinite(v)) {
          throw ConfigError({path, row, columns + 1}, "", "not a finite height: '" + cell + "'");
        }
        heights.push_back(v);
        ++columns;
      }
      if (nx >= 0 && columns != nx) {
        throw ConfigError(
            {path, row, 0}, "",
            "row has " + std::to_string(columns) + " heights, the first had " + std::to_string(nx));
      }
      nx = columns;
    }
    if (nx <= 0) throw ConfigError({path, 0, 0}, "", "no heights in the file");
    ny = static_cast<int>(heights.size()) / nx;
    return heights;
  }
  std::string magic;
  in >> magic;
  const auto next_int = [&] {
    in >> std::ws;
    while (in.peek() == '#') {
      std::string comment;
      std::getline(in, comment);
      in >> std::ws;
    }
    int v = -1;
    in >> v;
    return v;
  };
  nx = next_int();
  ny = next_int();
  const int maxval = next_int();
  if ((magic != "P2" && magic != "P5") || nx <= 0 || ny <= 0 || maxval <= 0 || maxval > 255 || !in) {
    throw ConfigError({path, 1, 0}, "", "not a PGM (P2/P5, 8-bit) heightmap");
  }
  heights.assign(static_cast<std::size_t>(nx) * ny, 0.0);
  if (magic == "P5") in.get();  // the single whitespace before binary data
  for (int row = 0; row < ny; ++row) {
    for (int ix = 0; ix < nx; ++ix) {
      int value = 0;
      if (magic == "P5") {
        const int c = in.get();
        value = c;
      } else {
        in >> value;
      }
      if (!in || value < 0 || value > maxval)
        throw ConfigError({path, 0, 0}, "", "PGM data ends early or is bad");
      heights[static_cast<std::size_t>(ny - 1 - row) * nx + ix] = max_height * value / maxval;
    }
  }
  return heights;
}

Terrain parse_terrain(const yaml::Field& f, const std::string& directory) {
  f.check_keys({"origin", "size", "resolution", "base_height", "features", "file", "max_height"});
  Terrain t;
  t.resolution = positive(f.child("resolution"), "resolution");
  t.origin = read_vector2(f.child("origin"));
  if (f.has("file")) {
    if (f.has("features") || f.has("size"))
      f.child("file").fail("give either file or size + features, not both");
    const yaml::Field file = f.child("file");
    const double max_height = f.has("max_height") ? positive(f.child("max_height"), "max_height") : 1.0;
    t.heights =
        read_height_file(file, yaml::resolve_path(directory, file.as_string()), max_height, t.nx, t.ny);
    return t;
  }
  const Eigen::Vector2d size = read_vector2(f.child("size"));
  if (!(size.x() > 0.0 && size.y() > 0.0)) f.child("size").fail("terrain size must be > 0 m");
  t.nx = static_cast<int>(std::ceil(size.x() / t.resolution)) + 1;
  t.ny = static_cast<int>(std::ceil(size.y() / t.resolution)) + 1;
  const double base = f.has("base_height") ? f.child("base_height").as_double() : 0.0;
  std::vector<Feature> features;
  if (f.has("features")) {
    const yaml::Field list = f.child("features");
    list.expect_sequence();
    for (std::size_t i = 0; i < list.node.size(); ++i) {
      const yaml::Field e = list.element(i);
      const std::string type = e.child("type").as_string();
      Feature feature;
      if (type == "pit" || type == "bump") {
        e.check_keys({"type", "center", type == "pit" ? "depth" : "height", "radius"});
        feature.type = type == "pit" ? Feature::Type::kPit : Feature::Type::kBump;
        feature.a = read_vector2(e.child("center"));
        feature.radius_or_width = positive(e.child("radius"), "radius");
        feature.amount =
            positive(e.child(type == "pit" ? "depth" : "height"), type == "pit" ? "depth" : "height");
      } else if (type == "ramp") {
        e.check_keys({"type", "start", "end", "width", "height"});
        feature.type = Feature::Type::kRamp;
        feature.a = read_vector2(e.child("start"));
        feature.b = read_vector2(e.child("end"));
        if ((feature.b - feature.a).norm() < 1e-9) e.child("end").fail("a ramp needs start != end");
        feature.radius_or_width = positive(e.child("width"), "width");
        feature.amount = e.child("height").as_double();
      } else {
        e.child("type").fail("unknown terrain feature '" + type + "' (pit, bump, ramp)");
      }
      features.push_back(feature);
    }
  }
  t.heights.assign(static_cast<std::size_t>(t.nx) * t.ny, base);
  for (int iy = 0; iy < t.ny; ++iy) {
    for (int ix = 0; ix < t.nx; ++ix) {
      const Eigen::Vector2d p = t.origin + t.resolution * Eigen::Vector2d(ix, iy);
      double& h = t.heights[static_cast<std::size_t>(iy) * t.nx + ix];
      for (const Feature& feature : features) h += feature_height(feature, p);
    }
  }
  return t;
}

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

std::shared_ptr<const World> parse_world(const yaml::Field& f, const std::string& directory) {
  f.expect_map();
  f.check_keys({"resolution", "bounds", "memory_budget_mb", "obstacles", "terrain", "octomap"});
  auto w = std::make_shared<World>();
  w->file = f.file;
  const yaml::Field resolution = f.child("resolution");
  w->resolution = resolution.as_double();
  if (!(w->resolution > 0.0)) resolution.fail("resolution must be > 0 m, found " + resolution.node.Scalar());
  const yaml::Field bounds = f.child("bounds");
  bounds.check_keys({"min", "max"});
  w->bounds.min = read_vector3(bounds.child("min"));
  w->bounds.max = read_vector3(bounds.child("max"));
  for (int k = 0; k < 3; ++k) {
    if (!(w->bounds.max[k] > w->bounds.min[k]))
      bounds.child("max").fail("bounds.max must exceed bounds.min on every axis");
  }
  // A grid cell costs 1 byte of occupancy and 4 bytes of distance field.
  const Eigen::Vector3d cells = ((w->bounds.max - w->bounds.min) / w->resolution).array().ceil();
  const double megabytes = cells.prod() * 5.0 / (1024.0 * 1024.0);
  const double budget =
      f.has("memory_budget_mb") ? positive(f.child("memory_budget_mb"), "memory_budget_mb") : 2048.0;
  if (megabytes > budget) {
    resolution.fail("the grid would take " + std::to_string(static_cast<long long>(megabytes)) + " MB (" +
                    std::to_string(static_cast<long long>(cells.prod())) + " cells), over memory_budget_mb " +
                    std::to_string(static_cast<long long>(budget)) +
                    "; coarsen the resolution or shrink the bounds");
  }
  if (f.has("obstacles")) {
    const yaml::Field obstacles = f.child("obstacles");
    obstacles.expect_sequence();
    for (std::size_t i = 0; i < obstacles.node.size(); ++i)
      w->shapes.push_back(parse_shape(obstacles.element(i)));
  }
  if (f.has("terrain")) w->terrain = parse_terrain(f.child("terrain"), directory);
  if (f.has("octomap")) {
    const yaml::Field file = f.child("octomap");
    w->octomap_file = yaml::resolve_path(directory, file.as_string());
    std::ifstream probe(w->octomap_file);
    if (!probe) file.fail("cannot open OctoMap file '" + w->octomap_file + "'");
    std::shared_ptr<octomap::OcTree> tree;
    if (w->octomap_file.size() > 3 && w->octomap_file.compare(w->octomap_file.size() - 3, 3, ".bt") == 0) {
      tree = std::make_shared<octomap::OcTree>(w->resolution);
      if (!tree->readBinary(w->octomap_file))
        file.fail("'" + w->octomap_file + "' is not a binary OctoMap (.bt)");
    } else {
      std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(w->octomap_file));
      auto* as_octree = dynamic_cast<octomap::OcTree*>(any.get());
      if (as_octree == nullptr) file.fail("'" + w->octomap_file + "' is not an OcTree (.ot)");
      any.release();
      tree.reset(as_octree);
    }
    w->octomap = tree;
  }
  return w;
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
  const std::string partial = path + ".partial";
  const bool written = binary ? tree->writeBinary(partial) : tree->write(partial);
  if (!written) {
    std::filesystem::remove(partial);
    throw Error("cannot write OctoMap '" + path + "'");
  }
  std::filesystem::rename(partial, path);
}

}  // namespace emma
