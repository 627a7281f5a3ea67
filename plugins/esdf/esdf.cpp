// Plugin esdf (DistanceField): the world's Euclidean signed distance field on a dense grid, built once at
// creation with an exact linear-time transform (edt.hpp), exact analytic distances near primitive obstacles,
// queried by trilinear interpolation of 8-byte cells (field_cell.hpp). README.md beside this file gives the
// method, its choices and the parameters.
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <thread>

#include "box_lanes.hpp"
#include "edt.hpp"
#include "emma/distance_field.hpp"
#include "emma/param_spec.hpp"
#include "emma/plugin_export.hpp"
#include "emma/sdk/huge_pages.hpp"
#include "emma/sdk/log.hpp"
#include "emma/sdk/math/parallel.hpp"
#include "emma/sdk/world.hpp"
#include "field_cell.hpp"

namespace emma {
namespace {

const char* const kUnknownChoices[] = {"occupied", "free", nullptr};

const ParamSpec kParams[] = {
    string_param("unknown_space", "occupied",
                 "how cells an OctoMap has not observed count (occupied is the safe choice for rescue)")
        .choices(kUnknownChoices),
    real_param("outside_distance", "0.0", "m",
               "distance answered outside the map's bounds (0: the map's edge acts as an obstacle surface), "
               "gradient 0")
        .range(-100.0, 100.0),
    real_param("max_distance", "10.0", "m",
               "distances are capped here (also the answer everywhere in a world without obstacles); cells "
               "store them in steps of max_distance / 32767 (0.3 mm at 10 m)")
        .range(0.01, 1000.0),
    real_param("exact_band", "100.0", "m",
               "cells this close to a primitive obstacle hold its exact analytic distance and gradient (0: "
               "voxel only, where an obstacle thinner than a cell can vanish)")
        .range(0.0, 1e6),
};

// The build's mask of cells: solid (occupied), free, or free and touching a primitive (kTouchingCell).
enum : std::uint8_t { kFree = 0, kSolid = 1, kTouched = 2 };

using esdf::Axis;
using esdf::BoxLanes;
using esdf::Cell;
using esdf::Double2;
using esdf::Float4;
using esdf::Long2;
using esdf::quantise;
using esdf::quantise2;

class Esdf final : public DistanceField {
 public:
  explicit Esdf(const PluginContext& c)
      : outside_distance_(c.parameters().get_double("outside_distance")),
        max_distance_(c.parameters().get_double("max_distance")),
        distance_step_(max_distance_ / 32767.0) {
    const World* world = c.world();
    if (world == nullptr) {  // no scenario (e.g. `emma info`): an empty map
      logger().debug("esdf '{}': no world; every query answers outside_distance", c.instance_name());
      return;
    }
    const auto start = std::chrono::steady_clock::now();
    const double band = c.parameters().get_double("exact_band");
    HugeVector<std::uint16_t> shape_of_cell;  // empty: voxel only
    OccupancyGrid grid = rasterize(*world, band > 0.0 && !world->shapes.empty() ? &shape_of_cell : nullptr);
    nx_ = grid.nx;
    ny_ = grid.ny;
    nz_ = grid.nz;
    origin_ = grid.origin;
    resolution_ = grid.resolution;
    inverse_resolution_ = 1.0 / resolution_;
    step_y_ = ny_ > 1 ? static_cast<std::size_t>(nx_) : 0;
    axis_[0] = esdf::make_axis(nx_);
    axis_[1] = esdf::make_axis(ny_);
    axis_[2] = esdf::make_axis(nz_);
    step_z_ = nz_ > 1 ? static_cast<std::size_t>(nx_) * ny_ : 0;
    const bool unknown_occupied = c.parameters().get_string("unknown_space") == "occupied";
    for (std::size_t i = 0; i < grid.cells.size(); ++i) {  // in place: the mask of kFree, kSolid, kTouched
      const std::uint8_t cell = grid.cells[i];
      if (cell == OccupancyGrid::kOccupied || (unknown_occupied && cell == OccupancyGrid::kUnknown)) {
        grid.cells[i] = kSolid;
      } else {
        grid.cells[i] = !shape_of_cell.empty() && shape_of_cell[i] != kNoShape ? kTouched : kFree;
      }
    }
    stage_ms_[0] = since(start);
    build(*world, grid, shape_of_cell, band);
    logger().info(
        "esdf '{}': {} x {} x {} cells at {} m in {:.3f} s (rasterise {:.0f} ms, transforms {:.0f} ms, exact "
        "distances {:.0f} ms, gradients {:.0f} ms)",
        c.instance_name(), nx_, ny_, nz_, resolution_, since(start) / 1e3, stage_ms_[0], stage_ms_[1],
        stage_ms_[2], stage_ms_[3]);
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

  // The cells from the grid (its cells turned into the kFree / kSolid / kTouched mask) and, if not empty,
  // the rasteriser's shape labels: the two one-sided transforms, then each cell's distance (exact near its
  // primitive, see the top) and gradient. The mask's bytes are reused to mark the cells that got a
  // primitive's exact gradient.
  void build(const World& world, OccupancyGrid& grid, HugeVector<std::uint16_t>& shape_of_cell, double band) {
    HugeVector<std::uint8_t>& solid = grid.cells;
    const std::size_t n = static_cast<std::size_t>(nx_) * ny_ * nz_;
    const bool labelled = !shape_of_cell.empty();
    std::uint16_t* label = labelled ? shape_of_cell.data() : nullptr;
    const double res = resolution_, cap = max_distance_;
    auto stage_start = std::chrono::steady_clock::now();
    const auto end_stage = [&](int stage) {
      stage_ms_[stage] = since(stage_start);
      stage_start = std::chrono::steady_clock::now();
    };
    // Fresh memory costs a page clear per 2 MB (a fifth of the build), so one scratch serves both transforms:
    // the inside one's distances go into the cells before the outside one overwrites it.
    HugeBuffer<float> squared(n);
    cells_ = HugeBuffer<Cell>(n + 1);  // + 1: the pair load at the last cell of a one-cell-wide map
    cells_[n] = Cell{};
    edt::squared_distance(solid.data(), kSolid, nx_, ny_, nz_, squared.data());  // sites: free cells
    parallel_chunks(nz_, 1, [&](int z0, int z1) {
      for (std::size_t i = slab_begin(z0); i < slab_begin(z1); ++i)
        cells_[i].d = solid[i] == kSolid ? to_steps(-(std::sqrt(squared[i]) - 0.5) * res) : 0;
    });
    // Sites: solid cells and the free ones touching a primitive (a primitive thinner than a cell has only
    // those). The labels are transformed in place.
    edt::squared_distance(solid.data(), kFree, nx_, ny_, nz_, squared.data(), label, label);
    end_stage(1);
    std::vector<Eigen::Isometry3d> shape_T_world;
    std::vector<BoxLanes> box_of_shape;  // valid for the box-like shapes
    for (const WorldShape& shape : world.shapes) {
      shape_T_world.push_back(shape.pose.inverse());
      box_of_shape.emplace_back(shape);
    }
    // The voxel field is within ~0.9 cell of the true distance; an analytic value more than this above it
    // belongs to a primitive that is not the nearest obstacle.
    const double tolerance = 1.5 * resolution_;
    const auto is_primitive = [](std::uint16_t l) { return l != kNoShape && l != kSeveralShapes; };
    parallel_chunks(nz_, 1, [&](int z0, int z1) {
      // Locals, not the closure's references: the mask's byte stores may alias anything, and made the
      // compiler reload every captured reference once per cell.
      Cell* const cells = cells_.data();
      std::uint8_t* const mask = solid.data();
      const float* const squared_of = squared.data();
      const std::uint16_t* const labels = label;
      const BoxLanes* const boxes = box_of_shape.data();
      const bool has_labels = labelled;
      const int nx = nx_, ny = ny_, nz = nz_;
      const std::size_t sy = static_cast<std::size_t>(nx), sz = sy * ny;
      const double step = distance_step_, limit = max_distance_, tol = tolerance, exact_within = band,
                   resolution = res, top = cap;
      const auto steps = [limit](double d) { return to_steps(d, limit); };
      const double origin_x = grid.origin.x();
      // A cell takes the exact value where it agrees with the voxel field (see tolerance).
      const auto take_exact = [&](std::size_t i, double voxel, double exact,
                                  const Eigen::Vector3d& gradient) {
        if (exact > voxel + tol) return;
        cells[i].d = steps(exact);
        set_direction(cells[i], gradient);
        mask[i] = 1;
      };
      // A row's cells whose one candidate is box-like go two at a time once the row is classified: 94 % of
      // the cells of the benchmark's map of boxes on a floor slab.
      std::vector<int> batch_x(nx);
      std::vector<double> batch_voxel(nx);
      for (int iz = z0; iz < z1; ++iz)
        for (int iy = 0; iy < ny; ++iy) {
          const std::size_t row = cell_index(0, iy, iz);
          int batched = 0;
          for (int ix = 0; ix < nx; ++ix) {
            const std::size_t i = row + ix;
            Cell& cell = cells[i];
            const bool inside = mask[i] == kSolid;
            mask[i] = 0;  // from here on: 1 where the cell holds an exact gradient
            const double voxel =
                inside ? cell.d * step : std::clamp((std::sqrt(squared_of[i]) - 0.5) * resolution, 0.0, top);
            cell.d = steps(voxel);
            // A solid cell's label is its own shape's; a free one's, its nearest solid cell's. Next to a cell
            // of another label (the medial surface between two obstacles) either may be the nearer: the cell
            // takes the smaller of their exact distances, and that one's gradient.
            if (!has_labels || !is_primitive(labels[i]) || std::abs(voxel) > exact_within) continue;
            std::uint16_t candidate[7] = {labels[i]};
            int candidates = 1;
            const auto consider = [&](bool exists, std::size_t j) {
              if (!exists || !is_primitive(labels[j])) return;
              for (int m = 0; m < candidates; ++m)
                if (candidate[m] == labels[j]) return;
              candidate[candidates++] = labels[j];
            };
            consider(ix > 0, i - 1);
            consider(ix + 1 < nx, i + 1);
            consider(iy > 0, i - sy);
            consider(iy + 1 < ny, i + sy);
            consider(iz > 0, i - sz);
            consider(iz + 1 < nz, i + sz);
            if (candidates == 1 && boxes[labels[i] - 1u].valid) {
              batch_x[batched] = ix;
              batch_voxel[batched++] = voxel;
              continue;
            }
            const Eigen::Vector3d p = grid.centre(ix, iy, iz);
            double exact = HUGE_VAL;
            Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
            for (int m = 0; m < candidates; ++m) {
              const std::size_t k = candidate[m] - 1u;
              Eigen::Vector3d g;
              const double d = signed_distance_local(world.shapes[k], shape_T_world[k] * p, g);
              if (d >= exact) continue;
              exact = d;
              gradient = world.shapes[k].pose.linear() * g;
            }
            take_exact(i, voxel, exact, gradient);
          }
          // Two consecutive batched cells of one shape at a time (or one).
          const Eigen::Vector3d centre = grid.centre(0, iy, iz);
          for (int b = 0; b < batched;) {
            const std::uint16_t shape = labels[row + batch_x[b]];
            const int lanes = b + 1 < batched && labels[row + batch_x[b + 1]] == shape ? 2 : 1;
            const Double2 x{origin_x + resolution * (batch_x[b] + 0.5),
                            origin_x + resolution * (batch_x[b + lanes - 1] + 0.5)};
            Double2 d, g[3];
            boxes[shape - 1u].distance(x, centre.y(), centre.z(), d, g);
            // take_exact, with to_steps and set_direction two lanes at once.
            const Long2 d_steps =
                            quantise2((d < -limit ? Double2{} - limit : (d > limit ? Double2{} + limit : d)) *
                                      (32767.0 / limit)),
                        gx = quantise2(32767.0 * g[0]), gy = quantise2(32767.0 * g[1]),
                        gz = quantise2(32767.0 * g[2]);
            for (int j = 0; j < lanes; ++j) {
              if (d[j] > batch_voxel[b + j] + tol) continue;
              const std::size_t i = row + batch_x[b + j];
              cells[i] = Cell{static_cast<std::int16_t>(d_steps[j]), static_cast<std::int16_t>(gx[j]),
                              static_cast<std::int16_t>(gy[j]), static_cast<std::int16_t>(gz[j])};
              mask[i] = 1;
            }
            b += lanes;
          }
        }
    });
    end_stage(2);
    finish_cells(solid.data(), squared);
    end_stage(3);
  }

  std::int16_t to_steps(double distance) const { return to_steps(distance, max_distance_); }
  static std::int16_t to_steps(double distance, double max_distance) {
    return quantise(std::clamp(distance, -max_distance, max_distance) * (32767.0 / max_distance));
  }

  static double since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }

  static void set_direction(Cell& cell, const Eigen::Vector3d& unit) {
    cell.gx = quantise(32767.0 * unit.x());
    cell.gy = quantise(32767.0 * unit.y());
    cell.gz = quantise(32767.0 * unit.z());
  }

  // Two things that need a cell's neighbours, so they follow the per-cell pass:
  // - the gradient where no primitive gave an exact one: central differences of the stored distances
  //   (one-sided on the map's faces);
  // - conservative interpolation. Outside a convex obstacle the distance is convex, so the trilinear blend
  //   of exact samples reads over it between them, by up to h^2/8 * (f_xx + f_yy + f_zz) at a cell's centre
  //   (3 mm at 0.2 m from an edge, 12 mm at 5 cm here). Each free cell is lowered by that bound, taken from
  //   its own second differences along the axes (the convex ones only), so the field does not read more
  //   clearance than there is.
  // `scratch` (a float per cell, free by now) holds the lowered distances until every cell has been read.
  void finish_cells(const std::uint8_t* exact, HugeBuffer<float>& scratch) {
    const std::size_t sy = static_cast<std::size_t>(nx_), sz = static_cast<std::size_t>(nx_) * ny_;
    parallel_chunks(nz_, 1, [&](int z0, int z1) {
      for (int iz = z0; iz < z1; ++iz)
        for (int iy = 0; iy < ny_; ++iy)
          for (int ix = 0; ix < nx_; ++ix) {
            const std::size_t i = cell_index(ix, iy, iz);
            const int d = cells_[i].d;
            float g[3];
            int convexity = 0;  // sum of the positive second differences, in steps
            const int index[3] = {ix, iy, iz}, count[3] = {nx_, ny_, nz_};
            const std::size_t stride[3] = {1, sy, sz};
            for (int k = 0; k < 3; ++k) {
              const bool has_lo = index[k] > 0, has_hi = index[k] + 1 < count[k];
              const int lo = has_lo ? cells_[i - stride[k]].d : d, hi = has_hi ? cells_[i + stride[k]].d : d;
              g[k] = has_lo && has_hi ? 0.5f * static_cast<float>(hi - lo) : static_cast<float>(hi - lo);
              if (has_lo && has_hi) convexity += std::max(0, lo + hi - 2 * d);
            }
            scratch[i] = static_cast<float>(d > 0 ? std::max(0, d - (convexity + 7) / 8) : d);
            if (exact[i]) continue;
            const float norm = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
            const double inverse = norm > 1e-12f ? 1.0 / norm : 0.0;
            set_direction(cells_[i], Eigen::Vector3d(g[0] * inverse, g[1] * inverse, g[2] * inverse));
          }
    });
    parallel_chunks(nz_, 1, [&](int z0, int z1) {
      for (std::size_t i = slab_begin(z0); i < slab_begin(z1); ++i)
        cells_[i].d = static_cast<std::int16_t>(scratch[i]);
    });
  }

  // Trilinear interpolation between cell centres; near the map's faces the outer half cell repeats the edge.
  // The planner's innermost call: the four channels (distance, gradient) of a cell are blended at once, as
  // seven lerps of four floats.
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
    float tx, ty, tz;
    esdf::corner(ux, axis_[0], ix, tx);
    esdf::corner(uy, axis_[1], iy, ty);
    esdf::corner(uz, axis_[2], iz, tz);
    // x neighbours are adjacent in memory: a one-cell-wide map is padded (see build) so the pair load works.
    const Cell* c = &cells_[cell_index(ix, iy, iz)];
    const std::size_t sy = step_y_, sz = step_z_;
    Float4 c000, c100, c010, c110, c001, c101, c011, c111;
    esdf::load_pair(c, c000, c100);
    esdf::load_pair(c + sy, c010, c110);
    esdf::load_pair(c + sz, c001, c101);
    esdf::load_pair(c + sy + sz, c011, c111);
    if (nx_ == 1) c100 = c000, c110 = c010, c101 = c001, c111 = c011;
    const auto lerp = [](Float4 a, Float4 b, float t) { return a + (b - a) * t; };
    const Float4 v = lerp(lerp(lerp(c000, c100, tx), lerp(c010, c110, tx), ty),
                          lerp(lerp(c001, c101, tx), lerp(c011, c111, tx), ty), tz);
    if constexpr (kGradient) {
      const float norm2 = v[1] * v[1] + v[2] * v[2] + v[3] * v[3];
      if (norm2 > 1e-6f) {  // in steps of 1/32767
        const float inverse = esdf::inverse_sqrt(norm2);
        gradient = Eigen::Vector3d(v[1] * inverse, v[2] * inverse, v[3] * inverse);
      } else {
        gradient.setZero();
      }
    }
    return v[0] * distance_step_;
  }

  double outside_distance_;
  double max_distance_;
  double distance_step_;  // m per step of Cell::d
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::size_t step_y_ = 0, step_z_ = 0;  // to the next corner along y and z (0 if one cell)
  Axis axis_[3];
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double resolution_ = 0.0;
  double inverse_resolution_ = 0.0;
  HugeBuffer<Cell> cells_;
  double stage_ms_[4] = {};  // the build's stages, for the log
};

const PluginDescriptor kPlugins[] = {describe<Esdf>(
    "esdf", "signed distance field of the world: exact linear-time EDT on the dense grid, trilinear queries",
    kParams)};

}  // namespace
}  // namespace emma

EMMA_PLUGIN_LIBRARY("0.1.0", emma::kPlugins)
