// Running a suite's runs (all of them, or a shard's) on worker threads, each run writing its folder
// DIR/runs/ID/ (metrics.json; for a first trial or a variant also trajectory.csv, replans.csv and figures).
// The runs that share a plan (one entry, method and speed) are one task: planned once by a Planner of its
// own (a Planner serves one thread), then run in suite order. Robots and collision validators are shared
// across threads: plugin instances are immutable, their scratch in per-call workspaces.
#pragma once

#include <string>
#include <vector>

#include "eval_outcome.hpp"
#include "eval_suite.hpp"
#include "figure_format.hpp"

namespace emma::cli {

// The outcomes of `runs` in their order, whatever the order they finished in: the same for any `jobs`.
// First trials and variants also write their figures in `format`.
std::vector<Outcome> execute_runs(const std::vector<Prepared>& prepared, const std::vector<SuiteRun>& runs,
                                  const std::string& output, int jobs, FigureFormat format);

}  // namespace emma::cli
