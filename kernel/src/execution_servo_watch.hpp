// The loop's servo watch (docs/closed_loop.md, "Faults"): a joint whose measured travel over the last
// servo_window differs from the travel its commands asked for by more than servo_error_threshold, and is less
// than half of it, for servo_error_time in a row, no longer follows its command. A healthy joint lags a fast
// command (dead time, servo lag, speed shaping) but makes most of the way; a stuck joint's error grows with
// the command the controller piles on.
#pragma once

#include <vector>

#include "emma/kernel/execution.hpp"

namespace emma::loop {

class ServoWatch {
 public:
  ServoWatch(const ExecutionSettings& settings, double dt, int dof);

  // Feeds the joints measured this tick and the joint velocities commanded the tick before; returns the
  // joint whose servo failed (its tracking error into `error`), or -1. Skips non-finite or bridged joints.
  int update(const JointVector& q, const JointVector& last_command, bool fresh, double& error);
  // Forget the history (after a gap in the measurements).
  void clear() { count_ = 0; }

 private:
  double dt_, threshold_;
  int window_, patience_;
  std::vector<JointVector> q_, commanded_;  // rings of window_ + 1 entries, sized once
  JointVector commanded_sum_;               // rad, over the window
  std::vector<int> above_;                  // ticks in a row beyond the threshold, per joint
  int next_ = 0, count_ = 0;
};

}  // namespace emma::loop
