// The execution loop of the isolated holistic control (paper Sec. III-D): the plant (a Plant plugin) runs at
// its own rate; at the control rate the loop measures, estimates the chassis twist, ticks the base controller
// (MPC on the planned base path) and the arm controller (F3B on the planned EE path) and logs the true state.
// Everything the loop uses is in the scenario's `execution:` section (docs/closed_loop.md).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "emma/controller.hpp"
#include "emma/kernel/parameters.hpp"
#include "emma/kernel/robot.hpp"
#include "emma/path.hpp"
#include "emma/plant.hpp"
#include "emma/sdk/errors.hpp"
#include "emma/sdk/export.hpp"

namespace emma {

class Planner;
struct PlanTask;

// The ablation's reference (Sec. V-C): the chassis swings its yaw in place, yaw(t) = yaw0 + A sin(2 pi t / T)
// with A = omega_max T / (2 pi), while the EE holds the pose of the arm posture at t = 0.
struct SwingReference {
  Pose2 base;
  std::vector<double> arm_posture;  // rad
  double omega_max = 0.2;           // rad/s, peak yaw rate
  double period = 10.0;             // s
  double duration = 15.0;           // s
  double step = 0.01;               // s between reference waypoints
};

// A fault injected on purpose (execution.faults; docs/closed_loop.md, "Faults"), to show what the loop does.
struct InjectedFault {
  enum class Kind {
    kSensorNan,         // a NaN in the base pose or the first encoder from `at` on
    kChassisStall,      // the chassis drive held at rest over [at, at + duration): blocked tracks, a pause
    kMocapDropout,      // no base pose from motion capture over [at, at + duration)
    kMeasurementBurst,  // every measurement of [at, at + duration) held back, then delivered at once
    kServoStuck,        // arm joint `joint` stops following its command from `at` on
  };
  enum class Signal { kBasePose, kJoints };
  Kind kind = Kind::kSensorNan;
  double at = 0.0;                    // s
  double duration = 0.0;              // s; stall, dropout and burst only
  Signal signal = Signal::kBasePose;  // sensor NaN only
  int joint = 0;                      // servo only, 0-based
  SourceLocation where;
};

// One configuration of a multi-run scenario (the ablation's F3B-P3, FB-P1, ...): which arm controller (and
// base controller, "none" for a whole-body one that drives the chassis itself), with which parameter
// overrides of the arm controller on top of the manifest's, and which faults.
struct ExecutionVariant {
  std::string name;
  std::string arm_controller;
  std::string base_controller = "base_mpc";
  std::vector<RawParameter> overrides;               // parameters of that controller instance
  std::optional<std::vector<InjectedFault>> faults;  // in place of the section's, when given
  SourceLocation where;
};

EMMA_API const char* fault_kind_name(InjectedFault::Kind kind);

struct ExecutionSettings {
  std::string plant = "plant";  // Plant instance of the manifest
  std::string base_controller =
      "base_mpc";                      // Controller instance on the chassis channel; "none" = stand still
  std::string arm_controller = "f3b";  // Controller instance on the arm channel (a whole-body one, which also
                                       // has the chassis channel, drives the chassis: base_controller none)
  double control_rate = 1000.0;        // Hz, controller ticks and log rate (a divisor of the plant rate)
  double settle = 2.0;                 // s run on after the reference ends
  double twist_window = 0.1;           // s, window of the twist estimated from measured poses
  bool twist_from_poses = false;       // true: estimate even when the plant reports a twist (IMU)
  double metrics_rate = 100.0;         // Hz, the EE signal the metrics differentiate
  double speed_floor = 0.05;           // m/s, kappa_max_speed_floor only where the EE is at least this fast
  double curvature_spacing = 0.005;    // m, chord of the resampled EE path kappa_max is measured on
  double collision_check_rate = 20.0;  // Hz, FCL checks along the executed run
  double position_tolerance = 0.02;    // m, EE error allowed over fixed-pose windows (task success)
  double orientation_tolerance = 0.05;  // rad
  bool swing = false;                   // reference: swing (below) instead of the planned path
  SwingReference swing_reference;
  std::vector<ExecutionVariant> variants;  // empty: one run with arm_controller
  std::vector<InjectedFault> faults;
  // What the loop does about a measurement that does not come (docs/closed_loop.md, "Faults"): it bridges the
  // gap (the base pose carried on with the measured twist, the joints with the command) up to this age, and
  // then stops.
  double measurement_timeout = 0.5;  // s
  // A servo fault is a joint that stands while commanded to move: over servo_window its commands ask for
  // more than servo_command of travel while its readings spread less than servo_still, for servo_still_time
  // in a row (docs/closed_loop.md, "Faults": the numbers from the paper suite's runs).
  double servo_window = 0.2;      // s
  double servo_command = 0.03;    // rad
  double servo_still = 0.002;     // rad
  double servo_still_time = 0.1;  // s
  // Replanning mid-run (Planner::replan, the warm start): when the measured chassis is farther than
  // replan_drift from the reference's base position, at most once per replan_interval, while the reference
  // has not ended. 0: never. Runs without a task (the swing) never replan.
  double replan_drift = 0.0;     // m
  double replan_interval = 1.0;  // s
  // The run's length limit: it may outlast the reference it starts from by at most max_overrun times that
  // reference's duration (replans move its end), plus settle; there it stops (RunResult says why).
  double max_overrun = 1.0;
  SourceLocation where, plant_where, base_where, arm_where;  // of the section and of the instance names
};

// What the loop did at a tick.
enum class LoopMode : std::uint8_t {
  kTrack,   // measured, controllers ticked
  kBridge,  // a measurement is missing or late: its last value carried on, controllers ticked
  kRest,    // arm and chassis commanded to rest: the run stops here
};

// One control tick of a run, as logged.
struct RunSample {
  double t = 0.0;
  Eigen::Isometry3d ee = Eigen::Isometry3d::Identity();            // true world_T_ee
  Eigen::Isometry3d ee_reference = Eigen::Isometry3d::Identity();  // reference world_T_ee at t
  Eigen::Isometry3d chassis = Eigen::Isometry3d::Identity();       // true world_T_chassis (z, roll, pitch)
  JointVector q;
  JointVector qdot_command;
  double v_command = 0.0, omega_command = 0.0;
  bool fixed = false;  // the reference is in a fixed-pose window (Eq. 13)
  LoopMode mode = LoopMode::kTrack;
  int fault = -1;  // index into RunResult::faults of the fault the loop is handling at this tick, -1 none
};

// A fault as the loop saw it: what it detected, when, and what it did about it.
struct FaultEvent {
  std::string kind;     // stale_base_pose, stale_measurements, measurement_timeout, servo_fault,
                        // controller_exception, controller_stop
  double t = 0.0;       // s, the tick it was detected
  long tick = 0;        // that tick's index
  double end_t = -1.0;  // s, the tick measurements were fresh again; -1: not over when the run ended
  std::string action;   // what the loop did
};

struct ControllerTiming {
  double mean = 0.0, max = 0.0;  // s per tick (solve_seconds); mean over ticks that reported time
  long ticks = 0;
};

// One replan of a run: the new reference, when feasible, replaced the old one at t; otherwise the run kept
// the old one.
struct ReplanEvent {
  double t = 0.0;             // s
  double drift = 0.0;         // m, the measured chassis's distance from the reference's base position
  double wall_seconds = 0.0;  // of Planner::replan (simulated time stands still meanwhile)
  int waypoints = 0;          // of the new path
  bool accepted = false;
  std::string reason;  // why it was not accepted: the plan's violations or the planner's error
  Path path;           // the reference from then on, timed on the run's clock, if accepted; else empty
};

// The longest a joint of a run stood while commanded to move (the servo watch's margin: a fault at
// ExecutionSettings::servo_still_time).
struct ServoStill {
  double seconds = 0.0;
  int joint = -1;  // 0-based, -1: none
  double t = 0.0;  // s, the tick it lasted to
};

struct RunResult {
  std::vector<RunSample> samples;
  Status status = Status::kOk;  // kOk: ran to the end; otherwise why it stopped
  std::string stop_reason;      // empty when it ran to the end
  double stop_time = -1.0;      // s, -1 when it did not stop early
  long ik_warnings = 0;         // arm ticks that kept the last q_des (kNotConverged)
  ControllerTiming base_timing, arm_timing;
  std::vector<ReplanEvent> replans;
  std::vector<FaultEvent> faults;
  ServoStill servo_still;
  double wall_seconds = 0.0;
};

// What a run replans with (ExecutionSettings::replan_drift): the planner and the task the reference was
// planned from.
struct Replanning {
  Planner& planner;
  const PlanTask& task;
};

// Checks, before any long work, that the section's instances exist in the robot with the right kind and
// channel (plant, base and arm controllers, every variant's) and that no run has two controllers on the
// chassis (a whole-body arm controller beside a base controller); throws ConfigError at the offending field.
EMMA_API void check_execution(const ExecutionSettings& settings, const Robot& robot);

// A timed reference that holds the EE, at the pose the arm `posture` gives at base_at(times[0]), while the
// chassis follows base_at(t) (every waypoint fixed, Eq. 13). The joints come from the manifest's first
// IkSolver, each seeded by the previous waypoint's, so the joint path is continuous. Throws Error naming
// `what` and the time where the pose cannot be held.
EMMA_API Path held_ee_path(const Robot& robot, const std::vector<double>& posture,
                           const std::vector<double>& times, const std::function<Pose2(double)>& base_at,
                           const std::string& what);

// The timed reference the run tracks when `swing` is set: held_ee_path along the swing.
EMMA_API Path swing_reference_path(const Robot& robot, const SwingReference& swing);

// Runs plant and controllers closed loop on `reference` (timed, t from 0) with the arm controller
// `arm_controller`. `progress`, when given, is called about once per simulated second with (t, duration).
// With `replanning` and settings.replan_drift > 0 the run replans when the chassis drifts (ReplanEvent);
// the run then lasts until the last reference ends, plus the settle time, but at most its length limit
// (ExecutionSettings::max_overrun), where it stops with status kNotConverged.
// Throws Error for missing or wrong-kind instances (naming them and the manifest) and for a reference that
// lasts, with the settle time, longer than a run may (kMaxRunSeconds); never throws mid-run.
EMMA_API RunResult run_closed_loop(const Robot& robot, const Path& reference,
                                   const ExecutionSettings& settings, const std::string& arm_controller,
                                   std::uint64_t seed,
                                   const std::function<void(double, double)>& progress = {},
                                   const Replanning* replanning = nullptr);

}  // namespace emma
