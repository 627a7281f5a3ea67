#include "edt.hpp"

#include <algorithm>
#include <cmath>

namespace emma::edt {
namespace {

constexpr int kBlock = 16;  // columns processed together in the strided passes: one 64-byte line of floats

// 1-D transform of f (n samples) into d: d[q] = min_p (q - p)^2 + f[p]. v, z: scratch of n and n + 1.
void transform_1d(const float* f, float* d, int n, int* v, float* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -kFar;
  z[1] = kFar;
  for (int q = 1; q < n; ++q) {
    const float fq = f[q] + static_cast<float>(q) * q;
    float s = 0.0f;
    while (true) {
      const int p = v[k];
      s = (fq - (f[p] + static_cast<float>(p) * p)) / (2.0f * (q - p));
      if (s > z[k] || k == 0) break;
      --k;
    }
    if (s <= z[k]) {  // k == 0 and the new parabola is lower everywhere
      v[0] = q;
      z[0] = -kFar;
      z[1] = kFar;
      continue;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kFar;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const float dq = static_cast<float>(q - v[k]);
    d[q] = std::min(kFar, dq * dq + f[v[k]]);
  }
}

// Transforms every line along an axis of `n` samples spaced `stride` apart. Lines start at
// base + a * step_a + b * step_b; lines whose base differs by 1 (consecutive x) are gathered kBlock at a
// time so each cache line read is used whole.
void transform_axis(float* data, int n, std::size_t stride, int count_x, int count_b, std::size_t step_b) {
  std::vector<float> column(static_cast<std::size_t>(n) * kBlock), f(n), d(n), z(n + 1);
  std::vector<int> v(n);
  for (int b = 0; b < count_b; ++b) {
    for (int x0 = 0; x0 < count_x; x0 += kBlock) {
      const int width = std::min(kBlock, count_x - x0);
      const std::size_t base = static_cast<std::size_t>(b) * step_b + x0;
      for (int i = 0; i < n; ++i) {
        const float* src = &data[base + i * stride];
        for (int w = 0; w < width; ++w) column[static_cast<std::size_t>(w) * n + i] = src[w];
      }
      for (int w = 0; w < width; ++w) {
        transform_1d(&column[static_cast<std::size_t>(w) * n], d.data(), n, v.data(), z.data());
        std::copy(d.begin(), d.end(), column.begin() + static_cast<std::ptrdiff_t>(w) * n);
      }
      for (int i = 0; i < n; ++i) {
        float* dst = &data[base + i * stride];
        for (int w = 0; w < width; ++w) dst[w] = column[static_cast<std::size_t>(w) * n + i];
      }
    }
  }
}

}  // namespace

void squared_distance(const std::uint8_t* solid, bool sites_solid, int nx, int ny, int nz, float* out) {
  // Along x (contiguous): exact squared distance to the nearest site on the row, two sweeps.
  for (std::size_t row = 0; row < static_cast<std::size_t>(ny) * nz; ++row) {
    const std::uint8_t* s = &solid[row * nx];
    float* o = &out[row * nx];
    float last = -kFar;
    for (int i = 0; i < nx; ++i) {
      if ((s[i] != 0) == sites_solid) last = static_cast<float>(i);
      o[i] = last <= -kFar ? kFar : (i - last) * (i - last);
    }
    last = kFar;
    for (int i = nx - 1; i >= 0; --i) {
      if ((s[i] != 0) == sites_solid) last = static_cast<float>(i);
      if (last < kFar) o[i] = std::min(o[i], (last - i) * (last - i));
    }
  }
  // Along y within each z slice, then along z: the lower envelope of parabolas.
  transform_axis(out, ny, static_cast<std::size_t>(nx), nx, nz, static_cast<std::size_t>(nx) * ny);
  transform_axis(out, nz, static_cast<std::size_t>(nx) * ny, nx, ny, static_cast<std::size_t>(nx));
}

}  // namespace emma::edt
