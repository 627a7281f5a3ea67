#include "scenario_faults.hpp"

#include <cmath>

namespace emma {
namespace {

using Kind = InjectedFault::Kind;

double read_time(const yaml::Field& f) {
  const double v = f.as_double();
  if (!(v >= 0.0 && std::isfinite(v))) f.fail(f.path.substr(f.path.rfind('.') + 1) + " must be >= 0 s");
  return v;
}

InjectedFault::Signal read_signal(const yaml::Field& f) {
  const std::string signal = f.as_string();
  if (signal == "base_pose") return InjectedFault::Signal::kBasePose;
  if (signal != "joints") f.fail("signal must be base_pose or joints");
  return InjectedFault::Signal::kJoints;
}

// One entry of `faults:`: its kind decides which other keys it takes.
InjectedFault read_fault(const yaml::Field& f) {
  f.expect_map();
  InjectedFault fault;
  fault.where = f.where();
  const yaml::Field kind = f.child("kind");
  const std::string name = kind.as_string();
  bool found = false;
  for (const Kind k : {Kind::kSensorNan, Kind::kChassisStall, Kind::kMocapDropout, Kind::kMeasurementBurst,
                       Kind::kServoStuck})
    if (name == fault_kind_name(k)) {
      fault.kind = k;
      found = true;
    }
  if (!found)
    kind.fail("kind must be sensor_nan, chassis_stall, mocap_dropout, measurement_burst or servo_stuck");
  switch (fault.kind) {
    case Kind::kSensorNan:
      f.check_keys({"kind", "at_s", "signal"});
      fault.signal = read_signal(f.child("signal"));
      break;
    case Kind::kServoStuck: {
      f.check_keys({"kind", "at_s", "joint"});
      const yaml::Field joint = f.child("joint");
      const long long j = joint.as_int();
      if (j < 1 || j > kMaxDof) joint.fail("joint must be an arm joint, 1 .. " + std::to_string(kMaxDof));
      fault.joint = static_cast<int>(j - 1);
      break;
    }
    default:
      f.check_keys({"kind", "at_s", "duration_s"});
      fault.duration = yaml::read_positive(f.child("duration_s"), "duration_s");
  }
  fault.at = read_time(f.child("at_s"));
  return fault;
}

}  // namespace

std::vector<InjectedFault> parse_fault_list(const yaml::Field& list) {
  list.expect_sequence();
  std::vector<InjectedFault> faults;
  for (std::size_t k = 0; k < list.node.size(); ++k) faults.push_back(read_fault(list.element(k)));
  return faults;
}

void parse_faults(const yaml::Field& f, ExecutionSettings& e) {
  if (f.has("faults")) e.faults = parse_fault_list(f.child("faults"));
  if (f.has("sensor_fault")) {  // = faults: [{kind: sensor_nan, ...}]
    const yaml::Field s = f.child("sensor_fault");
    s.expect_map();
    s.check_keys({"signal", "at_s"});
    InjectedFault fault;
    fault.where = s.where();
    fault.signal = read_signal(s.child("signal"));
    fault.at = s.child("at_s").as_double();
    e.faults.push_back(fault);
  }
  if (f.has("chassis_stall")) {  // = faults: [{kind: chassis_stall, ...}]
    const yaml::Field s = f.child("chassis_stall");
    s.expect_map();
    s.check_keys({"at_s", "duration_s"});
    InjectedFault fault;
    fault.kind = Kind::kChassisStall;
    fault.where = s.where();
    fault.at = s.child("at_s").as_double();
    if (!(fault.at >= 0.0)) s.child("at_s").fail("at_s must be >= 0");
    fault.duration = yaml::read_positive(s.child("duration_s"), "duration_s");
    e.faults.push_back(fault);
  }
  const auto positive = [&f](const char* key, double& value) {
    if (f.has(key)) value = yaml::read_positive(f.child(key), key);
  };
  positive("measurement_timeout_s", e.measurement_timeout);
  positive("servo_window_s", e.servo_window);
  positive("servo_command_rad", e.servo_command);
  positive("servo_still_rad", e.servo_still);
  positive("servo_still_time_s", e.servo_still_time);
}

}  // namespace emma
