#include "emma/kernel/execution.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "emma/ik_solver.hpp"
#include "emma/kernel/reference.hpp"

namespace emma {
namespace {

template <class T>
const T& require_instance(const Robot& robot, const std::string& name, const char* field,
                          std::uint8_t channel) {
  const T* instance = robot.find<T>(name);
  if (instance == nullptr)
    throw Error(fmt::format("execution.{}: '{}' is not an enabled {} instance of {}", field, name,
                            kind_name(T::kKind), robot.manifest().file));
  if constexpr (std::is_same_v<T, Controller>) {
    if ((instance->channels() & channel) == 0)
      throw Error(fmt::format("execution.{}: controller '{}' does not drive the {}", field, name,
                              channel == kChannelBase ? "chassis" : "arm"));
  }
  return *instance;
}

void accumulate(ControllerTiming& timing, double seconds) {
  if (!(seconds > 0.0)) return;
  ++timing.ticks;
  timing.mean += (seconds - timing.mean) / static_cast<double>(timing.ticks);
  timing.max = std::max(timing.max, seconds);
}

// A stop the run reports: anything but kOk and kNotConverged (which still gives a usable command).
bool is_fatal(Status s) {
  return s != Status::kOk && s != Status::kNotConverged;
}

}  // namespace

Path swing_reference_path(const Robot& robot, const SwingReference& swing) {
  const RobotModel& model = robot.model();
  const std::vector<Plugin*> solvers = robot.all(PluginKind::kIkSolver);
  if (solvers.empty()) throw Error("swing reference: " + robot.manifest().file + " has no IkSolver instance");
  if (static_cast<int>(swing.arm_posture.size()) != model.dof())
    throw Error(fmt::format("swing reference: arm_posture has {} joints, the arm {}",
                            swing.arm_posture.size(), model.dof()));
  const auto& ik = *static_cast<const IkSolver*>(solvers.front());
  const std::unique_ptr<Workspace> ws = ik.make_workspace();
  IkSolutions solutions;
  JointVector q(model.dof());
  for (int j = 0; j < model.dof(); ++j) q[j] = swing.arm_posture[j];
  const Eigen::Isometry3d ee = model.ee_pose_world(to_isometry(swing.base), q);
  const double amplitude = swing.omega_max * swing.period / (2.0 * M_PI);  // peak yaw rate = omega_max
  const int steps = static_cast<int>(std::ceil(swing.duration / swing.step - 1e-9));
  Path path;
  path.reserve(steps + 1);
  for (int k = 0; k <= steps; ++k) {
    const double t = std::min(k * swing.step, swing.duration);
    Waypoint w;
    w.t = t;
    w.base = swing.base;
    w.base.yaw += amplitude * std::sin(2.0 * M_PI * t / swing.period);
    w.ee = ee;
    w.flags = kWaypointFixed;
    const Eigen::Isometry3d world_T_arm_base = to_isometry(w.base) * model.chassis_T_arm_base();
    IkRequest request;
    request.target = world_T_arm_base.inverse() * ee;
    request.seed = &q;
    if (ik.solve(request, solutions, *ws) != Status::kOk)
      throw Error(fmt::format("swing reference: the EE pose cannot be held at t = {:.2f} s (yaw {:.3f} rad)",
                              t, w.base.yaw));
    q = solutions.items[0].q;  // the solution nearest the previous one: a continuous joint path
    w.q = q;
    path.push_back(w);
  }
  return path;
}

RunResult run_closed_loop(const Robot& robot, const Path& reference, const ExecutionSettings& settings,
                          const std::string& arm_controller, std::uint64_t seed,
                          const std::function<void(double, double)>& progress) {
  if (reference.empty()) throw Error("run: the reference path is empty");
  const RobotModel& model = robot.model();
  const int dof = model.dof();
  const Plant& plant = require_instance<Plant>(robot, settings.plant, "plant", 0);
  const Controller* base =
      settings.base_controller == "none"
          ? nullptr
          : &require_instance<Controller>(robot, settings.base_controller, "base_controller", kChannelBase);
  const Controller& arm = require_instance<Controller>(robot, arm_controller, "arm_controller", kChannelArm);

  const double plant_dt = plant.time_step();
  const int substeps = std::max(1, static_cast<int>(std::lround(1.0 / (settings.control_rate * plant_dt))));
  if (std::abs(substeps * plant_dt * settings.control_rate - 1.0) > 1e-6)
    throw Error(fmt::format("execution.control_rate_hz: {} Hz does not divide the plant's rate of {} Hz",
                            settings.control_rate, 1.0 / plant_dt));
  const double dt = substeps * plant_dt;
  const double duration = reference.back().t + settings.settle;
  const long ticks = static_cast<long>(std::floor(duration / dt + 1e-9)) + 1;

  const std::unique_ptr<Workspace> plant_ws = plant.make_workspace(seed);
  const std::unique_ptr<Workspace> base_ws = base ? base->make_workspace() : nullptr;
  const std::unique_ptr<Workspace> arm_ws = arm.make_workspace();
  const PathView path = view(reference);
  PlantState state;
  state.world_T_chassis = to_isometry(reference.front().base);
  state.q = reference.front().q;
  state.qdot.setZero(dof);
  if (plant.reset(state, *plant_ws) != Status::kOk) throw Error("run: the plant rejected the initial state");
  if (base && base->reset(path, *base_ws) != Status::kOk)
    throw Error("run: controller '" + settings.base_controller + "' rejected the reference path");
  if (arm.reset(path, *arm_ws) != Status::kOk)
    throw Error("run: controller '" + arm_controller + "' rejected the reference path");

  RunResult result;
  result.samples.reserve(static_cast<std::size_t>(ticks));
  ReferenceCursor cursor;
  ReferenceSample ref;
  PlantMeasurement measured;
  ControllerInput input;
  ControllerOutput base_out, arm_out;
  PlantCommand command;
  Eigen::Isometry3d previous_pose = Eigen::Isometry3d::Identity();
  Twist twist = Twist::Zero();
  const double blend = dt / (settings.twist_filter + dt);
  const auto wall_start = std::chrono::steady_clock::now();
  double next_progress = 1.0;

  for (long k = 0; k < ticks; ++k) {
    const double t = k * dt;
    plant.measure(*plant_ws, measured);
    if (settings.fault.signal != SensorFault::Signal::kNone && t >= settings.fault.at) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      if (settings.fault.signal == SensorFault::Signal::kBasePose)
        measured.world_T_chassis.translation().x() = nan;
      else
        measured.q[0] = nan;
    }
    const bool pose_ok = measured.world_T_chassis.matrix().allFinite();
    const bool joints_ok = measured.q.allFinite() && measured.qdot.allFinite();
    // The chassis twist the controllers need, from successive measured poses through a first-order filter.
    if (k > 0 && pose_ok) {
      Twist raw;
      raw.head<3>() = (measured.world_T_chassis.translation() - previous_pose.translation()) / dt;
      const Eigen::AngleAxisd turn(measured.world_T_chassis.linear() * previous_pose.linear().transpose());
      raw.tail<3>() = turn.angle() / dt * turn.axis();
      twist += blend * (raw - twist);
    }
    if (pose_ok) previous_pose = measured.world_T_chassis;
    input.t = t;
    input.world_T_chassis = measured.world_T_chassis;
    input.chassis_twist = twist;
    input.q = measured.q;
    input.qdot = measured.qdot;

    Status base_status = Status::kOk;
    command.v = command.omega = 0.0;
    if (base) {
      base_status = base->tick(input, base_out, *base_ws);
      accumulate(result.base_timing, base_out.solve_seconds);
      if (!is_fatal(base_status)) {
        command.v = base_out.v;
        command.omega = base_out.omega;
      }
    }
    const Status arm_status = arm.tick(input, arm_out, *arm_ws);
    accumulate(result.arm_timing, arm_out.solve_seconds);
    if (arm_status == Status::kNotConverged) ++result.ik_warnings;
    command.qdot = arm_out.qdot_command;

    const bool stop = is_fatal(arm_status) || is_fatal(base_status);
    if (stop) {  // the arm and the chassis are commanded to rest this tick, and the run ends here
      command.qdot.setZero(dof);
      command.v = command.omega = 0.0;
      const std::string sensor = !pose_ok     ? "the base pose measurement is NaN/Inf"
                                 : !joints_ok ? "a joint encoder reads NaN/Inf"
                                              : "";
      const bool arm_stopped = is_fatal(arm_status);
      result.status = arm_stopped ? arm_status : base_status;
      result.stop_time = t;
      result.stop_reason =
          fmt::format("controller '{}' returned {} at t = {:.3f} s{}; arm and chassis commanded to rest",
                      arm_stopped ? arm_controller : settings.base_controller, to_string(result.status), t,
                      sensor.empty() ? "" : " (" + sensor + ")");
    }

    plant.state(*plant_ws, state);
    cursor.sample(path, t, ref);
    RunSample& s = result.samples.emplace_back();
    s.t = t;
    s.ee = model.ee_pose_world(state.world_T_chassis, state.q);
    s.ee_reference = ref.ee;
    s.chassis = state.world_T_chassis;
    s.q = state.q;
    s.qdot_command = command.qdot;
    s.v_command = command.v;
    s.omega_command = command.omega;
    s.fixed = ref.fixed;
    if (stop) break;

    for (int i = 0; i < substeps; ++i) {
      const Status step = plant.step(command, *plant_ws);
      if (step != Status::kOk) {
        result.status = step;
        result.stop_time = t;
        result.stop_reason = fmt::format("the plant returned {} at t = {:.3f} s", to_string(step), t);
        break;
      }
    }
    if (result.stop_time >= 0.0) break;
    if (progress && t >= next_progress) {
      progress(t, duration);
      next_progress += 1.0;
    }
  }
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace emma
