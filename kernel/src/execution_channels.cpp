#include "execution_channels.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace emma::loop {
namespace {

template <class T>
const T& require_instance(const Robot& robot, const std::string& name, const char* field,
                          std::uint8_t channel) {
  const std::string problem = instance_problem(robot, name, T::kKind, channel);
  if (!problem.empty()) throw Error(fmt::format("execution.{}: {}", field, problem));
  return *robot.find<T>(name);
}

void accumulate(ControllerTiming& timing, double seconds) {
  if (!(seconds > 0.0)) return;
  ++timing.ticks;
  timing.mean += (seconds - timing.mean) / static_cast<double>(timing.ticks);
  timing.max = std::max(timing.max, seconds);
}

// A controller's tick with what it throws caught: kInternalError, the first message into `thrown`.
Status guarded_tick(const Controller& c, const ControllerInput& in, ControllerOutput& out, Workspace& ws,
                    std::string& thrown) {
  try {
    return c.tick(in, out, ws);
  } catch (const std::exception& e) {
    if (thrown.empty()) thrown = e.what();
  } catch (...) {
    if (thrown.empty()) thrown = "an exception that is not a std::exception";
  }
  return Status::kInternalError;
}

}  // namespace

std::string instance_problem(const Robot& robot, const std::string& name, PluginKind kind,
                             std::uint8_t channel) {
  const Plugin* p = robot.find(kind, name);
  if (p == nullptr)
    return fmt::format("'{}' is not an enabled {} instance of {}", name, kind_name(kind),
                       robot.manifest().file);
  if (channel != 0 && (static_cast<const Controller*>(p)->channels() & channel) == 0)
    return fmt::format("controller '{}' does not drive the {}", name,
                       channel == kChannelBase ? "chassis" : "arm");
  return {};
}

std::string chassis_conflict(const Robot& robot, const std::string& arm, const std::string& base) {
  const Controller* c = robot.find<Controller>(arm);
  if (c == nullptr || (c->channels() & kChannelBase) == 0 || base == "none") return {};
  return fmt::format(
      "controller '{}' drives the chassis as well as the arm (whole-body), and base controller '{}' would "
      "command the chassis too; set base_controller: none with it",
      arm, base);
}

Controllers::Controllers(const Robot& robot, const std::string& base_controller,
                         const std::string& arm_controller)
    : base_(base_controller == "none"
                ? nullptr
                : &require_instance<Controller>(robot, base_controller, "base_controller", kChannelBase)),
      arm_(require_instance<Controller>(robot, arm_controller, "arm_controller", kChannelArm)),
      whole_body_((arm_.channels() & kChannelBase) != 0),
      base_name_(base_controller),
      arm_name_(arm_controller),
      dof_(robot.model().dof()) {
  const std::string conflict = chassis_conflict(robot, arm_controller, base_controller);
  if (!conflict.empty()) throw Error("execution.arm_controller: " + conflict);
  if (base_) base_ws_ = base_->make_workspace();
  arm_ws_ = arm_.make_workspace();
}

void Controllers::reset(const PathView& path) {
  if (base_ && base_->reset(path, *base_ws_) != Status::kOk)
    throw Error("run: controller '" + base_name_ + "' rejected the reference path");
  if (arm_.reset(path, *arm_ws_) != Status::kOk)
    throw Error("run: controller '" + arm_name_ + "' rejected the reference path");
}

bool Controllers::switch_reference(const PathView& path) {
  try {
    return (base_ == nullptr || base_->switch_reference(path, *base_ws_) == Status::kOk) &&
           arm_.switch_reference(path, *arm_ws_) == Status::kOk;
  } catch (const std::exception&) {
    return false;
  }
}

TickStatus Controllers::tick(const ControllerInput& input, PlantCommand& command, RunResult& result) {
  TickStatus status;
  command.v = command.omega = 0.0;
  if (base_) {
    status.base = guarded_tick(*base_, input, base_out_, *base_ws_, status.thrown);
    accumulate(result.base_timing, base_out_.solve_seconds);
    if (!is_fatal(status.base)) {
      command.v = base_out_.v;
      command.omega = base_out_.omega;
    }
  }
  status.arm = guarded_tick(arm_, input, arm_out_, *arm_ws_, status.thrown);
  accumulate(result.arm_timing, arm_out_.solve_seconds);
  if (status.arm == Status::kNotConverged) ++result.ik_warnings;
  command.qdot = arm_out_.qdot_command;
  if (whole_body_ && !is_fatal(status.arm) && (arm_out_.channels & kChannelBase) != 0) {
    command.v = arm_out_.v;
    command.omega = arm_out_.omega;
  }
  if (status.stop()) {  // the arm and the chassis are commanded to rest this tick
    command.qdot.setZero(dof_);
    command.v = command.omega = 0.0;
  }
  return status;
}

}  // namespace emma::loop
