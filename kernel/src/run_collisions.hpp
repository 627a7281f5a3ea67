// The collision verdict of an executed run at every control tick (docs/closed_loop.md, "Collisions along a
// run"), for the cost of FCL at collision_check_rate plus the ticks a motion bound cannot clear.
#pragma once

#include <vector>

#include "emma/kernel/collision_validator.hpp"
#include "emma/kernel/execution.hpp"

namespace emma {

struct RunValidation {
  PathValidation validation;  // indices are ticks of the run
  long states_checked = 0;    // FCL checks made (the sampled ticks twice: exactly, then with a bound)
};

// Checks every `stride`-th tick (and the last) with FCL; between two checked ticks a and b, tick k is at
// least max(c_a - D(a, k), c_b - D(b, k)) from the world per body part, D the farthest any point of the part
// moved (per link |dp| + |dR x| over its geometry's radius). Ticks whose bound falls below the part's
// clearance or the run's minimum so far are checked too, so collision, clearance and minimum hold for every
// tick.
RunValidation validate_every_tick(const CollisionValidator& validator, const std::vector<RunSample>& samples,
                                  int stride);

}  // namespace emma
