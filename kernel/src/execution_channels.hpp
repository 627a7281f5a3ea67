// The execution loop's controllers and their channel arbitration (execution.cpp): the base controller on the
// chassis, the arm controller on the joints (a whole-body arm controller on the chassis too), merged into one
// plant command per tick.
#pragma once

#include <memory>
#include <string>

#include "emma/controller.hpp"
#include "emma/kernel/execution.hpp"
#include "emma/plant.hpp"

namespace emma::loop {

// What is wrong with instance `name` as the given kind (and controller channel), or "" when nothing.
std::string instance_problem(const Robot& robot, const std::string& name, PluginKind kind,
                             std::uint8_t channel);

// What is wrong with running arm controller `arm` beside base controller `base` ("none" for none): a
// whole-body arm controller (chassis channel too) and a base controller would both command the chassis.
std::string chassis_conflict(const Robot& robot, const std::string& arm, const std::string& base);

// A stop the run reports: anything but kOk and kNotConverged (which still gives a usable command).
inline bool is_fatal(Status s) {
  return s != Status::kOk && s != Status::kNotConverged;
}

// The statuses of one tick's controllers; a controller that threw is kInternalError, with what it threw.
struct TickStatus {
  Status base = Status::kOk, arm = Status::kOk;
  std::string thrown;  // what() of the exception, empty when none
  bool stop() const { return is_fatal(base) || is_fatal(arm); }
};

class Controllers {
 public:
  // Throws Error for a missing or wrong-kind instance, or two controllers on the chassis.
  Controllers(const Robot& robot, const std::string& base_controller, const std::string& arm_controller);

  // Throws Error naming the controller that rejects `path`.
  void reset(const PathView& path);
  // Both controllers onto a replanned reference; false when either rejects it (or throws).
  bool switch_reference(const PathView& path);

  // Ticks both controllers on `input` and merges their outputs into `command`: (v, omega) from the base
  // controller, or from a whole-body arm controller; the joints from the arm controller. A channel whose
  // controller failed is left at rest; a fatal status brings everything to rest. Accumulates the timings
  // and the IK warnings into `result`. An exception out of a controller's tick is caught here, at the plugin
  // boundary: a fatal status.
  TickStatus tick(const ControllerInput& input, PlantCommand& command, RunResult& result);

  const std::string& base_name() const { return base_name_; }
  const std::string& arm_name() const { return arm_name_; }
  // The name of the controller whose fatal status `status` reports.
  const std::string& stopped_by(const TickStatus& status) const {
    return is_fatal(status.arm) ? arm_name_ : base_name_;
  }

 private:
  const Controller* base_;  // null: "none"
  const Controller& arm_;
  bool whole_body_;  // the arm controller drives the chassis (base_ is null)
  std::string base_name_, arm_name_;
  int dof_;
  std::unique_ptr<Workspace> base_ws_, arm_ws_;
  ControllerOutput base_out_, arm_out_;
};

}  // namespace emma::loop
