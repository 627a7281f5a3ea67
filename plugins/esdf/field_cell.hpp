// The field's storage and its query's arithmetic: one 8-byte cell (distance and gradient direction as int16
// steps), the SSE2 load of two neighbouring cells as floats, and the lower corner and fraction of a point
// along one axis for the trilinear blend.
#pragma once

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace emma::esdf {

// One cell, 8 bytes: the distance in steps of max_distance / 32767 and the gradient's direction in 1/32767
// steps, together so a query reads one cache line per corner pair, converts a cell to four floats in three
// SSE2 instructions, and the 9.6 M-cell map takes 77 MB.
struct Cell {
  std::int16_t d, gx, gy, gz;
};
static_assert(sizeof(Cell) == 8, "one cell is 8 bytes");

// Four floats in one SSE register (GCC / Clang vector extensions).
using Float4 = float __attribute__((vector_size(16)));

// Cells c[0] and c[1] (neighbours along x) as four floats each: one 16-byte load and five SSE2 instructions.
inline void load_pair(const Cell* c, Float4& first, Float4& second) noexcept {
#if defined(__SSE2__)
  const __m128i both = _mm_loadu_si128(reinterpret_cast<const __m128i*>(c));
  first = _mm_cvtepi32_ps(_mm_srai_epi32(_mm_unpacklo_epi16(both, both), 16));
  second = _mm_cvtepi32_ps(_mm_srai_epi32(_mm_unpackhi_epi16(both, both), 16));
#else
  first = Float4{float(c[0].d), float(c[0].gx), float(c[0].gy), float(c[0].gz)};
  second = Float4{float(c[1].d), float(c[1].gx), float(c[1].gy), float(c[1].gz)};
#endif
}

// 1 / sqrt(x) for x > 0 to ~1e-7: the estimate instruction and one Newton step, a third of sqrt + divide.
inline float inverse_sqrt(float x) noexcept {
#if defined(__SSE2__)
  const float y = _mm_cvtss_f32(_mm_rsqrt_ss(_mm_set_ss(x)));
  return y * (1.5f - 0.5f * x * y * y);
#else
  return 1.0f / std::sqrt(x);
#endif
}

// Rounds to the nearest int16 step (by hand: std::lround is a libm call).
inline std::int16_t quantise(double steps) {
  return static_cast<std::int16_t>(static_cast<int>(steps + std::copysign(0.5, steps)));  // no branch
}

// Per axis, the span of the cell centres (u - 0.5 in [0, last]) and the highest lower corner index.
struct Axis {
  double last = 0.0;
  int top = 0;
};
inline Axis make_axis(int n) {
  return {static_cast<double>(std::max(n - 1, 0)), std::max(n - 2, 0)};
}

// Lower corner index and fraction along one axis (u in [0, n]), clamped to the centres' span.
inline void corner(double u, const Axis& a, int& i, float& t) {
  const double c = std::clamp(u - 0.5, 0.0, a.last);
  i = std::min(static_cast<int>(c), a.top);
  t = static_cast<float>(c - i);  // 0 on a one-cell axis (c = 0)
}

}  // namespace emma::esdf
