// The faults a run met, as the loop saw them (RunResult::faults): a gap in the measurements, bridged from
// its first late tick until the measurements are fresh again, and the stop that ends a run, with why.
#pragma once

#include <string>

#include "emma/kernel/execution.hpp"
#include "execution_measurement.hpp"

namespace emma::loop {

class FaultLog {
 public:
  explicit FaultLog(RunResult& result) : result_(result) {}

  // Opens a gap event at the first bridged tick, keeps it while measurements are late and closes it (with
  // what the loop did) at the first tick they are fresh again.
  void measurements(const MeasurementStatus& status, double t, long tick);
  // A stop at tick t, and what the loop did (closes an open gap).
  void stop(const char* kind, double t, long tick, const std::string& action);
  // The event being handled at this tick, -1 for none.
  int active() const { return active_; }

 private:
  void close_gap(double t, const char* then);
  RunResult& result_;
  int gap_ = -1, active_ = -1;
  long gap_ticks_ = 0, replayed_ = 0;
  bool joints_late_ = false;
};

}  // namespace emma::loop
