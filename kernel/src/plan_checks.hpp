// Planner stage 5's checks of a planned path: its constraint report (Eq. 12's inequalities, Eq. 13's fixed
// poses, the joint path against the EE path, speeds, accelerations, sideways base steps) and, with the FCL
// validation, what is violated: contact first, then each body part's worst clearance shortfall.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "emma/constraint.hpp"
#include "emma/kernel/planner.hpp"

namespace emma {

// The manifest's inequality constraints (h <= 0) by instance name.
using Inequalities = std::vector<std::pair<std::string, const Constraint*>>;

// Fills r.constraints, r.violations and r.feasible from r.path, r.validation, r.avoidance, r.solver and
// r.interpolation.
void check_plan(PlanResult& r, const PlanTask& task, const RobotModel& model, const Inequalities& inequalities,
                const Clearances& clearances);

}  // namespace emma
