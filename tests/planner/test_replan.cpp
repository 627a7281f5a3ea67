// The planner's warm start (Planner::replan): from the robot's state, inside a window, timed from the
// robot's velocity, and moving only its re-join stretch.
#include <gtest/gtest.h>

#include <cmath>

#include "emma/kernel/planner.hpp"
#include "emma/kernel/scenario.hpp"

namespace emma {
namespace {

const std::string kRepository = EMMA_SOURCE_DIR;

// A scenario's robot, its planner and the plan from its task (not validated).
struct Planned {
  explicit Planned(const std::string& name)
      : scenario(load_scenario(kRepository + "/scenarios/" + name + ".yaml")),
        robot(load_robot(scenario)),
        planner(*robot),
        first(planner.plan(*scenario.task, false)) {}
  Scenario scenario;
  std::unique_ptr<Robot> robot;
  Planner planner;
  PlanResult first;
};

// A replan moves only its re-join stretch: every waypoint of the previous path more than
// PlannerOptions::replan_rejoin_s ahead of the robot comes back exactly where it was (EE and base), the
// fixed-pose ones included, and the stretch itself takes the robot from its drifted state back onto them.
TEST(Planner, ReplanHoldsThePathBeyondItsRejoinStretch) {
  for (const char* name : {"grasping_during_locomotion", "inspection_during_locomotion"}) {
    Planned p(name);
    const PlanResult& first = p.first;
    const Waypoint& now = first.path[first.path.size() / 4];
    RobotState drifted{now.base, now.q};
    drifted.base.y += 0.05;
    const PlanResult again = p.planner.replan(*p.scenario.task, first.path, drifted, false);
    ASSERT_EQ(again.solver.status, Status::kOk) << name;
    const double rejoin_end = now.t + PlannerOptions{}.replan_rejoin_s + 0.5;  // + a step's slack
    int held = 0;
    for (const Waypoint& w : again.path) {
      if (w.flags & kWaypointInserted) continue;
      const Waypoint* same = nullptr;  // the previous waypoint it continues (the same base x, y)
      for (const Waypoint& v : first.path)
        if (!(v.flags & kWaypointInserted) && v.t > rejoin_end && v.base.x == w.base.x &&
            v.base.y == w.base.y)
          same = &v;
      if (same == nullptr) continue;
      ++held;
      EXPECT_TRUE(w.ee.matrix() == same->ee.matrix()) << name << ": EE moved at t = " << same->t;
      EXPECT_EQ(w.base.yaw, same->base.yaw) << name;
      // Algorithm 1 runs over the stretch only: the joints the robot expects further on stay as well.
      EXPECT_TRUE(w.q == same->q) << name << ": joints changed at t = " << same->t;
    }
    int beyond = 0;
    for (const Waypoint& v : first.path) beyond += !(v.flags & kWaypointInserted) && v.t > rejoin_end + 0.5;
    EXPECT_GE(held, beyond) << name << ": every waypoint beyond the stretch is still there, unmoved";
    EXPECT_LT(again.constraints.max_fixed_position_error, 1e-9) << name;
    EXPECT_DOUBLE_EQ(again.path.front().base.y, drifted.base.y) << name;
  }
}

TEST(Planner, WarmStartContinuesFromTheRobotsStateAndHoldsIt) {
  Planned p("grasping_during_locomotion");
  const Scenario& scenario = p.scenario;
  Planner& planner = p.planner;
  const PlanResult& first = p.first;
  const Waypoint& now = first.path[20];
  RobotState drifted{now.base, now.q};
  drifted.base.y += 0.05;  // the robot drifted 5 cm off the path
  const PlanResult again = planner.replan(*scenario.task, first.path, drifted, false);
  ASSERT_FALSE(again.path.empty());
  EXPECT_DOUBLE_EQ(again.path.front().base.y, drifted.base.y);
  EXPECT_NEAR(again.path.back().base.x, first.path.back().base.x, 1e-9) << "same goal";
  EXPECT_LT(again.solver_iterations, first.solver_iterations) << "warm: starts near the optimum";
  EXPECT_LT(again.constraints.max_ee_consistency_error, 1e-6);
}

// A replan from inside a fixed-pose window keeps every fixed waypoint ahead of the robot (the robot's own
// state comes first, it does not take the place of one), so the window is still held, and checked, in full.
// (Inspection: its chassis drives on through the windows. Where the optimum parks the chassis over a window,
// as on the grasping circle, which waypoints it has passed is ambiguous by position.)
TEST(Planner, ReplanInsideAWindowKeepsItsFixedWaypoints) {
  Planned p("inspection_during_locomotion");
  const Scenario& scenario = p.scenario;
  Planner& planner = p.planner;
  const PlanResult& first = p.first;
  std::size_t window = 0;
  while (window < first.path.size() && !(first.path[window].flags & kWaypointFixed)) ++window;
  ASSERT_LT(window + 2, first.path.size());
  const auto fixed_from = [](const Path& path, std::size_t from) {  // the task's, not Algorithm 2's
    int n = 0;
    for (std::size_t i = from; i < path.size(); ++i)
      n += (path[i].flags & kWaypointFixed) && !(path[i].flags & kWaypointInserted) ? 1 : 0;
    return n;
  };
  std::size_t second = window + 1;
  while (second < first.path.size() && (first.path[second].flags & kWaypointInserted)) ++second;
  ASSERT_TRUE(second < first.path.size() && (first.path[second].flags & kWaypointFixed));
  for (const std::size_t at : {window, second}) {  // the robot 1 cm off the window's first or second waypoint
    RobotState state{first.path[at].base, first.path[at].q};
    state.base.y += 0.01;
    const PlanResult r = planner.replan(*scenario.task, first.path, state, false);
    EXPECT_EQ(fixed_from(r.path, 0), fixed_from(first.path, at)) << "from waypoint " << at;
    EXPECT_LT(r.constraints.max_fixed_position_error, 1e-9);
  }
}

// A replan of a moving robot is timed from its velocity (limit_accelerations' entry): entering at the
// previous path's own velocity, the first segment takes as long as the previous path's did, with no speeding
// up from rest. From rest and on the move, the first segment stays within the acceleration limits from the
// entry.
TEST(Planner, ReplanTimingStartsAtTheRobotsVelocity) {
  Planned p("grasping_during_locomotion");
  Planner& planner = p.planner;
  const PlanTask& task = *p.scenario.task;
  const PlanResult& first = p.first;
  const Waypoint& a = first.path[20];
  const Waypoint& b = first.path[21];
  RobotState resting{a.base, a.q};
  RobotState moving = resting;
  moving.base_velocity = Eigen::Vector2d(b.base.x - a.base.x, b.base.y - a.base.y) / (b.t - a.t);
  moving.ee_velocity = (b.ee.translation() - a.ee.translation()) / (b.t - a.t);
  ASSERT_GT(moving.base_velocity.norm(), 0.5 * task.v_max) << "the robot is under way at waypoint 20";
  for (const RobotState* entry : {&resting, &moving}) {
    const PlanResult r = planner.replan(task, first.path, *entry, false);
    ASSERT_GE(r.path.size(), 2u);
    const Waypoint &p0 = r.path[0], &p1 = r.path[1];
    const double d = p1.t - p0.t;
    const Eigen::Vector2d base = Eigen::Vector2d(p1.base.x - p0.base.x, p1.base.y - p0.base.y) / d;
    const Eigen::Vector3d ee = (p1.ee.translation() - p0.ee.translation()) / d;
    EXPECT_LE((base - entry->base_velocity).norm(), task.base_a_max * 0.5 * d * (1 + 1e-6));
    EXPECT_LE((ee - entry->ee_velocity).norm(), task.ee_a_max * 0.5 * d * (1 + 1e-6));
    if (entry == &moving) {  // as long as the previous path's segment, and quicker than from rest
      EXPECT_NEAR(d, b.t - a.t, 0.1 * (b.t - a.t));
      const PlanResult rest = planner.replan(task, first.path, resting, false);
      EXPECT_LT(d, 0.75 * (rest.path[1].t - rest.path[0].t));
    }
  }
}

// A tracked chassis cannot slide sideways, and a replan's first waypoint (the robot) cannot move: a robot
// standing 3 cm sideways of its path replans with a first segment along the arc from its pose (no sideways
// offset in the frame of the segment's mean yaw), the next waypoint's EE and yaw kept, whatever the
// optimiser then makes of it; the optimised one stays drivable too.
TEST(Planner, ReplanStartsWithASegmentTheChassisCanDrive) {
  Planned p("grasping_during_locomotion");
  const Waypoint& now = p.first.path[20];
  RobotState sideways{now.base, now.q};
  sideways.base.x -= 0.03 * std::sin(now.base.yaw);
  sideways.base.y += 0.03 * std::cos(now.base.yaw);
  const PlanResult r = p.planner.replan(*p.scenario.task, p.first.path, sideways, false);
  ASSERT_GE(r.initial_path.size(), 2u);
  const Waypoint& next = r.initial_path[1];
  const Waypoint* continued = nullptr;  // the previous waypoint it stands for (the same EE)
  for (const Waypoint& v : p.first.path)
    if (v.ee.matrix() == next.ee.matrix()) continued = &v;
  ASSERT_NE(continued, nullptr);
  EXPECT_EQ(next.base.yaw, continued->base.yaw);
  EXPECT_GT(std::abs(sideways_offset(sideways.base, continued->base)), 0.02) << "the path is sideways";
  EXPECT_LT(std::abs(sideways_offset(r.initial_path[0].base, next.base)), 1e-12);
  ASSERT_GE(r.optimised_path.size(), 2u);
  EXPECT_LT(std::abs(sideways_offset(r.optimised_path[0].base, r.optimised_path[1].base)), 0.002);
  EXPECT_TRUE(r.feasible) << (r.violations.empty() ? "" : r.violations.front());
}

}  // namespace
}  // namespace emma
