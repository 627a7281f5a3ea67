// Planner stage 5: the timing of a path at the task's speed and acceleration limits (paper Eq. 9 needs the
// time between waypoints: docs/paper_notes.md, item 14).
#pragma once

#include "emma/kernel/planner.hpp"

namespace emma {

// The angle of the rotation from a to b, rad.
double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

// Sets every waypoint's t from 0 (see path_timing.cpp for the rules). `entry`: the robot's velocities
// before the path (zero for a plan); `first_nominal`: whether the first segment is a nominal step of the
// task (false for a replan, whose first segment starts wherever the robot is).
void time_path(Path& path, const PlanTask& task, const JointVector& velocity_limits, double dt_nominal,
               const RobotState& entry, bool first_nominal);

}  // namespace emma
