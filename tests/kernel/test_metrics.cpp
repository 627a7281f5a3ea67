// kappa_max on the EE path's geometry (docs/metrics.md): a circle gives 1/r, mm noise on a line and a stop
// with jitter stay under the bound the noise allows, through the function and through compute_metrics.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "emma/kernel/metrics.hpp"

namespace emma {
namespace {

constexpr double kRate = 1000.0;    // Hz, the control log's rate
constexpr double kSpacing = 0.005;  // m, ExecutionSettings' default

RunResult run_through(const std::vector<Eigen::Vector3d>& points) {
  RunResult run;
  for (std::size_t i = 0; i < points.size(); ++i) {
    RunSample s;
    s.t = static_cast<double>(i) / kRate;
    s.ee.translation() = points[i];
    s.ee_reference = s.ee;
    run.samples.push_back(s);
  }
  return run;
}

std::vector<Eigen::Vector3d> circle(double radius, double speed, double turns) {
  std::vector<Eigen::Vector3d> p;
  const double step = speed / kRate / radius;  // rad per sample
  for (double a = 0.0; a < 2.0 * M_PI * turns; a += step)
    p.emplace_back(radius * std::cos(a), radius * std::sin(a), 0.9);
  return p;
}

// The largest turning a path within `noise` (m) of a straight line can show at chords of `spacing`: each
// chord leaves the line by at most asin(2 noise / spacing).
double noise_bound(double noise, double spacing) {
  return 2.0 * std::asin(2.0 * noise / spacing) / spacing;
}

TEST(Curvature, ACircleGivesOneOverItsRadius) {
  for (const double r : {0.02, 0.05, 0.2, 1.0}) {
    const std::vector<Eigen::Vector3d> p = circle(r, 0.3, 1.5);
    // Chords of s on a circle turn by 2 asin(s / 2r): 1/r (1 + s^2 / 24 r^2), 0.26 % above 1/r at r = 0.02.
    EXPECT_NEAR(chord_curvature_max(p, kSpacing), 2.0 * std::asin(kSpacing / (2.0 * r)) / kSpacing, 1e-3 / r)
        << r;
    EXPECT_NEAR(chord_curvature_max(p, kSpacing), 1.0 / r, 0.005 / r) << r;
    // Through the metrics: the 100 Hz window means, the default spacing.
    EXPECT_NEAR(compute_metrics(run_through(p), ExecutionSettings{}, nullptr).kappa_max, 1.0 / r, 0.01 / r)
        << r;
  }
}

TEST(Curvature, ResampledChordsAreTheSpacingLong) {
  const std::vector<Eigen::Vector3d> q = resample_by_chord(circle(0.3, 0.3, 1.0), kSpacing);
  ASSERT_GT(q.size(), 300u);
  for (std::size_t k = 1; k < q.size(); ++k) EXPECT_NEAR((q[k] - q[k - 1]).norm(), kSpacing, 1e-12);
}

TEST(Curvature, AStraightLineWithMillimetreNoiseStaysUnderItsNoiseBound) {
  std::mt19937 random(3);
  std::uniform_real_distribution<double> noise(-0.5e-3, 0.5e-3);  // m per axis: |noise| <= 0.87 mm
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 5000; ++i)  // 1 m at 0.2 m/s
    p.emplace_back(0.2 * i / kRate + noise(random), noise(random), 0.9 + noise(random));
  const double bound = noise_bound(std::sqrt(3.0) * 0.5e-3, kSpacing);  // 141 1/m
  const double kappa = chord_curvature_max(p, kSpacing);
  EXPECT_GT(kappa, 0.0);
  EXPECT_LT(kappa, bound);
  EXPECT_LT(compute_metrics(run_through(p), ExecutionSettings{}, nullptr).kappa_max, bound);
}

TEST(Curvature, StandingStillWithJitterAddsNoPointsAndNoCurvature) {
  std::mt19937 random(4);
  std::uniform_real_distribution<double> noise(-0.5e-3, 0.5e-3);
  std::vector<Eigen::Vector3d> p;
  double x = 0.0;
  for (const double speed : {0.2, 0.0, 0.2, 0.0, 0.2}) {  // m/s, 1 s each: 0.6 m with two stops
    for (int i = 0; i < 1000; ++i) {
      x += speed / kRate;
      p.emplace_back(x + noise(random), noise(random), 0.9 + noise(random));
    }
  }
  // The jitter of a stop (within 1.7 mm) never reaches a chord away, so the stops add no points.
  EXPECT_NEAR(static_cast<double>(resample_by_chord(p, kSpacing).size()), 0.6 / kSpacing + 1.0, 2.0);
  const double bound = noise_bound(std::sqrt(3.0) * 0.5e-3, kSpacing);
  EXPECT_LT(chord_curvature_max(p, kSpacing), bound);
  const RunMetrics m = compute_metrics(run_through(p), ExecutionSettings{}, nullptr);
  EXPECT_LT(m.kappa_max, bound);
  EXPECT_DOUBLE_EQ(m.kappa_spacing, kSpacing);
}

TEST(Curvature, AReversalTurnsByPiAndATooShortPathHasNone) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i <= 100; ++i) p.emplace_back(1e-3 * i, 0.0, 0.0);  // 0.1 m out ...
  for (int i = 99; i >= 0; --i) p.emplace_back(1e-3 * i, 0.0, 0.0);   // ... and back
  EXPECT_NEAR(chord_curvature_max(p, kSpacing), M_PI / kSpacing, 1e-6);
  EXPECT_EQ(chord_curvature_max({Eigen::Vector3d::Zero(), Eigen::Vector3d(0.004, 0, 0)}, kSpacing), 0.0);
  EXPECT_EQ(chord_curvature_max({}, kSpacing), 0.0);
}

}  // namespace
}  // namespace emma
