#include "run_collisions.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "emma/sdk/math/so3.hpp"

namespace emma {
namespace {

// Per link, the radius about its origin of a ball holding its collision geometry (0 without any).
std::vector<double> link_radii(const RobotModel& model) {
  std::vector<double> radius(static_cast<std::size_t>(model.link_count()), 0.0);
  for (int l = 0; l < model.link_count(); ++l)
    for (const CollisionShape& s : model.links()[l].collisions) {
      const double extent = s.type == CollisionShape::Type::kBox ? 0.5 * s.size.norm()
                            : s.type == CollisionShape::Type::kCylinder
                                ? std::hypot(s.size[0], 0.5 * s.size[1])
                                : s.size[0];
      radius[l] = std::max(radius[l], s.origin.translation().norm() + extent);
    }
  return radius;
}

struct Motion {
  const CollisionValidator& validator;
  std::vector<double> radius;  // per link
  // The farthest any point of each body part's geometry is apart between two states' link poses.
  std::array<double, 3> between(const RobotData& a, const RobotData& b) const {
    std::array<double, 3> d{};
    for (std::size_t l = 0; l < radius.size(); ++l) {
      if (radius[l] <= 0.0) continue;
      const Eigen::Isometry3d& x = a.link_poses[l];
      const Eigen::Isometry3d& y = b.link_poses[l];
      const double chord = 2.0 * std::sin(0.5 * so3::angle(x.linear().transpose() * y.linear()));
      double& part = d[static_cast<int>(validator.part_of(static_cast<int>(l)))];
      part = std::max(part, (y.translation() - x.translation()).norm() + chord * radius[l]);
    }
    return d;
  }
};

// `later` merged into `v`, both indexed by tick: the earlier first collision and violation, the lower minima.
void merge(PathValidation& v, const PathValidation& later) {
  v.collision_free = v.collision_free && later.collision_free;
  v.clearances_respected = v.clearances_respected && later.clearances_respected;
  if (later.first_collision >= 0 && (v.first_collision < 0 || later.first_collision < v.first_collision)) {
    v.first_collision = later.first_collision;
    v.first_collision_reason = later.first_collision_reason;
  }
  if (later.first_violation >= 0 && (v.first_violation < 0 || later.first_violation < v.first_violation)) {
    v.first_violation = later.first_violation;
    v.first_violation_reason = later.first_violation_reason;
  }
  for (int p = 0; p < 3; ++p)
    if (later.min_clearance[p] < v.min_clearance[p]) {
      v.min_clearance[p] = later.min_clearance[p];
      v.min_clearance_at[p] = later.min_clearance_at[p];
    }
}

// validate_states on the ticks `ticks` of the run, its indices mapped back to ticks.
PathValidation validate_ticks(const CollisionValidator& validator, const std::vector<RunSample>& s,
                              const std::vector<int>& ticks) {
  std::vector<Eigen::Isometry3d> chassis;
  std::vector<JointVector> q;
  for (const int k : ticks) {
    chassis.push_back(s[k].chassis);
    q.push_back(s[k].q);
  }
  PathValidation v = validator.validate_states(chassis, q);
  const auto to_tick = [&](int& i) {
    if (i >= 0) i = ticks[i];
  };
  to_tick(v.first_collision);
  to_tick(v.first_violation);
  for (int& i : v.min_clearance_at) to_tick(i);
  return v;
}

}  // namespace

RunValidation validate_every_tick(const CollisionValidator& validator, const std::vector<RunSample>& s,
                                  int stride) {
  const int n = static_cast<int>(s.size());
  std::vector<int> checked;
  for (int k = 0; k < n; k += std::max(1, stride)) checked.push_back(k);
  if (n > 0 && checked.back() != n - 1) checked.push_back(n - 1);
  RunValidation out;
  out.validation = validate_ticks(validator, s, checked);
  out.states_checked = static_cast<long>(checked.size());
  if (checked.size() == static_cast<std::size_t>(n)) return out;
  PathValidation& v = out.validation;

  // Below these a tick could lower a minimum, break a clearance or touch.
  const Clearances& c = validator.clearances();
  const double required[3] = {c.base, c.arm, c.end_effector};
  std::array<double, 3> threshold;
  for (int p = 0; p < 3; ++p) threshold[p] = std::max({v.min_clearance[p], required[p], 1e-9});

  // D(a, k) and D(b, k) of every tick k between checked ticks a and b.
  const RobotModel& model = validator.model();
  const Motion motion{validator, link_radii(model)};
  std::vector<std::array<double, 6>> moved(static_cast<std::size_t>(n));
  std::array<double, 3> most{};
  RobotData a = model.make_data(), b = model.make_data(), at = model.make_data();
  model.link_poses(s[0].chassis, s[0].q, b);
  for (std::size_t w = 0; w + 1 < checked.size(); ++w) {
    std::swap(a, b);
    model.link_poses(s[checked[w + 1]].chassis, s[checked[w + 1]].q, b);
    for (int k = checked[w] + 1; k < checked[w + 1]; ++k) {
      model.link_poses(s[k].chassis, s[k].q, at);
      const std::array<double, 3> from_a = motion.between(a, at), from_b = motion.between(b, at);
      for (int p = 0; p < 3; ++p) {
        moved[k][p] = from_a[p];
        moved[k][3 + p] = from_b[p];
        most[p] = std::max({most[p], from_a[p], from_b[p]});
      }
    }
  }
  // The checked ticks' clearances, exact up to where no bound from them can reach below the thresholds.
  std::vector<Eigen::Isometry3d> chassis;
  std::vector<JointVector> q;
  for (const int k : checked) {
    chassis.push_back(s[k].chassis);
    q.push_back(s[k].q);
  }
  std::array<double, 3> cap;
  for (int p = 0; p < 3; ++p) cap[p] = threshold[p] + most[p];
  const std::vector<CollisionReport> ends = validator.check_states(chassis, q, cap);
  out.states_checked += static_cast<long>(checked.size());

  std::vector<int> uncleared;
  for (std::size_t w = 0; w + 1 < checked.size(); ++w)
    for (int k = checked[w] + 1; k < checked[w + 1]; ++k)
      for (int p = 0; p < 3; ++p) {
        const double bound = std::max(ends[w].part_clearance[p] - moved[k][p],
                                      ends[w + 1].part_clearance[p] - moved[k][3 + p]);
        if (bound < threshold[p]) {
          uncleared.push_back(k);
          break;
        }
      }
  if (uncleared.empty()) return out;
  merge(v, validate_ticks(validator, s, uncleared));
  out.states_checked += static_cast<long>(uncleared.size());
  return out;
}

}  // namespace emma
