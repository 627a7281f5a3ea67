// A scenario of scenarios/ planned and run closed loop with its execution section, as `emma run` does, and
// measured under FCL at the executed poses: what the closed-loop tests share.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "emma/kernel/metrics.hpp"
#include "emma/kernel/planner.hpp"
#include "emma/kernel/scenario.hpp"

namespace emma::testing_loop {

inline const std::string kScenarios = std::string(EMMA_SOURCE_DIR) + "/scenarios/";

struct PlannedRun {
  Scenario scenario;
  std::unique_ptr<Robot> robot;
  PlanResult plan;
  ExecutionSettings settings;
  RunResult run;
  RunMetrics metrics;
};

// Plans and runs a scenario; with `replan`, the run replans as its execution section says; `edit`, when
// given, changes the execution settings first.
inline PlannedRun plan_and_run(const std::string& file, bool replan = false,
                               const std::function<void(ExecutionSettings&)>& edit = {}) {
  PlannedRun r;
  r.scenario = load_scenario(kScenarios + file);
  r.robot = load_robot(r.scenario);
  Planner planner(*r.robot);
  r.plan = planner.plan(*r.scenario.task);
  r.settings = r.scenario.execution ? *r.scenario.execution : ExecutionSettings{};
  if (edit) edit(r.settings);
  const Replanning replanning{planner, *r.scenario.task};
  r.run = run_closed_loop(*r.robot, r.plan.path, r.settings, r.settings.arm_controller, r.scenario.seed, {},
                          replan ? &replanning : nullptr);
  const CollisionValidator validator(r.robot->model(), *r.robot->world(), r.robot->manifest().clearances);
  r.metrics = compute_metrics(r.run, r.settings, &validator);
  return r;
}

}  // namespace emma::testing_loop
