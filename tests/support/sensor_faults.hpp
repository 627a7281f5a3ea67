// The four sensor faults the controller tests feed: a NaN base pose, a NaN encoder, an infinite chassis yaw
// rate, a NaN joint speed.
#pragma once

#include <cmath>

#include "emma/controller.hpp"

namespace emma::test_support {

constexpr int kSensorFaults = 4;

// `healthy` with fault `which` (0 .. kSensorFaults - 1) injected, one tick later.
inline ControllerInput with_sensor_fault(ControllerInput healthy, int which) {
  healthy.t += 0.001;
  const double nan = std::nan("");
  if (which == 0) healthy.world_T_chassis.translation().x() = nan;
  if (which == 1) healthy.q[3] = nan;
  if (which == 2) healthy.chassis_twist[5] = INFINITY;
  if (which == 3) healthy.qdot[0] = nan;
  return healthy;
}

}  // namespace emma::test_support
