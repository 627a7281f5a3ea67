// The loop's servo watch (docs/closed_loop.md, "Faults"): a joint that stands while it is commanded to move.
// Over the last servo_window its commands ask for more than servo_command of travel (clipped to the joint's
// URDF speed limit, and not counting a command that pushes a joint standing at its position limit outwards)
// while its readings spread less than servo_still; for servo_still_time in a row, the joint no longer follows
// its command. A healthy joint behind dead time, servo lag and an acceleration limit moves late, or less
// than asked when its controller chatters, but it moves.
#pragma once

#include <vector>

#include "emma/kernel/execution.hpp"
#include "emma/sdk/robot_model.hpp"

namespace emma::loop {

class ServoWatch {
 public:
  ServoWatch(const ExecutionSettings& settings, const RobotModel& model, double dt);

  // Feeds the joints measured at time t and the joint velocities commanded the tick before; returns the
  // joint whose servo failed (the travel its commands asked for over the window into `commanded`), or -1.
  // A stale or non-finite reading starts the watch afresh.
  int update(double t, const JointVector& q, const JointVector& last_command, bool fresh, double& commanded);
  // Forget the history (after a gap in the measurements).
  void clear() { count_ = 0; }
  // The longest any joint stood while commanded, over the run so far: the detector's margin.
  const ServoStill& longest() const { return longest_; }

 private:
  // Whether joint j's readings over the window spread less than servo_still.
  bool stands(int j) const;
  double dt_, command_threshold_, still_threshold_;
  int window_, patience_;
  JointVector lower_, upper_, speed_limit_;
  // Rings of window_ + 1 entries, sized once: the readings, and the commanded steps (rad; step_[i] is the
  // one that moved q_[i - 1] to q_[i]).
  std::vector<JointVector> q_, step_;
  JointVector commanded_sum_;  // rad, over the window
  std::vector<int> still_;     // ticks in a row standing while commanded, per joint
  int next_ = 0, count_ = 0;
  ServoStill longest_;
};

}  // namespace emma::loop
