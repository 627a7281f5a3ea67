// The exact pass's box distances two cells at a time (esdf.cpp): GCC / Clang vector extensions over SSE2
// doubles. Internal to the esdf plugin.
#pragma once

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Geometry>

#include "emma/sdk/world.hpp"

namespace emma::esdf {

// Two doubles in one SSE register, and a 64-bit integer mask or value per lane.
using Double2 = double __attribute__((vector_size(16)));
using Long2 = std::int64_t __attribute__((vector_size(16)));

inline Double2 sqrt2(Double2 x) noexcept {
#if defined(__SSE2__)
  return _mm_sqrt_pd(x);
#else
  return Double2{std::sqrt(x[0]), std::sqrt(x[1])};
#endif
}
inline Double2 bits_or(Double2 a, Long2 b) noexcept {
  return reinterpret_cast<Double2>(reinterpret_cast<Long2>(a) | b);
}
inline Long2 sign_of(Double2 x) noexcept {
  return reinterpret_cast<Long2>(x) & (Long2{} + std::numeric_limits<std::int64_t>::min());
}
// field_cell.hpp's quantise() (round half away from zero), two lanes at once.
inline Long2 quantise2(Double2 steps) noexcept {
  return __builtin_convertvector(steps + bits_or(Double2{} + 0.5, sign_of(steps)), Long2);  // truncates
}

// A box-like shape (a box, or a plane with an extent: a slab) for two cells of a row at once: the per-cell
// exact evaluation was the build's largest stage. Every operation is the one-cell path's
// (signed_distance_local with detail::box_distance, Eigen's products), in the same order, so the field is the
// same bit for bit (checked cell by cell, distance and gradient before quantisation, on the test worlds, the
// benchmark's map and boxes turned about all three axes). The order is Eigen 3.4's with SSE2 (row_times); a
// build with AVX or FMA contraction may round the two paths differently in the last bit, which the cells'
// 16-bit steps hide but for a value on a rounding boundary.
struct BoxLanes {
  bool valid = false;  // whether the shape is box-like
  bool slab = false;
  double local_R_world[3][3] = {}, local_t_world[3] = {}, half[3] = {}, world_R_local[3][3] = {};
  double slab_shift = 0.0;
  explicit BoxLanes(const WorldShape& s)
      : valid(s.type == WorldShape::Type::kBox || (s.type == WorldShape::Type::kPlane && s.size[0] != 0.0)),
        slab(s.type == WorldShape::Type::kPlane),
        slab_shift(s.size[2] / 2) {
    const Eigen::Isometry3d local_T_world = s.pose.inverse();
    const Eigen::Vector3d h = s.size / 2;
    for (int r = 0; r < 3; ++r) {
      local_t_world[r] = local_T_world.translation()[r];
      half[r] = h[r];
      for (int c = 0; c < 3; ++c) {
        local_R_world[r][c] = local_T_world.linear()(r, c);
        world_R_local[r][c] = s.pose.linear()(r, c);
      }
    }
  }
  // Row r of a 3 x 3 matrix times (a, b, c), summed as Eigen sums Matrix3d * Vector3d with SSE2: rows 0 and 1
  // as one packet, (a + b) + c, and row 2 alone, a + (b + c). (Isometry3d * point sums every row as
  // (a + b) + c: `last_row_apart` false.)
  static Double2 row_times(const double (&m)[3], Double2 a, Double2 b, Double2 c,
                           bool last_row_apart) noexcept {
    return last_row_apart ? m[0] * a + (m[1] * b + m[2] * c) : m[0] * a + m[1] * b + m[2] * c;
  }
  // detail::box_distance at the world points (x[j], y, z), its gradient turned into the world frame.
  void distance(Double2 x, double y, double z, Double2& d, Double2 (&gradient)[3]) const noexcept {
    const Double2 py = Double2{} + y, pz = Double2{} + z;
    Double2 local[3], q[3], outside[3];
    Long2 any_outside = Long2{};
    for (int r = 0; r < 3; ++r) {
      local[r] = row_times(local_R_world[r], x, py, pz, false) + local_t_world[r];
      if (r == 2 && slab) local[r] = local[r] + slab_shift;
      q[r] = reinterpret_cast<Double2>(reinterpret_cast<Long2>(local[r]) &
                                       std::numeric_limits<std::int64_t>::max()) -
             half[r];  // |local| - half
      const Long2 positive = q[r] > 0.0;
      outside[r] = positive ? q[r] : Double2{};
      any_outside |= positive;
    }
    const Double2 norm = sqrt2(outside[0] * outside[0] + outside[1] * outside[1] + outside[2] * outside[2]);
    const Double2 inverse = 1.0 / norm;  // in every lane, but used only where some q > 0 (norm > 0)
    // Inside: along the axis of the largest q (the first of equals, as Eigen's maxCoeff).
    const Long2 along_x = (q[0] >= q[1]) & (q[0] >= q[2]), along_y = ~along_x & (q[1] >= q[2]);
    const Long2 along[3] = {along_x, along_y, ~along_x & ~along_y};
    d = any_outside ? norm : (along_x ? q[0] : (along_y ? q[1] : q[2]));
    Double2 local_gradient[3];
    for (int r = 0; r < 3; ++r) {
      const Double2 inward = local[r] < 0.0 ? Double2{} - 1.0 : Double2{} + 1.0;
      local_gradient[r] =
          any_outside ? bits_or(outside[r] * inverse, sign_of(local[r])) : (along[r] ? inward : Double2{});
    }
    for (int r = 0; r < 3; ++r)
      gradient[r] =
          row_times(world_R_local[r], local_gradient[0], local_gradient[1], local_gradient[2], r == 2);
  }
};

}  // namespace emma::esdf
