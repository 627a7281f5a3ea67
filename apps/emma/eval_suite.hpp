// A suite as `emma eval` runs it: every (entry, method) loaded and checked before anything runs, and the
// flat list of its closed-loop runs in suite order, each with its stable id. The id is the run's folder under
// DIR/runs/ (ENTRY/METHOD[/VARIANT][/v_V][/trial_K], the label, method and variant as slugs): it is made of
// what defines the run (entry, method, variant, speed, trial) and nothing else, so it decides the run's shard
// and keys its record; the seed comes from it too (the scenario's seed + the trial, as it always has).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "emma/kernel/collision_validator.hpp"
#include "emma/kernel/execution.hpp"
#include "emma/kernel/robot.hpp"
#include "emma/kernel/scenario.hpp"
#include "emma/kernel/suite.hpp"

namespace emma::cli {

// A (suite entry, method) pair, loaded and checked.
struct Prepared {
  const SuiteEntry* entry = nullptr;
  const SuiteMethod* method = nullptr;
  Scenario scenario;
  std::unique_ptr<Robot> robot;
  std::unique_ptr<CollisionValidator> validator;  // null without a world; shared by the pair's runs
  ExecutionSettings settings;
  std::string label;  // the entry's row name
};

// One closed-loop run of the suite.
struct SuiteRun {
  std::string id;
  std::size_t prepared = 0;  // index into the prepared pairs
  int variant = -1;          // an ablation's: index into settings.variants; -1 otherwise
  double v_max = 0.0;        // m/s, the task's base speed limit (0 for a swing)
  int trial = 0;
  std::uint64_t seed = 0;  // the plant's
};

// The suite file for --suite: a file, or a name in scenarios/suites/ here or in the source tree.
std::string find_suite(const std::string& name);

// Loads every (entry, method) and checks it: scenario, robot, controllers, task. Collects every problem into
// one Error. `sets` are --set overrides for every method's robot.
// `plant`: the plant instance every run takes (--plant), empty for the scenarios' own.
std::vector<Prepared> prepare(const Suite& suite, const std::vector<std::string>& sets,
                              const std::string& plant);

// Every run of the prepared pairs, in suite order. Throws Error when two runs would have the same id (two
// labels or names with the same slug).
std::vector<SuiteRun> suite_runs(const std::vector<Prepared>& prepared);

// The lower-case alphanumeric form of `s`, '_' for anything else: a folder name.
std::string slug(const std::string& s);

}  // namespace emma::cli
