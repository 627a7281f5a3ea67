// Euclidean signed distance field of the world (paper Sec. III-B): distance to the nearest obstacle surface,
// negative inside obstacles, and its gradient. Queries are hot-path: const, no allocation, thread-safe.
#pragma once

#include "emma/plugin.hpp"
#include "emma/types.hpp"

namespace emma {

struct FieldBounds {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  double resolution = 0.0;  // m per cell
};

class EMMA_INTERFACE DistanceField : public Plugin {
 public:
  static constexpr PluginKind kKind = PluginKind::kDistanceField;
  PluginKind kind() const noexcept final { return kKind; }
  virtual FieldBounds bounds() const noexcept = 0;
  // Signed distance (m) at a world point. Outside the bounds the field answers with its documented
  // out-of-map value (see the plugin's parameters).
  virtual double distance(const Eigen::Vector3d& p) const noexcept = 0;
  // Distance and its gradient (unit length where defined, zero where not).
  virtual double distance_and_gradient(const Eigen::Vector3d& p,
                                       Eigen::Vector3d& gradient) const noexcept = 0;
};

}  // namespace emma
