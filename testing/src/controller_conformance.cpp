// What every Controller must do: after reset() on a short timed reference, ticks that return finite commands
// on its declared channels only, allocate nothing, and answer NaN sensors with an error status and a finite
// (stopping) command; the same inputs give the same commands.
#include <cmath>
#include <limits>

#include "conformance_checks.hpp"
#include "emma/controller.hpp"
#include "emma/testing/allocations.hpp"

namespace emma::testing::detail {
namespace controller_suite {

struct Bench {
  explicit Bench(const ConformanceCase& c) : loaded(load<Controller>(c)) {
    if (!loaded.instance) return;
    const RobotModel& model = loaded.robot->model();
    JointVector q(model.dof());
    for (int j = 0; j < model.dof(); ++j)
      q[j] = j < static_cast<int>(c.q0.size()) ? c.q0[j]
                                               : 0.5 * (model.lower_limits()[j] + model.upper_limits()[j]);
    for (int k = 0; k * 0.1 <= c.seconds + 1.0 + 1e-9; ++k) {  // a second beyond the run
      Waypoint w;
      w.t = 0.1 * k;
      w.base = Pose2{c.speed * w.t, 0.0, 0.0};
      w.q = q;
      w.ee = model.ee_pose_world(to_isometry(w.base), q);
      reference.push_back(w);
    }
    workspace = controller().make_workspace();
  }
  const Controller& controller() const { return *loaded.instance; }

  Loaded<Controller> loaded;
  Path reference;
  std::unique_ptr<Workspace> workspace;
};

// The robot on ideal kinematics: the chassis integrates (v, omega) as a unicycle, the joints their commanded
// velocities; a channel the controller does not drive follows the reference.
struct Loop {
  explicit Loop(const Bench& b) : base(b.reference[0].base), q(b.reference[0].q), qdot(JointVector::Zero(q.size())) {}
  ControllerInput input(double t) const {
    ControllerInput in;
    in.t = t;
    in.world_T_chassis = to_isometry(base);
    in.chassis_twist << v * std::cos(base.yaw), v * std::sin(base.yaw), 0.0, 0.0, 0.0, omega;
    in.q = q;
    in.qdot = qdot;
    return in;
  }
  void step(const ControllerOutput& out, std::uint8_t channels, const Bench& b, double t, double h) {
    if (channels & kChannelBase) {
      v = out.v;
      omega = out.omega;
      base.yaw += 0.5 * h * omega;
      base.x += h * v * std::cos(base.yaw);
      base.y += h * v * std::sin(base.yaw);
      base.yaw += 0.5 * h * omega;
    } else {
      base = Pose2{b.reference[0].base.x + (t + h) * b.reference[1].base.x / 0.1, 0.0, 0.0};
      v = b.reference[1].base.x / 0.1;
    }
    if (channels & kChannelArm) {
      qdot = out.qdot_command;
      q += h * qdot;
    }
  }
  Pose2 base;
  double v = 0.0, omega = 0.0;
  JointVector q, qdot;
};

// What is wrong with one tick's output, or empty.
std::string output_problem(const ControllerOutput& out, std::uint8_t declared, int dof) {
  if (out.channels & ~declared)
    return "set channels " + std::to_string(out.channels) + " beyond its declared " + std::to_string(declared);
  if (out.channels == 0) return "set no channel";
  if ((out.channels & kChannelBase) && !(std::isfinite(out.v) && std::isfinite(out.omega)))
    return "non-finite base command";
  if ((out.channels & kChannelArm) && (out.qdot_command.size() != dof || !out.qdot_command.allFinite()))
    return "arm command of size " + std::to_string(out.qdot_command.size()) + " or not finite";
  return {};
}

// Runs the loop from reset for `ticks` ticks (all of the case's seconds when negative), counting the
// allocations of the ticks themselves into `allocations` when given; `on_tick` sees each tick's status and
// output and returns a failure to stop.
template <class OnTick>
::testing::AssertionResult run(const ConformanceCase& c, Bench& b, int ticks, long* allocations, OnTick on_tick) {
  if (!b.loaded.instance) return b.loaded.error;
  const Status reset = b.controller().reset(view(b.reference), *b.workspace);
  if (reset != Status::kOk) return ::testing::AssertionFailure() << "reset returned " << to_string(reset);
  Loop loop(b);
  ControllerOutput out;
  if (ticks < 0) ticks = static_cast<int>(std::lround(c.seconds / c.tick));
  for (int k = 0; k < ticks; ++k) {
    const double t = k * c.tick;
    const ControllerInput in = loop.input(t);
    Status status = Status::kOk;
    const auto tick = [&] { status = b.controller().tick(in, out, *b.workspace); };
    if (allocations) *allocations += allocations_during(tick);
    else tick();
    if (const auto r = on_tick(k, status, out); !r) return r;
    loop.step(out, out.channels, b, t, c.tick);
  }
  return ::testing::AssertionSuccess();
}

int dof_of(const Bench& b) { return b.loaded.instance ? b.loaded.robot->model().dof() : 0; }

::testing::AssertionResult finite_commands(const ConformanceCase& c) {
  Bench b(c);
  return run(c, b, -1, nullptr, [&](int k, Status status, const ControllerOutput& out) {
    const std::string problem = status != Status::kOk ? std::string("returned ") + to_string(status)
                                                      : output_problem(out, b.controller().channels(), dof_of(b));
    if (problem.empty()) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "tick " << k << " (t = " << k * c.tick << " s): " << problem;
  });
}

// Every tick of the run, the first included; the harness's own work stays outside the count.
::testing::AssertionResult tick_allocates_nothing(const ConformanceCase& c) {
  Bench b(c);
  long allocations = 0;
  int ticks = 0;
  const auto r = run(c, b, -1, &allocations, [&](int, Status, const ControllerOutput&) {
    ++ticks;
    return ::testing::AssertionSuccess();
  });
  if (!r) return r;
  if (allocations == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << allocations << " heap allocations in " << ticks << " ticks";
}

// After ten good ticks, a NaN in each sensor in turn: a status other than kOk and a finite command. The arm's
// encoders count for a base controller too (emma/controller.hpp: every controller guards every sensor).
::testing::AssertionResult nan_input_is_an_error(const ConformanceCase& c) {
  Bench b(c);
  const auto ran = run(c, b, 10, nullptr, [](int, Status, const ControllerOutput&) {
    return ::testing::AssertionSuccess();
  });
  if (!ran) return ran;
  const char* names[] = {"t", "q", "qdot", "chassis pose", "chassis twist"};
  const Loop loop(b);
  for (int sensor = 0; sensor < 5; ++sensor) {
    ControllerInput in = loop.input(10 * c.tick);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (sensor == 0) in.t = nan;
    if (sensor == 1) in.q[1] = nan;
    if (sensor == 2) in.qdot[in.qdot.size() - 1] = nan;
    if (sensor == 3) in.world_T_chassis.translation().x() = nan;
    if (sensor == 4) in.chassis_twist[5] = nan;
    ControllerOutput out;
    const Status status = b.controller().tick(in, out, *b.workspace);
    const std::string problem = output_problem(out, b.controller().channels(), dof_of(b));
    if (status == Status::kOk || !problem.empty())
      return ::testing::AssertionFailure() << "NaN in " << names[sensor] << ": status " << to_string(status)
                                           << (problem.empty() ? "" : ", ") << problem;
  }
  return ::testing::AssertionSuccess();
}

}  // namespace controller_suite

std::vector<NamedCheck> controller_checks() {
  using namespace controller_suite;
  return {{"TicksGiveFiniteCommandsOnDeclaredChannels", finite_commands},
          {"TickAllocatesNothing", tick_allocates_nothing, true},
          {"NanInputIsAnError", nan_input_is_an_error}};
}

}  // namespace emma::testing::detail
