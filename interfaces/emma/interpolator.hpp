// Refines a planned path where adjacent joint configurations jump (Algorithm 2), inserting waypoints.
// Planning-stage code: it may allocate.
#pragma once

#include "emma/path.hpp"
#include "emma/plugin.hpp"

namespace emma {

struct InterpolationReport {
  Status status = Status::kOk;
  int segments_refined = 0;
  int waypoints_inserted = 0;
  int segments_failed = 0;   // left unrefined (status says why): the rest of the path is still refined
  int segments_sliding = 0;  // refined only by letting the base slide sideways (not drivable exactly)
};

class EMMA_INTERFACE Interpolator : public Plugin {
 public:
  static constexpr PluginKind kKind = PluginKind::kInterpolator;
  PluginKind kind() const noexcept final { return kKind; }
  virtual InterpolationReport interpolate(Path& path) const = 0;
};

}  // namespace emma
