#include "figures.hpp"

#include <algorithm>
#include <cmath>

#include "plot.hpp"

namespace emma::cli {
namespace {

constexpr int kMaxPoints = 4000;  // per drawn series: a 1 kHz log has ~10^5 ticks, a figure ~10^3 pixels
constexpr Rgb kPlannedEe = {31, 119, 180}, kExecutedEe = {214, 39, 40};
constexpr Rgb kPlannedBase = {44, 160, 44}, kExecutedBase = {148, 103, 189};
constexpr Rgb kReplannedEe = {255, 127, 14}, kReplannedBase = {140, 86, 75};
constexpr Rgb kObstacle = {170, 170, 170};

// Every k-th element so that at most kMaxPoints remain (the last one always kept).
template <class T, class F>
void decimated(const std::vector<T>& items, F&& add) {
  if (items.empty()) return;
  const std::size_t stride = std::max<std::size_t>(1, items.size() / kMaxPoints);
  for (std::size_t i = 0; i < items.size(); i += stride) add(items[i]);
  if ((items.size() - 1) % stride != 0) add(items.back());
}

Series series(const std::string& label, Rgb color, double dash_px) {
  Series s;
  s.label = label;
  s.color = color;
  s.dash_px = dash_px;
  return s;
}

// Andrew's monotone chain: the convex hull of the points, counter-clockwise.
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(),
            [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  if (p.size() < 3) return p;
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i > 0; --i) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], p[i - 1]) <= 0) --k;
    hull[k++] = p[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

// The outline of a shape seen from above (boxes by their corners, cylinders and spheres as 24-gons);
// planes (the ground) have none.
std::vector<Eigen::Vector2d> footprint(const WorldShape& shape) {
  std::vector<Eigen::Vector3d> local;
  const Eigen::Vector3d& s = shape.size;
  switch (shape.type) {
    case WorldShape::Type::kBox:
      for (int c = 0; c < 8; ++c)
        local.emplace_back((c & 1 ? 0.5 : -0.5) * s.x(), (c & 2 ? 0.5 : -0.5) * s.y(),
                           (c & 4 ? 0.5 : -0.5) * s.z());
      break;
    case WorldShape::Type::kCylinder:
    case WorldShape::Type::kSphere:
      for (int k = 0; k < 24; ++k) {
        const double a = 2.0 * M_PI * k / 24.0;
        const double half = shape.type == WorldShape::Type::kCylinder ? 0.5 * s.y() : 0.0;
        for (double z : {-half, half}) local.emplace_back(s.x() * std::cos(a), s.x() * std::sin(a), z);
      }
      break;
    case WorldShape::Type::kPlane:
      return {};
  }
  std::vector<Eigen::Vector2d> points;
  for (const Eigen::Vector3d& l : local) points.push_back((shape.pose * l).head<2>());
  return convex_hull(points);
}

// Contiguous runs of fixed-pose reference samples, as time intervals.
std::vector<Interval> fixed_intervals(const RunResult& run) {
  std::vector<Interval> out;
  for (std::size_t i = 0; i < run.samples.size(); ++i) {
    if (!run.samples[i].fixed) continue;
    if (out.empty() || i == 0 || !run.samples[i - 1].fixed)
      out.push_back({run.samples[i].t, run.samples[i].t});
    out.back().hi = run.samples[i].t;
  }
  return out;
}

// The first waypoint of every fixed-pose window of the reference: where the grasp / viewpoint is.
std::vector<Marker> window_markers(const Path& reference) {
  std::vector<Marker> out;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    if (!(reference[i].flags & kWaypointFixed) || (i > 0 && (reference[i - 1].flags & kWaypointFixed)))
      continue;
    const Eigen::Vector3d p = reference[i].ee.translation();
    out.push_back({p.x(), p.y(), p.z(), {0, 0, 0}, "window " + std::to_string(out.size() + 1)});
  }
  return out;
}

// Every accepted replan's path, waypoint by waypoint, with null between two paths (a break in the line).
template <class F>
void for_each_replanned(const RunResult& run, F&& add) {
  bool first = true;
  for (const ReplanEvent& r : run.replans) {
    if (r.path.empty()) continue;
    if (!first) add(nullptr);
    first = false;
    for (const Waypoint& w : r.path) add(&w);
  }
}

void top_view(const std::string& file, const std::string& title, const World* world, const Path& reference,
              const RunResult& run) {
  PlotSpec spec;
  spec.title = title + ": EE and base from above";
  spec.x_label = "x [m]";
  spec.y_label = "y [m]";
  spec.equal_aspect = true;
  Series planned_ee = series("EE planned", kPlannedEe, 8),
         planned_base = series("base planned", kPlannedBase, 8);
  for (const Waypoint& w : reference) {
    planned_ee.x.push_back(w.ee.translation().x());
    planned_ee.y.push_back(w.ee.translation().y());
    planned_base.x.push_back(w.base.x);
    planned_base.y.push_back(w.base.y);
  }
  Series ee = series("EE executed", kExecutedEe, 0), base = series("base executed", kExecutedBase, 0);
  decimated(run.samples, [&](const RunSample& s) {
    ee.x.push_back(s.ee.translation().x());
    ee.y.push_back(s.ee.translation().y());
    base.x.push_back(s.chassis.translation().x());
    base.y.push_back(s.chassis.translation().y());
  });
  Series replanned_ee = series("EE replanned", kReplannedEe, 4),
         replanned_base = series("base replanned", kReplannedBase, 4);
  for_each_replanned(run, [&](const Waypoint* w) {
    replanned_ee.x.push_back(w != nullptr ? w->ee.translation().x() : NAN);
    replanned_ee.y.push_back(w != nullptr ? w->ee.translation().y() : NAN);
    replanned_base.x.push_back(w != nullptr ? w->base.x : NAN);
    replanned_base.y.push_back(w != nullptr ? w->base.y : NAN);
  });
  // Drawn before the executed paths, which they would hide where the run follows them.
  if (replanned_ee.x.empty())
    spec.series = {planned_base, base, planned_ee, ee};
  else
    spec.series = {planned_base, replanned_base, base, planned_ee, replanned_ee, ee};
  if (world != nullptr) {
    for (const WorldShape& shape : world->shapes) {
      const std::vector<Eigen::Vector2d> outline = footprint(shape);
      if (outline.size() < 3) continue;
      FilledPolygon polygon;
      polygon.color = kObstacle;
      polygon.label = "obstacles";
      for (const Eigen::Vector2d& p : outline) {
        polygon.x.push_back(p.x());
        polygon.y.push_back(p.y());
      }
      spec.polygons.push_back(polygon);
    }
  }
  spec.markers = window_markers(reference);
  plot_xy(file, spec);
}

void view_3d(const std::string& file, const std::string& title, const World* world, const Path& reference,
             const RunResult& run) {
  Plot3dSpec spec;
  spec.title = title + ": EE and base in 3D";
  Series planned_ee = series("EE planned", kPlannedEe, 0);
  for (const Waypoint& w : reference) {
    planned_ee.x.push_back(w.ee.translation().x());
    planned_ee.y.push_back(w.ee.translation().y());
    planned_ee.z.push_back(w.ee.translation().z());
  }
  Series ee = series("EE executed", kExecutedEe, 0), base = series("base executed", kExecutedBase, 0);
  decimated(run.samples, [&](const RunSample& s) {
    for (auto [out, p] : {std::pair{&ee, s.ee.translation()}, std::pair{&base, s.chassis.translation()}}) {
      out->x.push_back(p.x());
      out->y.push_back(p.y());
      out->z.push_back(p.z());
    }
  });
  Series replanned_ee = series("EE replanned", kReplannedEe, 0);
  for_each_replanned(run, [&](const Waypoint* w) {
    const Eigen::Vector3d p =
        w != nullptr ? Eigen::Vector3d(w->ee.translation()) : Eigen::Vector3d::Constant(NAN);
    replanned_ee.x.push_back(p.x());
    replanned_ee.y.push_back(p.y());
    replanned_ee.z.push_back(p.z());
  });
  if (replanned_ee.x.empty())
    spec.series = {base, planned_ee, ee};
  else
    spec.series = {base, planned_ee, replanned_ee, ee};
  if (world != nullptr) {
    for (const WorldShape& shape : world->shapes) {
      const Eigen::Vector3d c = shape.pose.translation();
      const Eigen::Matrix3d& r = shape.pose.linear();
      const double yaw = std::atan2(r(1, 0), r(0, 0));
      const Eigen::Vector3d& s = shape.size;
      switch (shape.type) {
        case WorldShape::Type::kBox:
          spec.boxes.push_back({c.x(), c.y(), c.z(), s.x(), s.y(), s.z(), yaw, kObstacle, "obstacles"});
          break;
        case WorldShape::Type::kCylinder:
          spec.cylinders.push_back(
              {c.x(), c.y(), s.x(), c.z() - 0.5 * s.y(), c.z() + 0.5 * s.y(), kObstacle, "obstacles"});
          break;
        case WorldShape::Type::kSphere:  // drawn as the cylinder around it
          spec.cylinders.push_back(
              {c.x(), c.y(), s.x(), c.z() - s.x(), c.z() + s.x(), kObstacle, "obstacles"});
          break;
        case WorldShape::Type::kPlane:
          break;
      }
    }
  }
  spec.markers = window_markers(reference);
  plot_3d(file, spec);
}

void motion(const std::string& file, const std::string& title, const RunResult& run, const RunMetrics& m) {
  TimeSeriesSpec spec;
  spec.title = title + ": EE motion";
  spec.x_label = "t [s]";
  Series speed = series("|v|", kExecutedEe, 0), acceleration = series("|a|", kPlannedEe, 0);
  speed.x = acceleration.x = m.signal_t;
  speed.y = m.signal_speed;
  acceleration.y = m.signal_acceleration;
  spec.panels = {Panel{"EE speed [m/s]", {speed}, {}}, Panel{"EE acceleration [m/s^2]", {acceleration}, {}}};
  spec.shaded = fixed_intervals(run);
  spec.shade_label = "fixed-pose window";
  plot_time_series(file, spec);
}

}  // namespace

std::vector<std::string> write_run_figures(const std::string& dir, FigureFormat format,
                                           const std::string& title, const World* world,
                                           const Path& reference, const RunResult& run,
                                           const RunMetrics& metrics) {
  std::vector<std::string> files = {figure_file(dir, "top", format), figure_file(dir, "3d", format)};
  top_view(files[0], title, world, reference, run);
  view_3d(files[1], title, world, reference, run);
  if (!metrics.signal_t.empty()) {
    files.push_back(figure_file(dir, "motion", format));
    motion(files.back(), title, run, metrics);
  }
  return files;
}

}  // namespace emma::cli
