#include "emma/kernel/metrics.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "emma/sdk/math/so3.hpp"
#include "run_collisions.hpp"

namespace emma {
namespace {

// Vector standard deviation: sqrt of the mean squared distance to the mean.
double vector_std(const std::vector<Eigen::Vector3d>& x) {
  if (x.empty()) return 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& v : x) mean += v;
  mean /= static_cast<double>(x.size());
  double sum = 0.0;
  for (const auto& v : x) sum += (v - mean).squaredNorm();
  return std::sqrt(sum / static_cast<double>(x.size()));
}

}  // namespace

std::vector<Eigen::Vector3d> resample_by_chord(const std::vector<Eigen::Vector3d>& points, double spacing) {
  std::vector<Eigen::Vector3d> out;
  if (points.empty() || !(spacing > 0.0)) return out;
  out.push_back(points[0]);
  for (std::size_t i = 1; i < points.size(); ++i) {
    // Invariant: `from` (the previous sample, or the last kept point on this segment) is within `spacing`
    // of the last kept point, so |from + t d - last| = spacing has one root t in (0, 1] while points[i] is
    // beyond it.
    Eigen::Vector3d from = points[i - 1];
    while ((points[i] - out.back()).norm() >= spacing) {
      const Eigen::Vector3d d = points[i] - from, e = from - out.back();
      const double a = d.squaredNorm(), b = e.dot(d), c = e.squaredNorm() - spacing * spacing;
      const double t = (-b + std::sqrt(std::max(0.0, b * b - a * c))) / a;
      from += t * d;
      out.push_back(from);
    }
  }
  return out;
}

double chord_curvature_max(const std::vector<Eigen::Vector3d>& points, double spacing) {
  const std::vector<Eigen::Vector3d> q = resample_by_chord(points, spacing);
  double kappa = 0.0;
  for (std::size_t k = 1; k + 1 < q.size(); ++k) {
    const Eigen::Vector3d a = q[k] - q[k - 1], b = q[k + 1] - q[k];
    kappa = std::max(kappa, std::atan2(a.cross(b).norm(), a.dot(b)) / spacing);
  }
  return kappa;
}

RunMetrics compute_metrics(const RunResult& run, const ExecutionSettings& settings,
                           const CollisionValidator* validator) {
  RunMetrics m;
  m.speed_floor = settings.speed_floor;
  m.kappa_spacing = settings.curvature_spacing;
  const std::vector<RunSample>& s = run.samples;
  if (s.size() < 2) {
    m.failures.push_back("the run has fewer than two samples");
    return m;
  }
  const double dt = s[1].t - s[0].t;

  // Tracking error at every tick.
  double sum = 0.0, sum2 = 0.0, sum_angle = 0.0;
  for (const RunSample& x : s) {
    const double e = (x.ee.translation() - x.ee_reference.translation()).norm();
    const double angle = so3::angle(x.ee_reference.linear().transpose() * x.ee.linear());
    sum += e;
    sum2 += e * e;
    sum_angle += angle;
    m.position_error_max = std::max(m.position_error_max, e);
    m.orientation_error_max = std::max(m.orientation_error_max, angle);
    if (x.fixed) {
      m.fixed_position_error_max = std::max(m.fixed_position_error_max, e);
      m.fixed_orientation_error_max = std::max(m.fixed_orientation_error_max, angle);
    }
  }
  const double count = static_cast<double>(s.size());
  m.position_error_mean = sum / count;
  m.position_error_rms = std::sqrt(sum2 / count);
  m.orientation_error_mean = sum_angle / count;

  // The EE signal at metrics_rate: window means of positions and rotations (the anti-alias filter).
  const int window = std::max(1, static_cast<int>(std::lround(1.0 / (settings.metrics_rate * dt))));
  const double h = window * dt;
  m.sample_rate = 1.0 / h;
  std::vector<Eigen::Vector3d> p;
  std::vector<Eigen::Matrix3d> r;
  for (std::size_t start = 0; start + window <= s.size(); start += window) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    const Eigen::Quaterniond first(s[start].ee.linear());
    Eigen::Vector4d q_sum = Eigen::Vector4d::Zero();
    for (int i = 0; i < window; ++i) {
      const RunSample& x = s[start + i];
      mean += x.ee.translation();
      Eigen::Quaterniond q(x.ee.linear());
      if (q.coeffs().dot(first.coeffs()) < 0.0) q.coeffs() *= -1.0;  // one hemisphere
      q_sum += q.coeffs();
    }
    p.push_back(mean / window);
    r.push_back(Eigen::Quaterniond(q_sum.normalized()).toRotationMatrix());
  }
  std::vector<Eigen::Vector3d> acceleration, angular_velocity, angular_acceleration;
  double v_sum = 0.0, a_sum = 0.0;
  for (std::size_t k = 1; k + 1 < p.size(); ++k) {
    const Eigen::Vector3d v = (p[k + 1] - p[k - 1]) / (2.0 * h);
    const Eigen::Vector3d a = (p[k + 1] - 2.0 * p[k] + p[k - 1]) / (h * h);
    acceleration.push_back(a);
    m.signal_t.push_back(s[0].t + (static_cast<double>(k * window) + 0.5 * (window - 1)) * dt);  // its centre
    m.signal_speed.push_back(v.norm());
    m.signal_acceleration.push_back(a.norm());
    angular_velocity.push_back(so3::log(r[k + 1] * r[k - 1].transpose()) / (2.0 * h));
    const double speed = v.norm();
    v_sum += speed;
    a_sum += a.norm();
    m.v_max = std::max(m.v_max, speed);
    m.a_max = std::max(m.a_max, a.norm());
    if (speed >= settings.speed_floor)
      m.kappa_max_speed_floor =
          std::max(m.kappa_max_speed_floor, v.cross(a).norm() / (speed * speed * speed));
  }
  for (std::size_t k = 1; k + 1 < angular_velocity.size(); ++k)
    angular_acceleration.push_back((angular_velocity[k + 1] - angular_velocity[k - 1]) / (2.0 * h));
  if (!acceleration.empty()) {
    m.v_mean = v_sum / static_cast<double>(acceleration.size());
    m.a_mean = a_sum / static_cast<double>(acceleration.size());
  }
  // On the control-rate positions: chord ends interpolated between the 100 Hz means (3 mm apart at 0.3 m/s)
  // fall up to d^2 / 8r inside the path and read a circle 8 % tight; at 1 kHz, 0.1 %.
  std::vector<Eigen::Vector3d> positions;
  positions.reserve(s.size());
  for (const RunSample& x : s) positions.push_back(x.ee.translation());
  m.kappa_max = chord_curvature_max(positions, settings.curvature_spacing);
  m.sigma_la = vector_std(acceleration);
  m.sigma_aa = vector_std(angular_acceleration);
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) m.p_max = std::max(m.p_max, (p[i] - p[j]).norm());

  // FCL on the executed states: at collision_check_rate, and at every tick a motion bound cannot clear.
  if (validator != nullptr) {
    const int stride = std::max(1, static_cast<int>(std::lround(1.0 / (settings.collision_check_rate * dt))));
    const RunValidation checked = validate_every_tick(*validator, s, stride);
    const PathValidation& v = checked.validation;
    m.validated = true;
    m.collision_states_checked = checked.states_checked;
    m.collision_free = v.collision_free;
    m.clearances_respected = v.clearances_respected;
    m.min_clearance = v.min_clearance;
    if (v.first_collision >= 0) {
      m.first_collision_t = s[v.first_collision].t;
      m.first_collision = v.first_collision_reason;
    }
  }

  if (run.stop_time >= 0.0) m.failures.push_back("the run stopped early: " + run.stop_reason);
  if (!m.collision_free)
    m.failures.push_back(
        fmt::format("collision at t = {:.2f} s: {}", m.first_collision_t, m.first_collision));
  if (m.fixed_position_error_max > settings.position_tolerance)
    m.failures.push_back(fmt::format("EE {:.4f} m from the fixed pose (tolerance {} m)",
                                     m.fixed_position_error_max, settings.position_tolerance));
  if (m.fixed_orientation_error_max > settings.orientation_tolerance)
    m.failures.push_back(fmt::format("EE {:.4f} rad from the fixed orientation (tolerance {} rad)",
                                     m.fixed_orientation_error_max, settings.orientation_tolerance));
  m.success = m.failures.empty();
  return m;
}

}  // namespace emma
