// The esdf plugin against the analytic distance to the scenario's primitives.
#include <gtest/gtest.h>

#include <random>

#include "emma/distance_field.hpp"
#include "emma/kernel/scenario.hpp"

namespace emma {
namespace {

const std::string kSource = EMMA_SOURCE_DIR;

struct Loaded {
  Scenario scenario = load_scenario(kSource + "/tests/data/worlds/primitives.yaml");
  std::unique_ptr<Robot> robot = load_robot(scenario);
  const DistanceField* field = robot->find<DistanceField>("field");
};

// Distance to the nearest shape and the second nearest (the analytic gradient is undefined where they tie).
void analytic(const World& w, const Eigen::Vector3d& p, double& nearest, double& second) {
  nearest = second = 1e9;
  for (const WorldShape& s : w.shapes) {
    const double d = signed_distance(s, p);
    if (d < nearest) {
      second = nearest;
      nearest = d;
    } else if (d < second) {
      second = d;
    }
  }
}

Eigen::Vector3d analytic_gradient(const World& w, const Eigen::Vector3d& p) {
  const auto f = [&](const Eigen::Vector3d& x) {
    double a = 0.0, b = 0.0;
    analytic(w, x, a, b);
    return a;
  };
  constexpr double h = 1e-6;
  Eigen::Vector3d g;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[k] = h;
    g[k] = (f(p + e) - f(p - e)) / (2 * h);
  }
  return g.normalized();
}

TEST(Esdf, WithinOneVoxelOfTheAnalyticDistanceOn10000SeededPoints) {
  Loaded l;
  ASSERT_NE(l.field, nullptr);
  const World& w = *l.scenario.world;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> x(-2.0, 2.0), y(-2.0, 2.0), z(0.0, 2.0);
  double worst = 0.0;
  int gradient_checked = 0, gradient_bad = 0;
  double worst_angle = 0.0;
  for (int k = 0; k < 10000; ++k) {
    const Eigen::Vector3d p(x(rng), y(rng), z(rng));
    double nearest = 0.0, second = 0.0;
    analytic(w, p, nearest, second);
    Eigen::Vector3d gradient;
    const double d = l.field->distance_and_gradient(p, gradient);
    EXPECT_DOUBLE_EQ(d, l.field->distance(p));
    worst = std::max(worst, std::abs(d - nearest));
    // Gradient where the distance exceeds two voxels and the nearest obstacle is unambiguous (away from the
    // medial surface, where the analytic gradient jumps).
    if (nearest > 2 * w.resolution && second - nearest > 2 * w.resolution) {
      ++gradient_checked;
      const double angle =
          std::acos(std::clamp(gradient.dot(analytic_gradient(w, p)), -1.0, 1.0)) * 180.0 / M_PI;
      worst_angle = std::max(worst_angle, angle);
      gradient_bad += angle > 10.0 ? 1 : 0;
    }
  }
  std::printf(
      "[ esdf ] worst distance error %.4f m (voxel %.2f m); gradient within 10 deg at %d of %d points, "
      "worst %.2f deg\n",
      worst, w.resolution, gradient_checked - gradient_bad, gradient_checked, worst_angle);
  EXPECT_LE(worst, w.resolution);
  EXPECT_GT(gradient_checked, 5000);
  // Within 2-4 voxels of a convex edge the true gradient turns by 90 deg; a field sampled every voxel cannot
  // follow it to 10 deg everywhere (measured: 99.6% within 10 deg, worst 14 deg). Asserted: what holds.
  EXPECT_GE(static_cast<double>(gradient_checked - gradient_bad) / gradient_checked, 0.995);
  EXPECT_LE(worst_angle, 20.0);
}

TEST(Esdf, OutsideTheMapAnswersTheConfiguredValueWithNoGradient) {
  Loaded l;
  Eigen::Vector3d gradient(1, 1, 1);
  EXPECT_EQ(l.field->distance_and_gradient({5.0, 0.0, 1.0}, gradient), 0.0);
  EXPECT_EQ(gradient, Eigen::Vector3d::Zero());
  const FieldBounds b = l.field->bounds();
  EXPECT_DOUBLE_EQ(b.resolution, 0.05);
  EXPECT_LE((b.min - Eigen::Vector3d(-2, -2, 0)).norm(), 1e-12);
  EXPECT_LE((b.max - Eigen::Vector3d(2, 2, 2)).norm(), 1e-9);
}

TEST(Esdf, WithoutAWorldEveryQueryIsOutside) {
  const auto robot = Robot::load(kSource + "/robots/raigor_ur5e/manifest.yaml");
  const auto* field = robot->find<DistanceField>("field");
  ASSERT_NE(field, nullptr);
  EXPECT_EQ(field->distance({0.0, 0.0, 0.5}), 0.0);
}

}  // namespace
}  // namespace emma
