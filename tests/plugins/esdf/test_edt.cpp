// The distance transform against brute force on small random grids.
#include <gtest/gtest.h>

#include <random>

#include "edt.hpp"

namespace emma {
namespace {

TEST(Edt, EqualsBruteForceOnRandomGrids) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const int nx = 3 + trial % 7, ny = 4 + trial % 5, nz = 2 + trial % 4;
    std::vector<std::uint8_t> site(static_cast<std::size_t>(nx) * ny * nz);
    std::bernoulli_distribution coin(trial % 2 ? 0.05 : 0.3);
    for (auto& s : site) s = coin(rng);
    std::vector<float> d(site.size());
    edt::squared_distance(site.data(), true, nx, ny, nz, d.data());
    for (int z = 0; z < nz; ++z)
      for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x) {
          double best = edt::kFar;
          for (int c = 0; c < nz; ++c)
            for (int b = 0; b < ny; ++b)
              for (int a = 0; a < nx; ++a) {
                if (site[a + nx * (b + ny * c)])
                  best = std::min<double>(best, (x - a) * (x - a) + (y - b) * (y - b) + (z - c) * (z - c));
              }
          const float got = d[x + nx * (y + ny * z)];
          if (best >= edt::kFar) {
            EXPECT_GE(got, edt::kFar * 0.5f);
          } else {
            EXPECT_EQ(got, static_cast<float>(best))
                << "trial " << trial << " cell " << x << "," << y << "," << z;
          }
        }
  }
}

}  // namespace
}  // namespace emma
