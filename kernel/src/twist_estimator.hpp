// The execution loop's chassis twist estimate from measured poses (execution.cpp, `twist_from: poses`).
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "emma/types.hpp"

namespace emma {

// The chassis twist from the measured poses: the least-squares slope of position and of rotation over the
// last `window` poses (a first-order Savitzky-Golay differentiator). Differencing successive motion-capture
// poses and low-pass filtering the result lets through most of the noise the difference creates (0.5 mm of
// noise at 1 kHz is 0.7 m/s per difference); the windowed slope has sqrt(12 / N^3) / h of it for a lag of
// half the window. Rotations enter as rotation vectors relative to the newest pose (small over a window).
class TwistEstimator {
 public:
  TwistEstimator(int window, double dt) : dt_(dt), poses_(static_cast<std::size_t>(std::max(2, window))) {}

  void add(const Eigen::Isometry3d& pose) {
    poses_[next_] = pose;
    next_ = (next_ + 1) % poses_.size();
    count_ = std::min(count_ + 1, poses_.size());
  }

  void clear() { next_ = count_ = 0; }

  Twist twist() const {
    Twist out = Twist::Zero();
    if (count_ < 2) return out;
    const std::size_t n = count_, size = poses_.size();
    const Eigen::Isometry3d& newest = poses_[(next_ + size - 1) % size];
    const double mean_k = 0.5 * static_cast<double>(n - 1);
    double denominator = 0.0;
    Twist numerator = Twist::Zero();
    for (std::size_t k = 0; k < n; ++k) {  // k = 0 oldest .. n - 1 newest
      const Eigen::Isometry3d& pose = poses_[(next_ + size - n + k) % size];
      const Eigen::Matrix3d relative = pose.linear() * newest.linear().transpose();
      Twist x;
      x.head<3>() = pose.translation() - newest.translation();
      x.tail<3>() = 0.5 * Eigen::Vector3d(relative(2, 1) - relative(1, 2), relative(0, 2) - relative(2, 0),
                                          relative(1, 0) - relative(0, 1));
      const double c = static_cast<double>(k) - mean_k;
      numerator += c * x;
      denominator += c * c;
    }
    return numerator / (denominator * dt_);
  }

 private:
  double dt_;
  std::vector<Eigen::Isometry3d> poses_;  // ring buffer, sized once
  std::size_t next_ = 0, count_ = 0;
};

}  // namespace emma
