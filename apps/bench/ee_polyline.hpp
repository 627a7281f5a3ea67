// How far a replan moved the EE path, shared by bench_planner and the closed-loop tests: the nearest point of
// the previous path's EE polyline to a new EE waypoint.
#pragma once

#include <algorithm>
#include <cmath>

#include "emma/path.hpp"

namespace emma::bench {

struct NearestOnPath {
  double distance = HUGE_VAL;  // m
  double t = 0.0;              // s, the previous path's time at that point
};

inline NearestOnPath nearest_on_ee_polyline(const Eigen::Vector3d& p, const Path& previous) {
  NearestOnPath out;
  for (std::size_t i = 0; i + 1 < previous.size(); ++i) {
    const Eigen::Vector3d a = previous[i].ee.translation(), d = previous[i + 1].ee.translation() - a;
    const double f = d.squaredNorm() > 0.0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
    const double distance = (a + f * d - p).norm();
    if (distance < out.distance) {
      out.distance = distance;
      out.t = previous[i].t + f * (previous[i + 1].t - previous[i].t);
    }
  }
  return out;
}

}  // namespace emma::bench
