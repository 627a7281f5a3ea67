#include "execution_servo_watch.hpp"

#include <algorithm>
#include <cmath>

namespace emma::loop {

ServoWatch::ServoWatch(const ExecutionSettings& settings, double dt, int dof)
    : dt_(dt),
      threshold_(settings.servo_error_threshold),
      window_(std::max(1, static_cast<int>(std::lround(settings.servo_window / dt)))),
      patience_(std::max(1, static_cast<int>(std::lround(settings.servo_error_time / dt)))),
      q_(static_cast<std::size_t>(window_ + 1), JointVector::Zero(dof)),
      commanded_(static_cast<std::size_t>(window_ + 1), JointVector::Zero(dof)),
      commanded_sum_(JointVector::Zero(dof)),
      above_(static_cast<std::size_t>(dof), 0) {}

int ServoWatch::update(const JointVector& q, const JointVector& last_command, bool fresh, double& error) {
  if (!fresh || !q.allFinite() || !last_command.allFinite()) {
    clear();
    return -1;
  }
  const int size = window_ + 1;
  if (count_ == 0) {
    commanded_sum_.setZero(q.size());
    std::fill(above_.begin(), above_.end(), 0);
  }
  // commanded_[i] moved the joints from q_[i - 1] to q_[i]; the window holds window_ such steps, so the
  // step into the entry that becomes the oldest leaves it.
  if (count_ == size) commanded_sum_ -= commanded_[(next_ + 1) % size] * dt_;
  q_[next_] = q;
  commanded_[next_] = last_command;
  if (count_ > 0) commanded_sum_ += last_command * dt_;
  next_ = (next_ + 1) % size;
  count_ = std::min(count_ + 1, size);
  if (count_ < size) return -1;
  const JointVector& start = q_[next_ % size];  // the oldest now
  int failed = -1;
  for (int j = 0; j < q.size(); ++j) {
    // Not following: off by the threshold, and less than half the commanded travel made (a healthy joint
    // lags a fast command, and its speed shaping a sharp one, but makes most of the way).
    const double travel = q[j] - start[j], e = commanded_sum_[j] - travel;
    const bool lost = std::abs(e) > threshold_ && std::abs(travel) < 0.5 * std::abs(commanded_sum_[j]);
    above_[j] = lost ? above_[j] + 1 : 0;
    if (above_[j] >= patience_ && failed < 0) {
      failed = j;
      error = e;
    }
  }
  return failed;
}

}  // namespace emma::loop
