// Replanning mid-run (ExecutionSettings::replan_drift, docs/closed_loop.md "Replanning"): the reference the
// loop tracks, and the replan that replaces it when the measured chassis drifts from it.
#pragma once

#include <algorithm>
#include <cmath>

#include "emma/kernel/execution.hpp"
#include "emma/sdk/reference.hpp"
#include "execution_channels.hpp"

namespace emma::loop {

// The reference the controllers track: the given one, then each accepted replan (kept alive here, as
// Controller::reset() and switch_reference() require), sampled at the tick's time.
struct ReferenceTrack {
  ReferenceTrack(const Path& reference, double settle, double limit)
      : active(reference),
        path(view(active)),
        duration(active.back().t + settle),
        settle(settle),
        limit(limit) {}
  Path active;
  Path retired;  // the reference before the last replan: the controllers view it until they have switched
  PathView path;
  ReferenceCursor cursor;
  ReferenceSample sample;  // at the tick's time
  double duration;         // s, the run lasts until the active reference ends, plus the settle time
  double settle;
  double limit;  // s, where the run stops whatever its reference (ExecutionSettings::max_overrun)
  std::size_t samples(double dt) const {  // the run's log at most
    return static_cast<std::size_t>(std::floor(std::min(duration, limit) / dt + 1e-9)) + 1;
  }
};

class Replanner {
 public:
  // `replanning` may be null (a run without a task): then it never replans.
  Replanner(const Replanning* replanning, const ExecutionSettings& settings, const RobotModel& model);

  // Replans from the measured `input` when it is due: the measured chassis farther than replan_drift from
  // the reference, at most once per replan_interval, before the reference ends, on a finite measurement
  // (`measurement_ok`). Logs the replan into result.replans; an accepted one becomes track's reference and
  // both controllers switch to it. False when the run must stop: a controller rejected the new reference
  // (result says why).
  bool maybe_replan(const ControllerInput& input, bool measurement_ok, ReferenceTrack& track,
                    Controllers& controllers, double dt, RunResult& result);

 private:
  const Replanning* replanning_;
  const ExecutionSettings& settings_;
  const RobotModel& model_;
  bool enabled_;
  double last_replan_ = -HUGE_VAL;
};

}  // namespace emma::loop
