#include "plan_checks.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>

#include "path_timing.hpp"

namespace emma {

void check_plan(PlanResult& r, const PlanTask& task, const RobotModel& model,
                const Inequalities& inequalities, const Clearances& clearances) {
  ConstraintReport& c = r.constraints;
  const Path& path = r.path;
  const JointVector& limits = model.velocity_limits();
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Waypoint& x = path[i];
    const Eigen::Isometry3d fk = model.ee_pose_world(to_isometry(x.base), x.q);
    c.max_ee_consistency_error =
        std::max(c.max_ee_consistency_error, (fk.translation() - x.ee.translation()).norm());
    if (model.first_limit_violation(x.q) >= 0) ++c.joint_limit_violations;
    if (x.flags & kWaypointFixed) {
      double p = HUGE_VAL, a = HUGE_VAL;
      for (const FixedPoseWindow& w : task.fixed_poses) {
        p = std::min(p, (w.pose.translation() - x.ee.translation()).norm());
        a = std::min(a, rotation_angle(w.pose.linear(), x.ee.linear()));
      }
      c.max_fixed_position_error = std::max(c.max_fixed_position_error, p);
      c.max_fixed_rotation_error = std::max(c.max_fixed_rotation_error, a);
    }
    for (const auto& [name, constraint] : inequalities) {
      double h = 0.0;
      if (constraint->dimension() == 1 && constraint->evaluate(x, static_cast<int>(i), &h) == Status::kOk &&
          h > c.max_inequality) {
        c.max_inequality = h;
        c.max_inequality_name = name;
        c.max_inequality_at = static_cast<int>(i);
      }
    }
    if (i == 0) continue;
    const Waypoint& p = path[i - 1];
    const double dt = x.t - p.t;
    c.max_base_speed = std::max(c.max_base_speed, std::hypot(x.base.x - p.base.x, x.base.y - p.base.y) / dt);
    const Eigen::Vector3d ee_velocity = (x.ee.translation() - p.ee.translation()) / dt;
    const Eigen::Vector2d base_velocity = Eigen::Vector2d(x.base.x - p.base.x, x.base.y - p.base.y) / dt;
    c.max_ee_speed = std::max(c.max_ee_speed, ee_velocity.norm());
    if (i >= 2) {
      const Waypoint& o = path[i - 2];
      const double between = 0.5 * (x.t - o.t);
      const Eigen::Vector3d ee_before = (p.ee.translation() - o.ee.translation()) / (p.t - o.t);
      const Eigen::Vector2d base_before =
          Eigen::Vector2d(p.base.x - o.base.x, p.base.y - o.base.y) / (p.t - o.t);
      c.max_ee_acceleration = std::max(c.max_ee_acceleration, (ee_velocity - ee_before).norm() / between);
      c.max_base_acceleration =
          std::max(c.max_base_acceleration, (base_velocity - base_before).norm() / between);
    }
    const double sideways = std::abs(sideways_offset(p.base, x.base));
    c.max_base_sideways = std::max(c.max_base_sideways, sideways);
    c.base_sideways_total += sideways;
    for (int j = 0; j < model.dof(); ++j) {
      const double step = std::abs(x.q[j] - p.q[j]);
      c.max_joint_step = std::max(c.max_joint_step, step);
      if (limits[j] > 0.0) c.max_joint_speed_ratio = std::max(c.max_joint_speed_ratio, step / dt / limits[j]);
    }
  }
  std::vector<std::string>& v = r.violations;
  // Contact first, then each part's worst shortfall, the largest first: the path's first shortfall is
  // often a near miss before the collision that matters.
  const PathValidation& fcl = r.validation;
  if (r.validated && fcl.first_collision >= 0)
    v.push_back(fcl.first_collision_reason + " (first at waypoint " + std::to_string(fcl.first_collision) +
                ")");
  const Clearances& need = clearances;
  const std::array<double, 3> required{need.base, need.arm, need.end_effector};  // BodyPart order
  std::array<int, 3> parts{0, 1, 2};
  const auto shortfall = [&](int p) { return required[p] - fcl.min_clearance[p]; };
  std::stable_sort(parts.begin(), parts.end(), [&](int a, int b) { return shortfall(a) > shortfall(b); });
  for (int p : parts)
    if (r.validated && shortfall(p) > 0.0)
      v.push_back(fmt::format("{} clearance {:.3f} m below {} m (worst at waypoint {})",
                              body_part_name(static_cast<BodyPart>(p)), fcl.min_clearance[p], required[p],
                              fcl.min_clearance_at[p]));
  if (r.avoidance.unreachable > 0)
    v.push_back(std::to_string(r.avoidance.unreachable) + " waypoints have no IK solution (the first: " +
                std::to_string(r.avoidance.first_unreachable) + "; their joints are left as they were)");
  if (c.max_inequality > 1e-9)
    v.push_back(
        fmt::format("{} is violated: max h = {:.6f} at waypoint {}{}", c.max_inequality_name,
                    c.max_inequality, c.max_inequality_at,
                    path[c.max_inequality_at].flags & kWaypointInserted ? " (inserted by Algorithm 2)" : ""));
  if (c.max_fixed_position_error > 1e-9 || c.max_fixed_rotation_error > 1e-9)
    v.push_back("a fixed-pose waypoint left its pose (Eq. 13)");
  if (c.max_ee_consistency_error > 1e-6) v.push_back("the joint path does not reproduce the EE path");
  if (c.joint_limit_violations > 0)
    v.push_back(std::to_string(c.joint_limit_violations) + " waypoints outside the joint limits");
  if (r.solver.status != Status::kOk)
    v.push_back(std::string("the solver failed: ") + to_string(r.solver.status) + " (" +
                r.solver.stop_reason + ")");
  if (r.interpolation.status != Status::kOk)
    v.push_back(std::string("Algorithm 2 did not smooth every segment: ") +
                to_string(r.interpolation.status) + " (" + std::to_string(r.interpolation.segments_failed) +
                " refinements failed); largest joint step left " + std::to_string(c.max_joint_step) + " rad");
  r.feasible = v.empty();
}

}  // namespace emma
