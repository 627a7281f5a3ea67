// Plugin esdf (DistanceField): the world's Euclidean signed distance field on a dense grid, built once at
// creation with an exact linear-time transform (edt.hpp), queried by trilinear interpolation.
//
// Values live at cell centres: a free cell holds (sqrt(D_out) - 1/2) * resolution, an occupied one
// -(sqrt(D_in) - 1/2) * resolution, where D_out / D_in are the squared centre distances (in cells) to the
// nearest occupied / free cell; so the field crosses zero on the faces between free and occupied cells.
// Near a primitive obstacle (within `exact_band`), where that primitive is the nearest obstacle, the cell
// holds its exact analytic distance instead: the voxel staircase of a tilted or curved surface otherwise
// bends the gradient by up to ~27 deg a few voxels out. Terrain and OctoMap occupancy have no analytic
// surface and stay voxel-exact. Each cell also stores the field's gradient (central differences over the
// neighbours, which averages the staircase ripple), interpolated like the distance.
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
    {"exact_band", ParamType::kDouble, "0.5", 0.0, 10.0, 0, nullptr, "m",
     "around primitive obstacles, cells this close hold the exact analytic distance and gradient (0: voxel only)"},
};

// One cell, 8 bytes: distance (m) and the gradient's direction in 1/127 steps (0.45 deg), together so a query
// reads one line per corner pair and the 9.6 M-cell map takes 77 MB.
struct Cell {
  float d;
  std::int8_t gx, gy, gz, unused;
};
static_assert(sizeof(Cell) == 8, "one cell is 8 bytes");

// Runs body(z_begin, z_end) over [0, nz) on two threads: the grid passes are independent per z slab.
template <class Body>
void for_z_slabs(int nz, const Body& body) {
  std::thread upper([&] { body(nz / 2, nz); });
  body(0, nz / 2);
  upper.join();
}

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
    OccupancyGrid grid = rasterize(*world);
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
    HugeBuffer<float> voxel = voxel_field(grid.cells.data());
    cells_ = HugeBuffer<Cell>(voxel.size());
    for_z_slabs(nz_, [&](int z0, int z1) {
      for (std::size_t i = slab_begin(z0); i < slab_begin(z1); ++i) cells_[i].d = voxel[i];
    });
    std::vector<std::uint8_t> exact;
    refine_near_primitives(*world, c.parameters().get_double("exact_band"), voxel, exact);
    store_gradient(exact);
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

  // The voxel field (m) at cell centres from the solid mask: two one-sided transforms, one thread each (the
  // result does not depend on timing).
  HugeBuffer<float> voxel_field(const std::uint8_t* solid) const {
    const std::size_t n = static_cast<std::size_t>(nx_) * ny_ * nz_;
    HugeBuffer<float> to_solid(n), to_free(n);
    std::thread inside([&] { edt::squared_distance(solid, false, nx_, ny_, nz_, to_free.data()); });
    edt::squared_distance(solid, true, nx_, ny_, nz_, to_solid.data());
    inside.join();
    const float res = static_cast<float>(resolution_), cap = static_cast<float>(max_distance_);
    for_z_slabs(nz_, [&](int z0, int z1) {
      for (std::size_t i = slab_begin(z0); i < slab_begin(z1); ++i) {
        const float d =
            solid[i] ? -(std::sqrt(to_free[i]) - 0.5f) * res : (std::sqrt(to_solid[i]) - 0.5f) * res;
        to_solid[i] = std::max(-cap, std::min(cap, d));
      }
    });
    return to_solid;
  }

  // Exact distances near primitives, where the primitive is (to within the voxel field's error of about one
  // cell) the nearest obstacle; elsewhere something else (terrain, another obstacle) is nearer: keep the
  // field.
  // Marks the cells it sets in `refined` (their gradient is then the primitive's exact one).
  void refine_near_primitives(const World& world, double band, const HugeBuffer<float>& voxel,
                              std::vector<std::uint8_t>& refined) {
    if (band <= 0.0 || world.shapes.empty()) return;
    const float tolerance = static_cast<float>(1.5 * resolution_);
    const float skip_above =
        static_cast<float>(band) + tolerance;  // the voxel field is within a cell of exact
    refined.assign(cells_.size(), 0);          // bytes, not bits: two threads write it
    for (const WorldShape& shape : world.shapes) {
      Eigen::Vector3d lo = origin_, hi = origin_ + resolution_ * Eigen::Vector3d(nx_, ny_, nz_);
      Eigen::Vector3d shape_lo, shape_hi;
      if (shape_box(shape, band, shape_lo, shape_hi)) {
        lo = lo.cwiseMax(shape_lo);
        hi = hi.cwiseMin(shape_hi);
      }
      int a[3], b[3];
      const int n[3] = {nx_, ny_, nz_};
      for (int k = 0; k < 3; ++k) {
        a[k] = std::max(0, static_cast<int>(std::floor((lo[k] - origin_[k]) / resolution_)));
        b[k] = std::min(n[k] - 1, static_cast<int>(std::ceil((hi[k] - origin_[k]) / resolution_)));
      }
      const Eigen::Isometry3d shape_T_world = shape.pose.inverse();
      for_z_slabs(b[2] - a[2] + 1, [&](int z0, int z1) {
        for (int iz = a[2] + z0; iz < a[2] + z1; ++iz)
          for (int iy = a[1]; iy <= b[1]; ++iy)
            for (int ix = a[0]; ix <= b[0]; ++ix) {
              const std::size_t i = cell_index(ix, iy, iz);
              if (voxel[i] > skip_above) continue;
              const Eigen::Vector3d p = origin_ + resolution_ * Eigen::Vector3d(ix + 0.5, iy + 0.5, iz + 0.5);
              const float d = static_cast<float>(signed_distance_local(shape, shape_T_world * p));
              if (d > band || d > voxel[i] + tolerance) continue;
              if (refined[i] && cells_[i].d <= d) continue;  // another primitive is nearer
              cells_[i].d = d;
              set_direction(cells_[i],
                            shape.pose.linear() * signed_distance_gradient_local(shape, shape_T_world * p));
              refined[i] = 1;
            }
      });
    }
  }

  static void set_direction(Cell& cell, const Eigen::Vector3d& unit) {
    cell.gx = static_cast<std::int8_t>(std::lround(127.0 * unit.x()));
    cell.gy = static_cast<std::int8_t>(std::lround(127.0 * unit.y()));
    cell.gz = static_cast<std::int8_t>(std::lround(127.0 * unit.z()));
    cell.unused = 0;
  }

  // Central-difference gradient of the stored distances (one-sided on the map's faces), except where
  // `exact` marks a cell whose exact gradient is already set.
  void store_gradient(const std::vector<std::uint8_t>& exact) {
    const std::size_t sy = static_cast<std::size_t>(nx_), sz = static_cast<std::size_t>(nx_) * ny_;
    for_z_slabs(nz_, [&](int z0, int z1) {
      for (int iz = z0; iz < z1; ++iz)
        for (int iy = 0; iy < ny_; ++iy)
          for (int ix = 0; ix < nx_; ++ix) {
            const std::size_t i = cell_index(ix, iy, iz);
            if (!exact.empty() && exact[i]) continue;
            const auto difference = [&](int index, int count, std::size_t stride) {
              const std::size_t lo = index > 0 ? i - stride : i, hi = index + 1 < count ? i + stride : i;
              return hi == lo ? 0.0f : (cells_[hi].d - cells_[lo].d) / static_cast<float>((hi - lo) / stride);
            };
            const Eigen::Vector3d g(difference(ix, nx_, 1), difference(iy, ny_, sy), difference(iz, nz_, sz));
            const double norm = g.norm();
            set_direction(cells_[i], norm > 1e-12 ? Eigen::Vector3d(g / norm) : Eigen::Vector3d::Zero());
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
