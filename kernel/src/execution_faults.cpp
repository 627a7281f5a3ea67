#include "execution_faults.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace emma {

const char* fault_kind_name(InjectedFault::Kind kind) {
  switch (kind) {
    case InjectedFault::Kind::kSensorNan:
      return "sensor_nan";
    case InjectedFault::Kind::kChassisStall:
      return "chassis_stall";
    case InjectedFault::Kind::kMocapDropout:
      return "mocap_dropout";
    case InjectedFault::Kind::kMeasurementBurst:
      return "measurement_burst";
    case InjectedFault::Kind::kServoStuck:
      return "servo_stuck";
  }
  return "?";
}

namespace loop {
namespace {

bool within(const InjectedFault& f, double t) {
  return t >= f.at && t < f.at + f.duration;
}

}  // namespace

InjectedFaults::InjectedFaults(const ExecutionSettings& settings, double dt, int dof)
    : faults_(settings.faults) {
  std::size_t most = 0;
  for (const InjectedFault& f : faults_)
    if (f.kind == InjectedFault::Kind::kMeasurementBurst)
      most = std::max(most, static_cast<std::size_t>(std::ceil(f.duration / dt)) + 2);
  SensorFrame blank;
  blank.measurement.q.setZero(dof);
  blank.measurement.qdot.setZero(dof);
  held_.assign(most, blank);
}

void InjectedFaults::deliver(double t, const PlantMeasurement& measured, SensorDelivery& out) {
  if (out.frames.size() < held_.size() + 1) out.frames.resize(held_.size() + 1);
  SensorFrame frame;
  frame.measurement = measured;
  frame.stamp = t;
  bool hold = false;
  for (const InjectedFault& f : faults_) {
    switch (f.kind) {
      case InjectedFault::Kind::kSensorNan:
        if (t >= f.at) {
          const double nan = std::numeric_limits<double>::quiet_NaN();
          if (f.signal == InjectedFault::Signal::kBasePose)
            frame.measurement.world_T_chassis.translation().x() = nan;
          else
            frame.measurement.q[0] = nan;
        }
        break;
      case InjectedFault::Kind::kMocapDropout:
        if (within(f, t)) frame.has_pose = false;
        break;
      case InjectedFault::Kind::kMeasurementBurst:
        hold = hold || within(f, t);
        break;
      default:
        break;
    }
  }
  out.count = 0;
  if (hold && held_count_ < static_cast<int>(held_.size())) {
    held_[held_count_++] = frame;
    return;
  }
  for (int i = 0; i < held_count_; ++i) out.frames[out.count++] = held_[i];
  held_count_ = 0;
  out.frames[out.count++] = frame;
}

void InjectedFaults::on_command(double t, PlantCommand& command) const {
  for (const InjectedFault& f : faults_)
    if (f.kind == InjectedFault::Kind::kChassisStall && within(f, t)) command.v = command.omega = 0.0;
}

void InjectedFaults::to_plant(double t, const PlantCommand& command, PlantCommand& plant_input) const {
  plant_input = command;
  for (const InjectedFault& f : faults_)
    if (f.kind == InjectedFault::Kind::kServoStuck && t >= f.at && f.joint < plant_input.qdot.size())
      plant_input.qdot[f.joint] = 0.0;
}

}  // namespace loop
}  // namespace emma
