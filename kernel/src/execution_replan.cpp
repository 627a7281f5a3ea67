#include "execution_replan.hpp"

#include <chrono>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "emma/kernel/planner.hpp"
#include "remaining_path.hpp"

namespace emma::loop {
namespace {

// The robot's measured state as a replan starts from it: planar chassis pose, joints, and the world-frame
// velocities of the chassis and of the EE (the chassis twist carried to the EE plus the arm's own motion).
RobotState measured_state(const RobotModel& model, const ControllerInput& in) {
  const Eigen::Isometry3d& chassis = in.world_T_chassis;
  RobotState state;
  state.base = planar_pose(chassis);
  state.q = in.q;
  state.base_velocity = in.chassis_twist.head<2>();
  const Eigen::Vector3d lever = model.ee_pose_world(chassis, in.q).translation() - chassis.translation();
  state.ee_velocity = in.chassis_twist.head<3>() + in.chassis_twist.tail<3>().cross(lever) +
                      model.jacobian_world(chassis, in.q).topRows<3>() * in.qdot;
  return state;
}

}  // namespace

Replanner::Replanner(const Replanning* replanning, const ExecutionSettings& settings, const RobotModel& model)
    : replanning_(replanning),
      settings_(settings),
      model_(model),
      enabled_(replanning != nullptr && settings.replan_drift > 0.0) {}

bool Replanner::maybe_replan(const ControllerInput& input, bool measurement_ok, ReferenceTrack& track,
                             Controllers& controllers, double dt, RunResult& result) {
  const double t = input.t;
  const ReferenceSample& ref = track.sample;
  const double drift = std::hypot(input.world_T_chassis.translation().x() - ref.base.x,
                                  input.world_T_chassis.translation().y() - ref.base.y);
  if (!(enabled_ && measurement_ok && input.chassis_twist.allFinite() && drift > settings_.replan_drift &&
        t - last_replan_ >= settings_.replan_interval - 1e-9 && t < track.active.back().t))
    return true;
  last_replan_ = t;
  ReplanEvent& event = result.replans.emplace_back();
  event.t = t;
  event.drift = drift;
  const auto replan_start = std::chrono::steady_clock::now();
  PlanResult plan;
  try {
    const RobotState now = measured_state(model_, input);
    plan = replanning_->planner.replan(replanning_->task, remaining_path(track.active, ref.segment, now.base),
                                       now);
  } catch (const std::exception& e) {  // the run keeps its reference
    event.reason = e.what();
  }
  event.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - replan_start).count();
  event.waypoints = static_cast<int>(plan.path.size());
  for (const std::string& v : plan.violations) event.reason += (event.reason.empty() ? "" : "; ") + v;
  event.accepted = plan.feasible && !plan.path.empty() && std::isfinite(plan.path.back().t);
  if (!event.accepted) return true;
  for (Waypoint& w : plan.path) w.t += t;  // the new path starts now
  track.retired = std::exchange(track.active, std::move(plan.path));
  track.path = view(track.active);
  track.cursor.reset();
  track.cursor.sample(track.path, t, track.sample);
  track.duration = track.active.back().t + track.settle;
  result.samples.reserve(track.samples(dt));
  if (!controllers.switch_reference(track.path)) {  // they may hold no usable reference any more: stop here
    result.status = Status::kInvalidInput;
    result.stop_time = t;
    result.stop_reason = fmt::format("a controller rejected the replanned reference at t = {:.3f} s", t);
    event.accepted = false;
    event.reason = result.stop_reason;
    return false;
  }
  event.path = track.active;
  return true;
}

}  // namespace emma::loop
