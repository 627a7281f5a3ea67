// Replanning in the closed loop (ExecutionSettings::replan_drift, docs/closed_loop.md "Replanning"): the
// inspection and the grasp with a chassis stall run to their end with every window held, each replan keeping
// the path beyond its re-join stretch; a run whose replans would outlast its length limit stops there.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ee_polyline.hpp"
#include "emma/kernel/world_budget.hpp"
#include "planned_run.hpp"

namespace emma {
namespace {

using testing_loop::plan_and_run;
using testing_loop::PlannedRun;

// Largest distance (m) from the EE waypoints of `path` beyond its re-join stretch to the EE polyline of
// `previous`: from its first held waypoint on (Algorithm 2's insertions among them), and any whose nearest
// point on `previous` lies later than `after` (s, on the run's clock; HUGE_VAL: by waypoint alone, where the
// EE path comes back near itself and the nearest point's time is ambiguous).
double ee_moved_beyond(const Path& path, const Path& previous, double after) {
  double largest = 0.0;
  bool held = false;
  for (const Waypoint& w : path) {
    held = held || (w.flags & kWaypointHeld);
    const bench::NearestOnPath nearest = bench::nearest_on_ee_polyline(w.ee.translation(), previous);
    if (held || nearest.t > after) largest = std::max(largest, nearest.distance);
  }
  return largest;
}

// The warm start in the loop : Sec. IV-C with the chassis drive held for 5 s shortly before the
// second viewpoint. Replanning from the measured state whenever the chassis is 5 cm off its reference holds
// every viewpoint within the 2 cm tolerance; tracking the old reference, the chassis sprints after it and
// the run fails at the viewpoint.
TEST(Execution, ReplanningOnDriftRecoversFromAChassisStall) {
  const PlannedRun r = plan_and_run("experiments/inspection_stall.yaml", true);
  ASSERT_TRUE(r.plan.feasible);
  ASSERT_EQ(r.run.status, Status::kOk) << r.run.stop_reason;
  ASSERT_FALSE(r.run.replans.empty());
  std::size_t k = 0;
  const Path* previous = &r.plan.path;  // the reference each replan replaced
  for (const ReplanEvent& e : r.run.replans) {
    EXPECT_TRUE(e.accepted) << "t = " << e.t << ": " << e.reason;
    // Beyond its re-join stretch (the previous reference's next 2 s, + a step of slack), the new reference
    // keeps the EE path within 10 mm of the one it replaced.
    EXPECT_LT(ee_moved_beyond(e.path, *previous, e.t + PlannerOptions{}.replan_rejoin_s + 0.5), 0.010)
        << "t = " << e.t;
    if (e.accepted) previous = &e.path;
    EXPECT_GT(e.drift, r.settings.replan_drift);
    EXPECT_GE(e.t, r.settings.faults.at(0).at) << "no drift before the stall";
    // The controllers track the new reference from the replan's tick on, and it starts at the robot.
    while (k < r.run.samples.size() && r.run.samples[k].t < e.t - 1e-9) ++k;
    ASSERT_LT(k, r.run.samples.size());
    const RunSample& s = r.run.samples[k];
    EXPECT_LT((s.ee_reference.translation() - s.ee.translation()).norm(), 0.005) << "t = " << e.t;
    // The replan's path, as the figures and replans.csv show it, is that reference on the run's clock.
    ASSERT_FALSE(e.path.empty());
    EXPECT_NEAR(e.path.front().t, e.t, 1e-9);
    EXPECT_LT((e.path.front().ee.translation() - s.ee.translation()).norm(), 0.005) << "t = " << e.t;
  }
  EXPECT_NEAR(r.run.samples.back().t, r.run.replans.back().path.back().t + r.settings.settle, 2e-3)
      << "the run lasts until the last reference ends, plus settle_s";
  const RunMetrics& m = r.metrics;
  EXPECT_TRUE(m.collision_free) << m.first_collision;
  EXPECT_GE(m.fixed_position_error_max, 0.0);
  EXPECT_LT(m.fixed_position_error_max, r.settings.position_tolerance);
  EXPECT_TRUE(m.success);
  for (const std::string& f : m.failures) ADD_FAILURE() << f;

  ExecutionSettings no_replans = r.settings;
  no_replans.replan_drift = 0.0;
  const RunResult old =
      run_closed_loop(*r.robot, r.plan.path, no_replans, r.settings.arm_controller, r.scenario.seed);
  EXPECT_TRUE(old.replans.empty());
  const CollisionValidator validator(r.robot->model(), *r.robot->world(), r.robot->manifest().clearances);
  EXPECT_FALSE(compute_metrics(old, no_replans, &validator).success)
      << "the stall no longer defeats the old reference: lengthen it, so that this test still shows what "
         "replanning is for";
}

// The warm start through a grasp: Sec. V-A easy with the chassis drive held for 2 s from t = 5 s. Replans
// come at the stall and where the chassis lags the window's slow turn; every one is accepted, keeps the EE
// path beyond its re-join stretch and the grasp pose, and the run ends on its own, within its length limit,
// with the grasp held within the scenario's 2 cm. (Each replan's first segment sent the tracks sideways of
// their heading, so the chassis never passed the window's first waypoint and the loop replanned once a
// second for ever.)
TEST(Execution, ReplanningThroughAGraspEndsAndHoldsTheGrasp) {
  const PlannedRun r = plan_and_run("experiments/grasp_stall.yaml", true);
  ASSERT_TRUE(r.plan.feasible);
  ASSERT_EQ(r.run.status, Status::kOk) << r.run.stop_reason;
  ASSERT_FALSE(r.run.replans.empty());
  EXPECT_LE(r.run.replans.size(), 20u) << "14 when written; the creep is back";
  const InjectedFault& stall = r.settings.faults.at(0);
  EXPECT_TRUE(std::any_of(r.run.replans.begin(), r.run.replans.end(), [&](const ReplanEvent& e) {
    return e.t >= stall.at && e.t <= stall.at + stall.duration;
  })) << "a replan during the stall";
  const Eigen::Isometry3d& grasp = r.scenario.task->fixed_poses.front().pose;
  const Path* previous = &r.plan.path;
  for (const ReplanEvent& e : r.run.replans) {
    ASSERT_TRUE(e.accepted) << "t = " << e.t << ": " << e.reason;
    EXPECT_LT(ee_moved_beyond(e.path, *previous, HUGE_VAL), 0.010) << "t = " << e.t;
    for (const Waypoint& w : e.path) {
      if (w.flags & kWaypointFixed) {
        EXPECT_LT((w.ee.translation() - grasp.translation()).norm(), 1e-9) << "t = " << e.t;
      }
    }
    previous = &e.path;
  }
  // The grasp happens once: from when the EE first comes within the tolerance of the grasp pose it stays
  // there for the window's planned duration at least, and once it has left (10 cm) it does not come back.
  // (A replan whose chassis stood sideways of its path went back to the previous replan's start: the EE
  // lifted out of the grasp after 1.5 s and came down to it again 5 s later.)
  double window = 0.0, first_at = HUGE_VAL, stayed_until = HUGE_VAL, left_at = HUGE_VAL;
  for (std::size_t i = 0; i < r.plan.path.size(); ++i)
    if ((r.plan.path[i].flags & kWaypointFixed) && i + 1 < r.plan.path.size() &&
        (r.plan.path[i + 1].flags & kWaypointFixed))
      window += r.plan.path[i + 1].t - r.plan.path[i].t;
  for (const RunSample& s : r.run.samples) {
    const double off = (s.ee.translation() - grasp.translation()).norm();
    if (off < r.settings.position_tolerance) {
      first_at = std::min(first_at, s.t);
      EXPECT_FALSE(left_at < s.t) << "the EE came back to the grasp at t = " << s.t << " after leaving at "
                                  << left_at;
    } else if (first_at < s.t && stayed_until == HUGE_VAL) {
      stayed_until = s.t;
    }
    if (first_at < s.t && off > 0.1 && left_at == HUGE_VAL) left_at = s.t;
    if (left_at < s.t && off < r.settings.position_tolerance) break;
  }
  ASSERT_GT(window, 1.0);
  ASSERT_LT(first_at, HUGE_VAL) << "the EE never came within the tolerance of the grasp";
  EXPECT_GE(stayed_until - first_at, window) << "the grasp held " << stayed_until - first_at << " s";
  const double end = r.run.replans.back().path.back().t + r.settings.settle;
  EXPECT_NEAR(r.run.samples.back().t, end, 2e-3) << "the run lasts until the last reference ends";
  EXPECT_LT(end, (1.0 + r.settings.max_overrun) * r.plan.path.back().t + r.settings.settle);
  const RunMetrics& m = r.metrics;
  EXPECT_TRUE(m.collision_free) << m.first_collision;
  EXPECT_GE(m.fixed_position_error_max, 0.0) << "the run passes the grasp window";
  EXPECT_LT(m.fixed_position_error_max, r.settings.position_tolerance);
  EXPECT_LT(m.fixed_orientation_error_max, r.settings.orientation_tolerance);
  EXPECT_TRUE(m.success);
  for (const std::string& f : m.failures) ADD_FAILURE() << f;
}

// A run may outlast the plan it starts from by max_overrun of the plan's duration (plus settle_s): replans
// that carry the reference's end further stop it there, with the reason in its result and its metrics. A
// reference that alone lasts longer than a run may is refused before the run.
TEST(Execution, ARunStopsAtItsLengthLimitAndSaysWhy) {
  const PlannedRun r =
      plan_and_run("experiments/grasp_stall.yaml", true, [](ExecutionSettings& s) { s.max_overrun = 0.1; });
  const double limit = 1.1 * r.plan.path.back().t + r.settings.settle;
  EXPECT_EQ(r.run.status, Status::kNotConverged);
  EXPECT_NE(r.run.stop_reason.find("length limit"), std::string::npos) << r.run.stop_reason;
  ASSERT_FALSE(r.run.samples.empty());
  EXPECT_LE(r.run.samples.back().t, limit + 1e-9);
  EXPECT_GT(r.run.samples.back().t, limit - 2e-3);
  ASSERT_FALSE(r.run.replans.empty());
  EXPECT_GT(r.run.replans.back().path.back().t + r.settings.settle, limit) << "the replans moved the end";
  EXPECT_FALSE(r.metrics.success);
  EXPECT_TRUE(std::any_of(r.metrics.failures.begin(), r.metrics.failures.end(),
                          [](const std::string& f) { return f.find("length limit") != std::string::npos; }));

  Path slow = r.plan.path;
  for (Waypoint& w : slow) w.t *= 1.01 * kMaxRunSeconds / r.plan.path.back().t;
  EXPECT_THROW(run_closed_loop(*r.robot, slow, r.settings, r.settings.arm_controller, r.scenario.seed),
               Error);
}

}  // namespace
}  // namespace emma
