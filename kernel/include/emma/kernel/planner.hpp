// The EMMa planner pipeline (paper Sec. III, Fig. 2), on the plugins a manifest names:
//   1. initial path: the task's base path and uniform arm posture, EE by FK; fixed-pose windows (Eq. 13);
//   2. Algorithm 1: every analytic IK branch per waypoint, envelope points on the distance field with the
//      Table I clearances; unsafe waypoints are marked for the obstacle terms, partly safe ones take the
//      branch whose elbow midline n_k best follows the field gradient n_o;
//   3. the coordinated optimisation of Eq. (1)/(a) over [EE SE(3) | base SE(2)] with the manifest's costs and
//      weights, by the manifest's Solver; 2 and 3 repeat while Algorithm 1 marks new waypoints;
//   4. the joint path derived by Algorithm 1 on the optimised poses, then Algorithm 2 (the Interpolator);
//   5. timing at the speed limits, FCL validation against the world, and the constraint checks.
// plan() starts from the task; replan() is the warm start of a running robot.
#pragma once

#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "emma/interpolator.hpp"
#include "emma/kernel/collision_validator.hpp"
#include "emma/kernel/robot.hpp"
#include "emma/kernel/task.hpp"
#include "emma/solver.hpp"

namespace emma {

struct PlannerOptions {
  // Instance names in the manifest.
  std::string ik = "ik";                      // analytic IkSolver (all branches)
  std::string envelope = "envelope";          // CollisionEnvelope
  std::string field = "field";                // DistanceField (optional: without it, no obstacle avoidance)
  std::string interpolator = "interpolator";  // Interpolator (optional)
  int avoidance_rounds = 3;                   // Algorithm 1 + optimisation rounds at most
  // A replan moves only its re-join stretch: the waypoints of the previous path less than this far ahead of
  // the robot (s, along the previous path's timing). Beyond it the path is held where it was (a trust
  // region of radius 0); HUGE_VAL frees the whole path (a world that changed ahead).
  double replan_rejoin_s = 2.0;
};

struct StageTimes {  // seconds
  double initial = 0, avoidance = 0, optimisation = 0, joints = 0, interpolation = 0, timing = 0,
         validation = 0, total = 0;
};

struct TermCost {
  std::string name;
  double weight = 0.0;
  int waypoints = 0;                  // residual blocks of the term
  double initial = 0.0, final = 0.0;  // sum of e^T Omega e
};

struct AvoidanceCounts {       // Algorithm 1 on the final path
  int all_safe = 0;            // every branch safe (Lines 12-13)
  int partly_safe = 0;         // best branch chosen (Lines 14-15)
  int unsafe = 0;              // no safe branch (Lines 9-11)
  int unreachable = 0;         // no IK solution at all
  int first_unreachable = -1;  // its waypoint index
  int marked = 0;              // waypoints carrying the obstacle terms
  int newly_marked = 0;        // of those, marked by this pass
};

struct ConstraintReport {
  // Max over waypoints and the manifest's inequality constraints of h (<= 0 holds; Eq. 12: D^2 - eps_ew^2).
  double max_inequality = -HUGE_VAL;
  std::string max_inequality_name;
  int max_inequality_at = -1;           // its waypoint
  double max_fixed_position_error = 0;  // m, over fixed-pose waypoints (Eq. 13)
  double max_fixed_rotation_error = 0;  // rad
  double max_ee_consistency_error = 0;  // |EE - FK(base, q)| over the path, m (joint path consistency)
  double max_joint_step = 0.0;          // rad between adjacent waypoints, any joint
  double max_joint_speed_ratio = 0.0;   // max |dq/dt| / limit
  double max_base_speed = 0.0;          // m/s
  double max_ee_speed = 0.0;            // m/s, world frame
  double max_ee_acceleration = 0.0;     // m/s^2, velocity change between segments over their midpoints' time
  double max_base_acceleration = 0.0;   // m/s^2, the same for the base
  double max_base_sideways = 0.0;       // m, largest sideways base step (a tracked chassis drives none)
  double base_sideways_total = 0.0;     // m, summed over the path
  int joint_limit_violations = 0;
};

struct PlanResult {
  Path initial_path;
  Path optimised_path;  // after the optimisation and the final Algorithm 1 pass, before Algorithm 2
  Path path;
  bool feasible = false;                // collision-free with clearances, every constraint met
  std::vector<std::string> violations;  // what is violated when not feasible
  bool validated = false;               // FCL ran: the robot has a world and validation was asked for
  PathValidation initial_validation;    // FCL on the initial path (with its uniform posture)
  PathValidation validation;            // FCL on the planned path
  SolverReport solver;                  // the last optimisation round
  std::string solver_name;
  int optimisation_rounds = 0;
  int solver_iterations = 0;    // over all rounds
  bool solver_hit_cap = false;  // some round stopped at the solver's iteration cap, not converged
  std::vector<TermCost> terms;
  AvoidanceCounts avoidance;
  InterpolationReport interpolation;
  ConstraintReport constraints;
  StageTimes times;
  double dt_nominal = 0.0;  // s, step / v_max, the t of Eq. (9)
};

// The state of a running robot a replan starts from.
struct RobotState {
  Pose2 base;
  JointVector q;  // rad
  // World-frame velocities (m/s) the new path's timing starts from: its first segment changes them within
  // the task's acceleration limits when it is faster (otherwise it starts at its own speed and the
  // controllers brake). Zero: the path starts at rest.
  Eigen::Vector2d base_velocity = Eigen::Vector2d::Zero();
  Eigen::Vector3d ee_velocity = Eigen::Vector3d::Zero();
};

// One planner per thread: it owns the IK and envelope scratch it plans with.
class EMMA_API Planner {
 public:
  // Finds the instances (throws emma::Error naming a missing one). The robot (and its world) must outlive
  // the planner.
  explicit Planner(const Robot& robot, PlannerOptions options = {});
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  // Throws ConfigError when the task does not fit the robot: the posture's size, the solver's name, a
  // fixed pose out of reach (the manifest's inequality constraints, Eq. 12) from every initial base waypoint,
  // an initial base path through an obstacle of the world. Cheap: run it before any long work.
  void check(const PlanTask& task) const;

  // Checks the task as check() does, then plans it.
  PlanResult plan(const PlanTask& task, bool validate = true);

  // The task alone as a timed reference, for methods that plan for themselves (the paper's baselines): the
  // initial path of plan()'s stage 1 (initial base path, uniform posture, EE by FK, the fixed poses over
  // their windows) timed as plan() times its result. No optimisation, no Algorithm 1 or 2.
  Path task_path(const PlanTask& task) const;

  // Warm start (the execution loop, when the robot drifts from the path or the world changes): waypoint 0
  // is the robot's current base pose and joints (EE by FK, held), followed by the waypoints of `previous`
  // from the first the robot has not passed (found along the path from its start: pass the part not yet
  // travelled, or all of it); it optimises from the previous solution (its Algorithm 2 insertions dropped
  // and re-derived). Every fixed-pose waypoint ahead and the goal stay. The new path is timed from t = 0
  // at the robot's state, starting at its velocities; its first segment (from wherever the robot is to the
  // next waypoint) is not a nominal step and takes the speed limits only. Only the re-join stretch moves
  // (PlannerOptions::replan_rejoin_s); the waypoints held beyond it carry kWaypointHeld in the result. Throws
  // Error when the robot is at the path's end.
  PlanResult replan(const PlanTask& task, const Path& previous, const RobotState& now, bool validate = true);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace emma
