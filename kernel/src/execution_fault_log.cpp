#include "execution_fault_log.hpp"

#include <fmt/format.h>

namespace emma::loop {

void FaultLog::measurements(const MeasurementStatus& status, double t, long tick) {
  replayed_ += status.replayed;
  if (status.bridged()) {
    if (gap_ < 0) {
      gap_ = static_cast<int>(result_.faults.size());
      FaultEvent& e = result_.faults.emplace_back();
      e.t = t;
      e.tick = tick;
      gap_ticks_ = replayed_ = 0;
      joints_late_ = false;
    }
    joints_late_ = joints_late_ || status.joints_age > 0.0;
    result_.faults[gap_].kind = joints_late_ ? "stale_measurements" : "stale_base_pose";
    ++gap_ticks_;
    active_ = gap_;
  } else if (gap_ >= 0) {
    close_gap(t, "tracking again");
    active_ = -1;
  } else {
    active_ = -1;
  }
}

void FaultLog::close_gap(double t, const char* then) {
  FaultEvent& e = result_.faults[gap_];
  e.end_t = t;
  e.action =
      fmt::format("bridged {} ticks: the base pose carried on with the measured twist{}{}; {}", gap_ticks_,
                  joints_late_ ? ", the joints with the command" : "",
                  replayed_ > 0 ? fmt::format(", then {} late measurements replayed", replayed_) : "", then);
  gap_ = -1;
}

void FaultLog::stop(const char* kind, double t, long tick, const std::string& action) {
  if (gap_ >= 0) close_gap(-1.0, "then the run stopped");
  active_ = static_cast<int>(result_.faults.size());
  FaultEvent& e = result_.faults.emplace_back();
  e.kind = kind;
  e.t = t;
  e.tick = tick;
  e.action = action;
}

}  // namespace emma::loop
