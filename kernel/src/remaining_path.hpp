// Where a replan continues along the reference the loop tracks (Replanner, execution_replan.cpp).
#pragma once

#include "emma/path.hpp"

namespace emma::loop {

// The part of `path` a replan continues: from the waypoint nearest the measured chassis, walking back from
// the reference's segment end (the chassis lags its reference, or leads it a little), to the end.
// Planner::replan then finds along it the first waypoint the chassis has not passed. The walk stops at
// waypoint 1 unless waypoint 0 is a fixed pose: waypoint 0 is where the robot stood when the path was
// planned, and a chassis pushed sideways is often nearest it; going back there takes the EE out of a window.
// `segment` is the reference's segment at the replan's time; `base` the measured chassis.
Path remaining_path(const Path& path, int segment, const Pose2& base);

}  // namespace emma::loop
