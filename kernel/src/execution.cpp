#include "emma/kernel/execution.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "emma/kernel/world_budget.hpp"
#include "execution_channels.hpp"
#include "execution_fault_log.hpp"
#include "execution_faults.hpp"
#include "execution_measurement.hpp"
#include "execution_replan.hpp"
#include "execution_servo_watch.hpp"

namespace emma {
namespace {

// The control period: a whole number of plant steps.
int plant_steps_per_tick(const Plant& plant, double control_rate) {
  const double plant_dt = plant.time_step();
  const int substeps = std::max(1, static_cast<int>(std::lround(1.0 / (control_rate * plant_dt))));
  if (std::abs(substeps * plant_dt * control_rate - 1.0) > 1e-6)
    throw Error(fmt::format("execution.control_rate_hz: {} Hz does not divide the plant's rate of {} Hz",
                            control_rate, 1.0 / plant_dt));
  return substeps;
}

// Why a controller stopped the run, with what was wrong with the measurement, if anything.
std::string stop_reason(const loop::Controllers& controllers, const loop::TickStatus& status, bool pose_ok,
                        bool joints_ok) {
  const std::string sensor = !pose_ok     ? "the base pose measurement is NaN/Inf"
                             : !joints_ok ? "a joint encoder reads NaN/Inf"
                                          : "";
  return fmt::format("controller '{}' returned {}{}", controllers.stopped_by(status),
                     to_string(loop::is_fatal(status.arm) ? status.arm : status.base),
                     sensor.empty() ? "" : " (" + sensor + ")");
}

// The run's length limit (ExecutionSettings::max_overrun), s. A reference that alone, with the settle time,
// lasts longer than a run may is refused before the run.
double run_length_limit(const Path& reference, const ExecutionSettings& settings) {
  const double planned = reference.back().t;
  if (!(planned + settings.settle <= kMaxRunSeconds))
    throw Error(
        fmt::format("run: the reference lasts {:.1f} s, plus settle_s {:g} s, over the {:g} s a run may "
                    "take",
                    planned, settings.settle, kMaxRunSeconds));
  return std::min(kMaxRunSeconds, (1.0 + settings.max_overrun) * planned + settings.settle);
}

std::string limit_reason(const loop::ReferenceTrack& track, const Path& reference,
                         const ExecutionSettings& settings, std::size_t replans) {
  return fmt::format(
      "at its length limit of {:.1f} s (the planned {:.1f} s, max_overrun {:g} of it for replans, settle_s "
      "{:g} s); after {} replans its reference ended at {:.1f} s",
      track.limit, reference.back().t, settings.max_overrun, settings.settle, replans, track.active.back().t);
}

void log_sample(const RobotModel& model, const PlantState& state, const ReferenceSample& ref,
                const PlantCommand& command, double t, LoopMode mode, int fault, RunResult& result) {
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
  s.mode = mode;
  s.fault = fault;
}

// A stop at tick t: status and reason into `result`, the fault into the log.
void stop_run(RunResult& result, loop::FaultLog& log, Status status, const char* kind, double t, long tick,
              const std::string& why, bool at_rest = true) {
  const char* then = at_rest ? "arm and chassis commanded to rest this tick, run stopped" : "run stopped";
  result.status = status;
  result.stop_time = t;
  result.stop_reason = fmt::format("{} at t = {:.3f} s; {}", why, t, then);
  log.stop(kind, t, tick, fmt::format("{}; {}", why, then));
}

}  // namespace

void check_execution(const ExecutionSettings& settings, const Robot& robot) {
  const auto check = [&](const std::string& name, PluginKind kind, std::uint8_t channel,
                         const SourceLocation& where, const std::string& field) {
    const std::string problem = loop::instance_problem(robot, name, kind, channel);
    if (!problem.empty()) throw ConfigError(where.line > 0 ? where : settings.where, field, problem);
  };
  check(settings.plant, PluginKind::kPlant, 0, settings.plant_where, "execution.plant");
  if (settings.base_controller != "none")
    check(settings.base_controller, PluginKind::kController, kChannelBase, settings.base_where,
          "execution.base_controller");
  check(settings.arm_controller, PluginKind::kController, kChannelArm, settings.arm_where,
        "execution.arm_controller");
  // One controller per channel: a whole-body arm controller drives the chassis itself.
  const auto check_chassis = [&](const std::string& arm, const std::string& base, const SourceLocation& where,
                                 const std::string& field) {
    const std::string problem = loop::chassis_conflict(robot, arm, base);
    if (!problem.empty()) throw ConfigError(where.line > 0 ? where : settings.where, field, problem);
  };
  check_chassis(settings.arm_controller, settings.base_controller, settings.arm_where,
                "execution.arm_controller");
  const auto check_faults = [&](const std::vector<InjectedFault>& faults, const std::string& field) {
    for (std::size_t k = 0; k < faults.size(); ++k) {
      const InjectedFault& f = faults[k];
      if (f.kind == InjectedFault::Kind::kServoStuck && f.joint >= robot.model().dof())
        throw ConfigError(
            f.where, fmt::format("{}[{}].joint", field, k),
            fmt::format("joint {} is not one of the arm's {} joints", f.joint + 1, robot.model().dof()));
    }
  };
  check_faults(settings.faults, "execution.faults");
  for (std::size_t k = 0; k < settings.variants.size(); ++k) {
    const ExecutionVariant& v = settings.variants[k];
    if (v.base_controller != "none")
      check(v.base_controller, PluginKind::kController, kChannelBase, v.where,
            fmt::format("execution.variants[{}].base_controller", k));
    check(v.arm_controller, PluginKind::kController, kChannelArm, v.where,
          fmt::format("execution.variants[{}].arm_controller", k));
    check_chassis(v.arm_controller, v.base_controller, v.where, fmt::format("execution.variants[{}]", k));
    if (v.faults) check_faults(*v.faults, fmt::format("execution.variants[{}].faults", k));
  }
}

RunResult run_closed_loop(const Robot& robot, const Path& reference, const ExecutionSettings& settings,
                          const std::string& arm_controller, std::uint64_t seed,
                          const std::function<void(double, double)>& progress, const Replanning* replanning) {
  if (reference.empty()) throw Error("run: the reference path is empty");
  const RobotModel& model = robot.model();
  const std::string problem = loop::instance_problem(robot, settings.plant, PluginKind::kPlant, 0);
  if (!problem.empty()) throw Error("execution.plant: " + problem);
  const Plant& plant = *robot.find<Plant>(settings.plant);
  loop::Controllers controllers(robot, settings.base_controller, arm_controller);
  const int substeps = plant_steps_per_tick(plant, settings.control_rate);
  const double dt = substeps * plant.time_step();
  loop::ReferenceTrack track(reference, settings.settle, run_length_limit(reference, settings));
  loop::Replanner replanner(replanning, settings, model);
  loop::InjectedFaults faults(settings, dt, model.dof());
  loop::MeasurementBridge bridge(settings, dt);
  loop::ServoWatch servos(settings, model, dt);

  const std::unique_ptr<Workspace> plant_ws = plant.make_workspace(seed);
  PlantState state;
  state.world_T_chassis = to_isometry(reference.front().base);
  state.q = reference.front().q;
  state.qdot.setZero(model.dof());
  if (plant.reset(state, *plant_ws) != Status::kOk) throw Error("run: the plant rejected the initial state");
  controllers.reset(track.path);

  RunResult result;
  result.samples.reserve(track.samples(dt));
  loop::FaultLog log(result);
  PlantMeasurement measured;
  loop::SensorDelivery delivery;
  ControllerInput input;
  PlantCommand command, plant_input;
  command.qdot.setZero(model.dof());
  const auto wall_start = std::chrono::steady_clock::now();
  double next_progress = 1.0;

  for (long k = 0;; ++k) {
    const double t = k * dt;
    if (t > track.duration + 1e-9) break;
    if (t > track.limit + 1e-9) {  // replans kept moving the reference's end
      result.status = Status::kNotConverged;
      result.stop_time = t;
      result.stop_reason = limit_reason(track, reference, settings, result.replans.size());
      break;
    }
    plant.measure(*plant_ws, measured);
    faults.deliver(t, measured, delivery);
    const loop::MeasurementStatus m = bridge.update(t, delivery, command.qdot, input);
    log.measurements(m, t, k);
    double servo_commanded = 0.0;
    const int stuck = servos.update(t, input.q, command.qdot, m.joints_age <= 0.0, servo_commanded);
    track.cursor.sample(track.path, t, track.sample);

    bool stop = true;  // this tick the arm and the chassis are commanded to rest, and the run ends here
    if (std::max(m.pose_age, m.joints_age) > settings.measurement_timeout + 1e-9) {
      stop_run(result, log, Status::kInvalidInput, "measurement_timeout", t, k,
               fmt::format("no fresh {} for {:.3f} s (measurement_timeout_s {})",
                           m.joints_age > m.pose_age ? "measurement" : "base pose",
                           std::max(m.pose_age, m.joints_age), settings.measurement_timeout));
    } else if (stuck >= 0) {
      stop_run(
          result, log, Status::kDiverged, "servo_fault", t, k,
          fmt::format("joint {} does not follow its command: it stood (spread below {} rad) for {} s while "
                      "commanded {:.3f} rad over {} s",
                      stuck + 1, settings.servo_still, settings.servo_still_time, servo_commanded,
                      settings.servo_window));
    } else {
      if (!m.bridged() &&
          !replanner.maybe_replan(input, m.pose_ok && m.joints_ok, track, controllers, dt, result)) {
        log.stop("replan_rejected", t, k, result.stop_reason + "; run stopped");
        break;
      }
      const loop::TickStatus status = controllers.tick(input, command, result);
      faults.on_command(t, command);
      stop = status.stop();
      if (stop && !status.thrown.empty())
        stop_run(result, log, Status::kInternalError, "controller_exception", t, k,
                 fmt::format("controller '{}' threw: {}", controllers.stopped_by(status), status.thrown));
      else if (stop)
        stop_run(result, log, loop::is_fatal(status.arm) ? status.arm : status.base, "controller_stop", t, k,
                 stop_reason(controllers, status, m.pose_ok, m.joints_ok));
    }
    if (stop) {
      command.qdot.setZero(model.dof());
      command.v = command.omega = 0.0;
    }
    plant.state(*plant_ws, state);
    log_sample(model, state, track.sample, command, t,
               stop          ? LoopMode::kRest
               : m.bridged() ? LoopMode::kBridge
                             : LoopMode::kTrack,
               log.active(), result);
    if (stop) break;

    faults.to_plant(t, command, plant_input);
    for (int i = 0; i < substeps; ++i) {
      const Status step = plant.step(plant_input, *plant_ws);
      if (step != Status::kOk) {
        stop_run(result, log, step, "plant_stop", t, k, fmt::format("the plant returned {}", to_string(step)),
                 false);
        break;
      }
    }
    if (result.stop_time >= 0.0) break;
    if (progress && t >= next_progress) {
      progress(t, track.duration);
      next_progress += 1.0;
    }
  }
  result.servo_still = servos.longest();
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace emma
