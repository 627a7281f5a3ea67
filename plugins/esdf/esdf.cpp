// Plugin esdf (DistanceField): the world's Euclidean signed distance field on a dense grid, built once at
// creation with an exact linear-time transform (edt.hpp), queried by trilinear interpolation.
//
// Values live at cell centres: a free cell holds (sqrt(D_out) - 1/2) * resolution, an occupied one
// -(sqrt(D_in) - 1/2) * resolution, where D_out / D_in are the squared centre distances (in cells) to the
// nearest occupied / free cell; so the field crosses zero on the faces between free and occupied cells.
// That voxel field's gradient points at the nearest occupied cell, which on a tilted or curved surface can
// sit 3-4 cells off the true nearest point (up to ~27 deg of error a few voxels out). So the transform also
// carries, for every cell, which primitive obstacle its nearest occupied cell belongs to (a feature
// transform of the rasteriser's labels), and the cell then holds that primitive's exact analytic distance
// and gradient, one evaluation per cell, wherever it agrees with the voxel field to within its error (where
// it does not, something else is nearer: a touching obstacle, terrain). Terrain and OctoMap occupancy have
// no analytic surface and stay voxel-exact, with the gradient from central differences over the neighbours
// (which averages the staircase ripple). The gradient is stored per cell and interpolated like the distance.
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

#include "edt.hpp"
#include "emma/distance_field.hpp"
#include "emma/kernel/log.hpp"
#include "emma/kernel/world.hpp"
#include "emma/plugin_export.hpp"
#include "huge_buffer.hpp"
#include "two_threads.hpp"

namespace emma {
namespace {

const char* const kUnknownChoices[] = {"occupied", "free", nullptr};

const ParamSpec kParams[] = {
    {"unknown_space", ParamType::kString, "occupied", -HUGE_VAL, HUGE_VAL, 0, kUnknownChoices, "",
     "how cells an OctoMap has not observed count (occupied is the safe choice for rescue)"},
    {"outside_distance", ParamType::kDouble, "0.0", -100.0, 100.0, 0, nullptr, "m",
     "distance answered outside the map's bounds (0: the map's edge acts as an obstacle surface), gradient "
     "0"},
    {"max_distance", ParamType::kDouble, "100.0", 0.0, 1e6, 0, nullptr, "m",
     "distances are capped here (also the answer everywhere in a world without obstacles)"},
    {"exact_band", ParamType::kDouble, "100.0", 0.0, 1e6, 0, nullptr, "m",
     "cells this close to a primitive obstacle hold its exact analytic distance and gradient (0: voxel "
     "only)"},
};

// One cell, 8 bytes: distance (m) and the gradient's direction in 1/127 steps (0.45 deg), together so a query
// reads one line per corner pair and the 9.6 M-cell map takes 77 MB.
struct Cell {
  float d;
  std::int8_t gx, gy, gz;
  std::uint8_t exact;  // 1: d and the gradient are a primitive's analytic ones
};
static_assert(sizeof(Cell) == 8, "one cell is 8 bytes");

class Esdf final : public DistanceField {
 public:
  explicit Esdf(const PluginContext& c)
      : outside_distance_(c.parameters().get_double("outside_distance")),
        max_distance_(c.parameters().get_double("max_distance")) {
    const World* world = c.world();
    if (world == nullptr) {  // no scenario (e.g. `emma info`): an empty map
      logger().debug("esdf '{}': no world; every query answers outside_distance", c.instance_name());
      return;
    }
    const auto start = std::chrono::steady_clock::now();
    const double band = c.parameters().get_double("exact_band");
    std::vector<std::uint16_t> shape_of_cell;  // empty: voxel only
    OccupancyGrid grid = rasterize(*world, band > 0.0 && !world->shapes.empty() ? &shape_of_cell : nullptr);
    nx_ = grid.nx;
    ny_ = grid.ny;
    nz_ = grid.nz;
    origin_ = grid.origin;
    resolution_ = grid.resolution;
    inverse_resolution_ = 1.0 / resolution_;
    const bool unknown_occupied = c.parameters().get_string("unknown_space") == "occupied";
    for (std::uint8_t& cell : grid.cells) {  // in place: 1 = solid
      cell = cell == OccupancyGrid::kOccupied || (unknown_occupied && cell == OccupancyGrid::kUnknown);
    }
    build(*world, grid.cells.data(), shape_of_cell, band);
    logger().info("esdf '{}': {} x {} x {} cells at {} m in {:.3f} s", c.instance_name(), nx_, ny_, nz_,
                  resolution_,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }

  FieldBounds bounds() const noexcept override {
    return {origin_, origin_ + resolution_ * Eigen::Vector3d(nx_, ny_, nz_), resolution_};
  }

  double distance(const Eigen::Vector3d& p) const noexcept override {
    Eigen::Vector3d unused;
    return interpolate<false>(p, unused);
  }

  double distance_and_gradient(const Eigen::Vector3d& p, Eigen::Vector3d& gradient) const noexcept override {
    return interpolate<true>(p, gradient);
  }

 private:
  std::size_t slab_begin(int iz) const { return static_cast<std::size_t>(nx_) * ny_ * iz; }
  std::size_t cell_index(int ix, int iy, int iz) const {
    return static_cast<std::size_t>(ix) +
           static_cast<std::size_t>(nx_) * (iy + static_cast<std::size_t>(ny_) * iz);
  }

  // The cells from the solid mask and, if not empty, the rasteriser's shape labels: the two one-sided
  // transforms, then each cell's distance (exact near its primitive, see the top) and gradient.
  void build(const World& world, const std::uint8_t* solid, std::vector<std::uint16_t>& shape_of_cell,
             double band) {
    const std::size_t n = static_cast<std::size_t>(nx_) * ny_ * nz_;
    const bool labelled = !shape_of_cell.empty();
    HugeBuffer<float> to_solid(n), to_free(n);
    HugeBuffer<std::uint16_t> nearest(labelled ? n : 0);
    edt::squared_distance(solid, false, nx_, ny_, nz_, to_free.data());
    edt::squared_distance(solid, true, nx_, ny_, nz_, to_solid.data(),
                          labelled ? shape_of_cell.data() : nullptr, nearest.data());
    std::vector<Eigen::Isometry3d> shape_T_world;
    for (const WorldShape& shape : world.shapes) shape_T_world.push_back(shape.pose.inverse());
    const float res = static_cast<float>(resolution_), cap = static_cast<float>(max_distance_);
    // The voxel field is within ~0.9 cell of the true distance; an analytic value more than this above it
    // belongs to a primitive that is not the nearest obstacle.
    const double tolerance = 1.5 * resolution_;
    cells_ = HugeBuffer<Cell>(n);
    for_two_halves(nz_, [&](int z0, int z1) {
      for (int iz = z0; iz < z1; ++iz)
        for (int iy = 0; iy < ny_; ++iy)
          for (int ix = 0; ix < nx_; ++ix) {
            const std::size_t i = cell_index(ix, iy, iz);
            Cell& cell = cells_[i];
            const float voxel =
                solid[i] ? -(std::sqrt(to_free[i]) - 0.5f) * res : (std::sqrt(to_solid[i]) - 0.5f) * res;
            cell.d = std::clamp(voxel, -cap, cap);
            cell.exact = 0;
            const std::uint16_t label = !labelled ? kNoShape : solid[i] ? shape_of_cell[i] : nearest[i];
            if (label == kNoShape || label == kSeveralShapes || std::abs(voxel) > band) continue;
            const std::size_t k = label - 1u;
            const Eigen::Vector3d local = shape_T_world[k] * centre(ix, iy, iz);
            Eigen::Vector3d gradient;
            const double exact = signed_distance_local(world.shapes[k], local, gradient);
            if (exact > voxel + tolerance) continue;
            cell.d = static_cast<float>(std::clamp(exact, -max_distance_, max_distance_));
            set_direction(cell, world.shapes[k].pose.linear() * gradient);
            cell.exact = 1;
          }
    });
    store_gradient();
  }

  Eigen::Vector3d centre(int ix, int iy, int iz) const {
    return origin_ + resolution_ * Eigen::Vector3d(ix + 0.5, iy + 0.5, iz + 0.5);
  }

  // The unit direction in 1/127 steps, rounded to nearest (by hand: std::lround is a libm call per axis).
  static void set_direction(Cell& cell, const Eigen::Vector3d& unit) {
    const auto quantise = [](double u) {
      return static_cast<std::int8_t>(static_cast<int>(127.0 * u + (u < 0.0 ? -0.5 : 0.5)));
    };
    cell.gx = quantise(unit.x());
    cell.gy = quantise(unit.y());
    cell.gz = quantise(unit.z());
  }

  // Central-difference gradient of the stored distances (one-sided on the map's faces), except in cells whose
  // exact gradient is already set.
  void store_gradient() {
    const std::size_t sy = static_cast<std::size_t>(nx_), sz = static_cast<std::size_t>(nx_) * ny_;
    for_two_halves(nz_, [&](int z0, int z1) {
      for (int iz = z0; iz < z1; ++iz)
        for (int iy = 0; iy < ny_; ++iy)
          for (int ix = 0; ix < nx_; ++ix) {
            const std::size_t i = cell_index(ix, iy, iz);
            if (cells_[i].exact) continue;
            const auto difference = [&](int index, int count, std::size_t stride) {
              const std::size_t lo = index > 0 ? i - stride : i, hi = index + 1 < count ? i + stride : i;
              return hi == lo ? 0.0f : (cells_[hi].d - cells_[lo].d) / static_cast<float>((hi - lo) / stride);
            };
            const float gx = difference(ix, nx_, 1), gy = difference(iy, ny_, sy),
                        gz = difference(iz, nz_, sz);
            const float norm = std::sqrt(gx * gx + gy * gy + gz * gz);
            const double inverse = norm > 1e-12f ? 1.0 / norm : 0.0;
            set_direction(cells_[i], Eigen::Vector3d(gx * inverse, gy * inverse, gz * inverse));
          }
    });
  }

  // Trilinear interpolation between cell centres; near the map's faces the outer half cell repeats the edge.
  // Written out in scalars: this is the planner's innermost call.
  template <bool kGradient>
  double interpolate(const Eigen::Vector3d& p, Eigen::Vector3d& gradient) const noexcept {
    const double ux = (p.x() - origin_.x()) * inverse_resolution_,
                 uy = (p.y() - origin_.y()) * inverse_resolution_,
                 uz = (p.z() - origin_.z()) * inverse_resolution_;
    if (!(ux >= 0.0 && uy >= 0.0 && uz >= 0.0 && ux <= nx_ && uy <= ny_ && uz <= nz_) || cells_.empty()) {
      if constexpr (kGradient) gradient.setZero();
      return outside_distance_;
    }
    int ix, iy, iz;
    double tx, ty, tz;
    corner(ux, nx_, ix, tx);
    corner(uy, ny_, iy, ty);
    corner(uz, nz_, iz, tz);
    const std::size_t sx = nx_ > 1 ? 1 : 0, sy = ny_ > 1 ? static_cast<std::size_t>(nx_) : 0,
                      sz = nz_ > 1 ? static_cast<std::size_t>(nx_) * ny_ : 0;
    const Cell* c = &cells_[cell_index(ix, iy, iz)];
    const Cell& c000 = c[0];
    const Cell& c100 = c[sx];
    const Cell& c010 = c[sy];
    const Cell& c110 = c[sx + sy];
    const Cell& c001 = c[sz];
    const Cell& c101 = c[sx + sz];
    const Cell& c011 = c[sy + sz];
    const Cell& c111 = c[sx + sy + sz];
    const double w000 = (1 - tx) * (1 - ty) * (1 - tz), w100 = tx * (1 - ty) * (1 - tz);
    const double w010 = (1 - tx) * ty * (1 - tz), w110 = tx * ty * (1 - tz);
    const double w001 = (1 - tx) * (1 - ty) * tz, w101 = tx * (1 - ty) * tz;
    const double w011 = (1 - tx) * ty * tz, w111 = tx * ty * tz;
#define EMMA_BLEND(m)                                                                              \
  (w000 * c000.m + w100 * c100.m + w010 * c010.m + w110 * c110.m + w001 * c001.m + w101 * c101.m + \
   w011 * c011.m + w111 * c111.m)
    if constexpr (kGradient) {
      const double gx = EMMA_BLEND(gx), gy = EMMA_BLEND(gy), gz = EMMA_BLEND(gz);
      const double norm2 = gx * gx + gy * gy + gz * gz;
      if (norm2 > 1e-24) {
        const double inverse = 1.0 / std::sqrt(norm2);
        gradient = Eigen::Vector3d(gx * inverse, gy * inverse, gz * inverse);
      } else {
        gradient.setZero();
      }
    }
    return EMMA_BLEND(d);
#undef EMMA_BLEND
  }

  // Lower corner index and fraction along one axis, clamped to the centres' span.
  static void corner(double u, int n, int& i, double& t) {
    const double c = std::clamp(u - 0.5, 0.0, static_cast<double>(n > 1 ? n - 1 : 0));
    i = std::min(static_cast<int>(c), n > 1 ? n - 2 : 0);
    t = n > 1 ? c - i : 0.0;
  }

  double outside_distance_;
  double max_distance_;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double resolution_ = 0.0;
  double inverse_resolution_ = 0.0;
  HugeBuffer<Cell> cells_;
};

const PluginDescriptor kPlugins[] = {describe<Esdf>(
    PluginKind::kDistanceField, "esdf",
    "signed distance field of the world: exact linear-time EDT on the dense grid, trilinear queries",
    kParams)};

}  // namespace
}  // namespace emma

EMMA_PLUGIN_LIBRARY("0.1.0", emma::kPlugins)
