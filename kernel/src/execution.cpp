#include "emma/kernel/execution.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "emma/kernel/world_budget.hpp"
#include "execution_channels.hpp"
#include "execution_faults.hpp"
#include "execution_replan.hpp"
#include "twist_estimator.hpp"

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

// Why the run stopped at a controller's fatal status, with what was wrong with the measurement, if anything.
std::string stop_reason(const loop::Controllers& controllers, const loop::TickStatus& status, Status reported,
                        double t, bool pose_ok, bool joints_ok) {
  const std::string sensor = !pose_ok     ? "the base pose measurement is NaN/Inf"
                             : !joints_ok ? "a joint encoder reads NaN/Inf"
                                          : "";
  return fmt::format("controller '{}' returned {} at t = {:.3f} s{}; arm and chassis commanded to rest",
                     loop::is_fatal(status.arm) ? controllers.arm_name() : controllers.base_name(),
                     to_string(reported), t, sensor.empty() ? "" : " (" + sensor + ")");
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
                const PlantCommand& command, double t, RunResult& result) {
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
  for (std::size_t k = 0; k < settings.variants.size(); ++k) {
    const ExecutionVariant& v = settings.variants[k];
    if (v.base_controller != "none")
      check(v.base_controller, PluginKind::kController, kChannelBase, v.where,
            fmt::format("execution.variants[{}].base_controller", k));
    check(v.arm_controller, PluginKind::kController, kChannelArm, v.where,
          fmt::format("execution.variants[{}].arm_controller", k));
    check_chassis(v.arm_controller, v.base_controller, v.where, fmt::format("execution.variants[{}]", k));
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
  const loop::InjectedFaults faults(settings);

  const std::unique_ptr<Workspace> plant_ws = plant.make_workspace(seed);
  PlantState state;
  state.world_T_chassis = to_isometry(reference.front().base);
  state.q = reference.front().q;
  state.qdot.setZero(model.dof());
  if (plant.reset(state, *plant_ws) != Status::kOk) throw Error("run: the plant rejected the initial state");
  controllers.reset(track.path);

  RunResult result;
  result.samples.reserve(track.samples(dt));
  PlantMeasurement measured;
  ControllerInput input;
  PlantCommand command;
  TwistEstimator estimator(static_cast<int>(std::lround(settings.twist_window / dt)), dt);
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
    faults.on_measurement(t, measured);
    const bool pose_ok = measured.world_T_chassis.matrix().allFinite();
    const bool joints_ok = measured.q.allFinite() && measured.qdot.allFinite();
    if (pose_ok) estimator.add(measured.world_T_chassis);
    input.t = t;
    input.world_T_chassis = measured.world_T_chassis;
    input.chassis_twist =
        measured.has_twist && !settings.twist_from_poses ? measured.chassis_twist : estimator.twist();
    input.q = measured.q;
    input.qdot = measured.qdot;

    track.cursor.sample(track.path, t, track.sample);
    if (!replanner.maybe_replan(input, pose_ok && joints_ok, track, controllers, dt, result)) break;

    const loop::TickStatus status = controllers.tick(input, command, result);
    faults.on_command(t, command);
    if (status.stop()) {  // the arm and the chassis are at rest this tick, and the run ends here
      result.status = loop::is_fatal(status.arm) ? status.arm : status.base;
      result.stop_time = t;
      result.stop_reason = stop_reason(controllers, status, result.status, t, pose_ok, joints_ok);
    }
    plant.state(*plant_ws, state);
    log_sample(model, state, track.sample, command, t, result);
    if (status.stop()) break;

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
      progress(t, track.duration);
      next_progress += 1.0;
    }
  }
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace emma
