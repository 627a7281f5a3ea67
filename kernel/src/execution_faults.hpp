// The faults a scenario injects on purpose (ExecutionSettings::faults), as a wrapper round the plant's
// measurement and the loop's command: the loop sees what a faulty robot's sensors would deliver, and the
// plant gets what a faulty drive or servo would pass on. The loop is not told: it has to notice.
#pragma once

#include <vector>

#include "emma/kernel/execution.hpp"
#include "emma/plant.hpp"

namespace emma::loop {

// A measurement as the sensors deliver it: captured at `stamp`; without a base pose when motion capture
// dropped the frame.
struct SensorFrame {
  PlantMeasurement measurement;
  double stamp = 0.0;  // s
  bool has_pose = true;
};

// What reaches the loop at one tick, oldest first: one frame, none while measurements are held back, or the
// held-back ones with the fresh one when they are released. Sized once.
struct SensorDelivery {
  std::vector<SensorFrame> frames;
  int count = 0;
};

class InjectedFaults {
 public:
  InjectedFaults(const ExecutionSettings& settings, double dt, int dof);

  // The frame measured at t through the sensor faults (NaN, dropout, burst) into `out`.
  void deliver(double t, const PlantMeasurement& measured, SensorDelivery& out);
  // The stall: the drive held at rest over [at, at + duration), whatever was commanded (logged so).
  void on_command(double t, PlantCommand& command) const;
  // What the plant's servos do with `command`: a stuck joint's velocity is zero whatever it was told.
  void to_plant(double t, const PlantCommand& command, PlantCommand& plant_input) const;

 private:
  const std::vector<InjectedFault>& faults_;
  std::vector<SensorFrame> held_;  // frames held back by a burst, sized once
  int held_count_ = 0;
};

}  // namespace emma::loop
