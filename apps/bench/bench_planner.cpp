// The planner end to end on the paper's four scenarios, FCL validation of the planned path included, with
// the time of each stage as counters: planned from the task, and the warm start of a running robot (replan
// from the previous solution after a 5 cm drift; its counters also say how far the replan moved the EE path).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "ee_polyline.hpp"
#include "emma/kernel/planner.hpp"
#include "emma/kernel/scenario.hpp"

namespace {

struct Loaded {
  emma::Scenario scenario;
  std::unique_ptr<emma::Robot> robot;
  std::unique_ptr<emma::Planner> planner;
};

Loaded& loaded(const std::string& name) {
  static std::map<std::string, Loaded> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    Loaded l;
    l.scenario = emma::load_scenario(EMMA_SOURCE_DIR "/scenarios/" + name + ".yaml");
    l.robot = emma::load_robot(l.scenario);
    l.planner = std::make_unique<emma::Planner>(*l.robot);
    it = cache.emplace(name, std::move(l)).first;
  }
  return it->second;
}

void report(benchmark::State& state, const emma::PlanResult& r) {
  const emma::StageTimes& t = r.times;
  state.counters["waypoints"] = static_cast<double>(r.path.size());
  state.counters["iterations"] = r.solver_iterations;
  state.counters["hit_cap"] = r.solver_hit_cap;
  state.counters["rounds"] = r.optimisation_rounds;
  state.counters["initial_ms"] = 1e3 * t.initial;
  state.counters["avoidance_ms"] = 1e3 * t.avoidance;
  state.counters["optimisation_ms"] = 1e3 * t.optimisation;
  state.counters["interpolation_ms"] = 1e3 * t.interpolation;
  state.counters["timing_ms"] = 1e3 * t.timing;
  state.counters["validation_ms"] = 1e3 * t.validation;
  state.counters["feasible"] = r.feasible;
  state.counters["final_cost"] = r.solver.final_cost;
  state.counters["gradient_norm"] = r.solver.gradient_norm;
  state.SetLabel(r.solver.stop_reason);
}

void BM_Plan(benchmark::State& state, const std::string& name) {
  Loaded& l = loaded(name);
  emma::PlanResult r;
  for (auto _ : state) {
    r = l.planner->plan(*l.scenario.task);
    benchmark::DoNotOptimize(r.path.data());
  }
  report(state, r);
}

struct Deviation {
  double largest = 0.0, mean = 0.0;  // m, over the whole new path
  double largest_held = 0.0;         // m, over the waypoints the replan held (beyond its re-join stretch)
};

// Distance (m) from the EE waypoints of `path` to the EE polyline of `previous`: how far a replan moves the
// path the robot was following.
Deviation ee_deviation(const emma::Path& path, const emma::Path& previous) {
  Deviation out;
  double sum = 0.0;
  for (const emma::Waypoint& w : path) {
    const double nearest = emma::bench::nearest_on_ee_polyline(w.ee.translation(), previous).distance;
    out.largest = std::max(out.largest, nearest);
    if (w.flags & emma::kWaypointHeld) out.largest_held = std::max(out.largest_held, nearest);
    sum += nearest;
  }
  out.mean = path.empty() ? 0.0 : sum / static_cast<double>(path.size());
  return out;
}

// Largest distance (m) of a fixed-pose waypoint's EE from its window's pose (Eq. 13: 0).
double fixed_pose_error(const emma::Path& path, const emma::PlanTask& task) {
  double largest = 0.0;
  for (const emma::Waypoint& w : path) {
    if (!(w.flags & emma::kWaypointFixed)) continue;
    double nearest = HUGE_VAL;
    for (const emma::FixedPoseWindow& f : task.fixed_poses)
      nearest = std::min(nearest, (f.pose.translation() - w.ee.translation()).norm());
    largest = std::max(largest, nearest);
  }
  return largest;
}

void BM_Replan(benchmark::State& state, const std::string& name) {
  Loaded& l = loaded(name);
  const emma::PlanResult first = l.planner->plan(*l.scenario.task, false);
  const emma::Waypoint& now = first.path[first.path.size() / 4];
  emma::RobotState drifted{now.base, now.q};
  drifted.base.y += 0.05;
  emma::PlanResult r;
  for (auto _ : state) {
    r = l.planner->replan(*l.scenario.task, first.path, drifted);
    benchmark::DoNotOptimize(r.path.data());
  }
  report(state, r);
  const Deviation moved = ee_deviation(r.path, first.path);
  state.counters["ee_moved_max_mm"] = 1e3 * moved.largest;
  state.counters["ee_moved_mean_mm"] = 1e3 * moved.mean;
  state.counters["ee_moved_held_max_mm"] = 1e3 * moved.largest_held;
  state.counters["fixed_pose_error_mm"] = 1e3 * fixed_pose_error(r.path, *l.scenario.task);
}

const char* const kScenarios[] = {"obstacle_aware_grasping", "grasping_during_locomotion",
                                  "inspection_during_locomotion", "payload_transport"};

const bool kRegistered = [] {
  for (const char* s : kScenarios) {
    benchmark::RegisterBenchmark((std::string("BM_Plan/") + s).c_str(), BM_Plan, std::string(s))
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((std::string("BM_Replan/") + s).c_str(), BM_Replan, std::string(s))
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
