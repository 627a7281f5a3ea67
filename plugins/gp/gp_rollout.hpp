// gp's prediction model: the chassis as a unicycle (the heading at each step's middle) and the arm's joints
// integrated, rolled out along the nominal inputs [qdot; v; omega] per step, with the chassis' sensitivity
// d [x, y, yaw]_k / d u that condenses the states out of the QP.
#pragma once

#include <cmath>

#include "emma/types.hpp"
#include "gp_workspace.hpp"

namespace emma::gp {

// The nominal roll-out of w.nominal from the measured state (n joints, `horizon` steps of dt) into w.base,
// w.q and w.sensitivity.
inline void roll_out(const Pose2& start, const JointVector& q0, int n, int horizon, double dt,
                     GpWorkspace& w) {
  const int m = n + 2;
  w.base[0] = start;
  w.q[0] = q0;
  w.sensitivity[0].setZero();
  for (int k = 0; k < horizon; ++k) {
    const double v = w.nominal[k * m + n], omega = w.nominal[k * m + n + 1];
    const double heading = w.base[k].yaw + 0.5 * dt * omega;
    const double c = std::cos(heading), s = std::sin(heading);
    w.base[k + 1] = Pose2{w.base[k].x + dt * v * c, w.base[k].y + dt * v * s, w.base[k].yaw + dt * omega};
    w.q[k + 1] = w.q[k] + dt * w.nominal.segment(k * m, n);
    // S_k+1 = A S_k + B e_k with A = [1 0 -dt v s; 0 1 dt v c; 0 0 1].
    Sensitivity& next = w.sensitivity[k + 1];
    next = w.sensitivity[k];
    next.row(0) -= dt * v * s * w.sensitivity[k].row(2);
    next.row(1) += dt * v * c * w.sensitivity[k].row(2);
    next(0, k * m + n) += dt * c;
    next(1, k * m + n) += dt * s;
    next(0, k * m + n + 1) -= 0.5 * dt * dt * v * s;
    next(1, k * m + n + 1) += 0.5 * dt * dt * v * c;
    next(2, k * m + n + 1) += dt;
  }
}

// The chassis at a predicted planar pose: the measured pose moved and turned about the world's vertical (the
// measured tilt is kept over the horizon).
inline Eigen::Isometry3d predicted_chassis(const Eigen::Isometry3d& measured, const Pose2& start,
                                           const Pose2& at) {
  Eigen::Isometry3d t = measured;
  t.linear() =
      Eigen::AngleAxisd(at.yaw - start.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * measured.linear();
  t.translation() += Eigen::Vector3d(at.x - start.x, at.y - start.y, 0.0);
  return t;
}

}  // namespace emma::gp
