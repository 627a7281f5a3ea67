// Path problems shared by the solver benchmarks: a straight base path with a gentle EE wave (every smooth
// term active, nothing at its minimum) and the default manifest's cost terms at their Table I weights.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "emma/kernel/path_problem.hpp"
#include "emma/kernel/robot.hpp"

namespace emma::bench {

inline Path wavy_path(const RobotModel& model, int n) {
  JointVector q(6);
  q << 1.957, -1.821, -1.46, -1.431, 1.571, -2.756;  // elbow-up, EE on the right of the chassis
  Path path;
  path.reserve(n);
  for (int i = 0; i < n; ++i) {
    Waypoint x;
    x.base = Pose2{0.1 * i, 0.02 * std::sin(0.5 * i), 0.01 * std::sin(0.3 * i)};
    x.q = q;
    x.ee = model.ee_pose_world(to_isometry(x.base), q);
    x.ee.translation().z() += 0.03 * std::sin(0.7 * i);
    path.push_back(x);
  }
  return path;
}

// The enabled costs of the manifest except the obstacle terms (they need Algorithm 1's marks and a field).
inline std::vector<CostTerm> smooth_terms(const Robot& robot) {
  std::vector<CostTerm> terms;
  for (const LoadedPlugin& p : robot.plugins()) {
    if (p.instance == nullptr || p.entry->kind != PluginKind::kCost) continue;
    if (p.entry->plugin.rfind("obstacle_", 0) == 0) continue;
    terms.push_back(CostTerm{static_cast<const Cost*>(&p.instance->get()), p.entry->instance,
                             p.entry->weight.value_or(1.0)});
  }
  return terms;
}

}  // namespace emma::bench
