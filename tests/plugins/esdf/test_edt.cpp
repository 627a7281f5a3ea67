// The distance transform against brute force on small random grids.
#include <gtest/gtest.h>

#include <random>

#include "edt.hpp"

namespace emma {
namespace {

struct Grid {
  int nx, ny, nz;
  double site_probability;
};

// Every cell's squared distance to the nearest site and, with labels, that some nearest site has the label
// the transform reports. Both polarities (sites solid or free), so the run splitting at zero samples is
// covered both ways.
void expect_brute_force(const Grid& g, int seed, bool sites_solid) {
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution coin(g.site_probability);
  std::uniform_int_distribution<int> label_of(1, 5);
  const std::size_t n = static_cast<std::size_t>(g.nx) * g.ny * g.nz;
  std::vector<std::uint8_t> solid(n);
  std::vector<std::uint16_t> label(n), nearest(n);
  struct Site {
    int x, y, z;
    std::uint16_t label;
  };
  std::vector<Site> sites;
  for (int z = 0; z < g.nz; ++z)
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x) {
        const std::size_t i = x + static_cast<std::size_t>(g.nx) * (y + static_cast<std::size_t>(g.ny) * z);
        const bool site = coin(rng);
        solid[i] = site == sites_solid;
        label[i] = static_cast<std::uint16_t>(label_of(rng));
        if (site) sites.push_back({x, y, z, label[i]});
      }
  std::vector<float> d(n);
  edt::squared_distance(solid.data(), sites_solid ? 0 : 1, g.nx, g.ny, g.nz, d.data(), label.data(),
                        nearest.data());
  for (int z = 0; z < g.nz; ++z)
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x) {
        const std::size_t i = x + static_cast<std::size_t>(g.nx) * (y + static_cast<std::size_t>(g.ny) * z);
        double best = edt::kFar, best_with_label = edt::kFar;
        for (const Site& s : sites) {
          const double d2 = (x - s.x) * (x - s.x) + (y - s.y) * (y - s.y) + (z - s.z) * (z - s.z);
          best = std::min(best, d2);
          if (s.label == nearest[i]) best_with_label = std::min(best_with_label, d2);
        }
        if (best >= edt::kFar) {
          ASSERT_GE(d[i], edt::kFar * 0.5f);
        } else {
          ASSERT_EQ(d[i], static_cast<float>(best))
              << "seed " << seed << " cell " << x << "," << y << "," << z;
          ASSERT_EQ(best_with_label, best) << "label of cell " << x << "," << y << "," << z;
        }
      }
}

TEST(Edt, EqualsBruteForceOnRandomGrids) {
  for (int trial = 0; trial < 20; ++trial) {
    const Grid g{3 + trial % 7, 4 + trial % 5, 2 + trial % 4, trial % 2 ? 0.05 : 0.3};
    expect_brute_force(g, trial, true);
    expect_brute_force(g, trial, false);
  }
}

// Long lines make the strided passes copy several blocks of rows, with a partial block at the end.
TEST(Edt, EqualsBruteForceAcrossBlocksOfRows) {
  expect_brute_force({37, 1030, 3, 0.002}, 1, true);
  expect_brute_force({37, 3, 1030, 0.002}, 2, true);
  expect_brute_force({37, 3, 1030, 0.002}, 3, false);
}

}  // namespace
}  // namespace emma
