// Exact Euclidean distance transforms over a dense 3-D grid, linear in the number of cells: the separable
// lower-envelope-of-parabolas method of Felzenszwalb and Huttenlocher ("Distance Transforms of Sampled
// Functions", Theory of Computing 2012), written here from the paper.
#pragma once

#include <cstdint>
#include <vector>

namespace emma::edt {

// Squared distance (in cells) from every cell to the nearest site, a cell where mask[i] != non_site, index
// ix + nx * (iy + ny * iz), into out[nx * ny * nz]. Cells with no site anywhere get kFar.
// With `site_label` and `nearest_label` (both nx * ny * nz), also writes each cell's nearest site's label
// (a feature transform of the labels; ties go to either site). The two may be the same array.
inline constexpr float kFar = 1e18f;
void squared_distance(const std::uint8_t* mask, std::uint8_t non_site, int nx, int ny, int nz, float* out,
                      const std::uint16_t* site_label = nullptr, std::uint16_t* nearest_label = nullptr);

}  // namespace emma::edt
