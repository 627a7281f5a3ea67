#include "execution_servo_watch.hpp"

#include <algorithm>
#include <cmath>

namespace emma::loop {

ServoWatch::ServoWatch(const ExecutionSettings& settings, const RobotModel& model, double dt)
    : dt_(dt),
      command_threshold_(settings.servo_command),
      still_threshold_(settings.servo_still),
      window_(std::max(1, static_cast<int>(std::lround(settings.servo_window / dt)))),
      patience_(std::max(1, static_cast<int>(std::lround(settings.servo_still_time / dt)))),
      lower_(model.lower_limits()),
      upper_(model.upper_limits()),
      speed_limit_(model.velocity_limits()),
      q_(static_cast<std::size_t>(window_ + 1), JointVector::Zero(model.dof())),
      step_(static_cast<std::size_t>(window_ + 1), JointVector::Zero(model.dof())),
      commanded_sum_(JointVector::Zero(model.dof())),
      still_(static_cast<std::size_t>(model.dof()), 0) {
  for (int j = 0; j < speed_limit_.size(); ++j)  // 0: the URDF gives none
    if (!(speed_limit_[j] > 0.0)) speed_limit_[j] = HUGE_VAL;
}

// Newest reading first: a joint that moves leaves the band within a few readings, so the scan is short.
bool ServoWatch::stands(int j) const {
  const int size = window_ + 1;
  double low = HUGE_VAL, high = -HUGE_VAL;
  for (int i = 1; i <= size; ++i) {
    const double reading = q_[(next_ + size - i) % size][j];
    low = std::min(low, reading);
    high = std::max(high, reading);
    if (high - low >= still_threshold_) return false;
  }
  return true;
}

int ServoWatch::update(double t, const JointVector& q, const JointVector& last_command, bool fresh,
                       double& commanded) {
  if (!fresh || !q.allFinite() || !last_command.allFinite()) {
    clear();
    return -1;
  }
  const int size = window_ + 1, dof = static_cast<int>(q.size());
  if (count_ == 0) {
    commanded_sum_.setZero();
    std::fill(still_.begin(), still_.end(), 0);
  }
  // The step the last command asked of each joint from the previous reading: what the servo can do (its
  // speed limit; nothing beyond a position limit the joint stands at).
  const JointVector& previous = q_[(next_ + size - 1) % size];
  JointVector& step = step_[next_];
  for (int j = 0; j < dof; ++j) {
    double v = std::clamp(last_command[j], -speed_limit_[j], speed_limit_[j]);
    if ((v > 0.0 && previous[j] >= upper_[j] - still_threshold_) ||
        (v < 0.0 && previous[j] <= lower_[j] + still_threshold_))
      v = 0.0;
    step[j] = count_ > 0 ? v * dt_ : 0.0;
  }
  // The window holds window_ steps: the one into the entry that becomes the oldest leaves it.
  if (count_ == size) commanded_sum_ -= step_[(next_ + 1) % size];
  commanded_sum_ += step;
  q_[next_] = q;
  next_ = (next_ + 1) % size;
  count_ = std::min(count_ + 1, size);
  if (count_ < size) return -1;
  int failed = -1;
  for (int j = 0; j < dof; ++j) {
    const bool standing = std::abs(commanded_sum_[j]) > command_threshold_ && stands(j);
    still_[j] = standing ? still_[j] + 1 : 0;
    if (still_[j] * dt_ > longest_.seconds) longest_ = {still_[j] * dt_, j, t};
    if (still_[j] >= patience_ && failed < 0) {
      failed = j;
      commanded = commanded_sum_[j];
    }
  }
  return failed;
}

}  // namespace emma::loop
