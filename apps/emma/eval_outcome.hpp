// One closed-loop run of `emma eval`, as the tables and the reproduction report read it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "emma/kernel/metrics.hpp"
#include "emma/kernel/suite.hpp"

namespace emma::cli {

// One closed-loop run's outcome, for the tables.
struct Outcome {
  std::string id;  // the run's stable id (eval_suite.hpp)
  std::string entry, method, variant;
  SuiteTable table = SuiteTable::kSimulation;
  double v_max = 0.0;
  int trial = 0;
  std::uint64_t seed = 0;
  bool plan_feasible = true;
  RunMetrics metrics;
  std::vector<std::string> failures;  // the plan's and the run's
  bool success() const { return failures.empty(); }
};

}  // namespace emma::cli
