#include "obstacles.hpp"

namespace emma::costs {
namespace {

// The two points the obstacle terms watch: the EE position (point 0) and the base position at the hull's
// height (point 1).
Eigen::Vector3d base_point(const Waypoint& x, double height) {
  return {x.base.x, x.base.y, height};
}

// Writes d residual / d point into a tangent row: the EE point moves with the EE position (columns 0-2), the
// base point with the base x, y (columns 6-7; its height is fixed).
void write_point_derivative(double* row, int point, const Eigen::Vector3d& v) {
  if (point == 0) {
    row[0] = v.x();
    row[1] = v.y();
    row[2] = v.z();
  } else {
    row[6] = v.x();
    row[7] = v.y();
  }
}

}  // namespace

bool marked(const PathView& path, int i) {
  return (path[i].flags & kWaypointMarked) != 0;
}

ObstacleDistance::ObstacleDistance(const PluginContext& c)
    : floor_(c.parameters().get_double("floor")),
      base_height_(c.parameters().get_double("base_height")),
      radius_{c.parameters().get_double("ee_radius"), c.parameters().get_double("base_radius")} {}

// Eq. (16) for the EE and the base: 1 / SDF, the distance floored (PAPER_NOTES item 7: 1/SDF is singular at
// contact and meaningless inside), evaluated at the waypoints Algorithm 1 marked. The distance is the body's:
// the field at the point minus the body's radius (Algorithm 1's SDF(x_b) > eps_bd is a clearance of the
// chassis, not of its centre point, which sits half a track width inside it).
Status ObstacleDistance::evaluate(const CostInput& in, double* r, double* const* jacobians,
                                  Workspace&) const noexcept {
  if (in.field == nullptr) return Status::kInvalidInput;
  const Waypoint& x = *in.stencil[0];
  const Eigen::Vector3d points[2] = {x.ee.translation(), base_point(x, base_height_)};
  double* j = jacobians ? jacobians[0] : nullptr;
  if (j) std::fill(j, j + 2 * kWaypointTangentDim, 0.0);
  for (int k = 0; k < 2; ++k) {
    Eigen::Vector3d gradient;
    const double d = in.field->distance_and_gradient(points[k], gradient) - radius_[k];
    if (!(d > floor_)) {  // at or inside an obstacle: the largest value, flat
      r[k] = 1.0 / floor_;
      continue;
    }
    r[k] = 1.0 / d;
    if (j == nullptr) continue;
    write_point_derivative(j + k * kWaypointTangentDim, k, -gradient / (d * d));
  }
  return Status::kOk;
}

ObstacleVelocity::ObstacleVelocity(const PluginContext& c)
    : min_segment_(c.parameters().get_double("min_segment")),
      base_height_(c.parameters().get_double("base_height")),
      hessian_step_(c.parameters().get_double("hessian_step")) {}

// Eq. (17) for the EE and the base: 1 - u . grad SDF(p_i), u the unit displacement to x_{i+1} (PAPER_NOTES
// item 4: normalised, zero below min_segment). The gradient's own derivative (the field's Hessian) enters the
// Jacobian with respect to p_i; fields give distance and gradient only, so it is taken by central differences
// of the gradient over hessian_step (half a voxel suits a sampled field).
Status ObstacleVelocity::evaluate(const CostInput& in, double* r, double* const* jacobians,
                                  Workspace&) const noexcept {
  if (in.field == nullptr) return Status::kInvalidInput;
  const Waypoint& a = *in.stencil[0];
  const Waypoint& b = *in.stencil[1];
  const Eigen::Vector3d from[2] = {a.ee.translation(), base_point(a, base_height_)};
  const Eigen::Vector3d to[2] = {b.ee.translation(), base_point(b, base_height_)};
  if (jacobians) {
    for (int s = 0; s < 2; ++s) {
      if (jacobians[s]) std::fill(jacobians[s], jacobians[s] + 2 * kWaypointTangentDim, 0.0);
    }
  }
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d u = to[k] - from[k];
    const double n = u.norm();
    Eigen::Vector3d g;
    in.field->distance_and_gradient(from[k], g);
    if (n < min_segment_) {
      r[k] = 0.0;
      continue;
    }
    const Eigen::Vector3d e = u / n;
    r[k] = 1.0 - e.dot(g);
    if (jacobians == nullptr) continue;
    // d r / d u = -(I - e e^T) g / n;  d r / d p_i = -d r / d u - H^T e.
    const Eigen::Vector3d dr_du = -(g - e * e.dot(g)) / n;
    Eigen::Matrix3d hessian;
    for (int c = 0; c < 3; ++c) {
      Eigen::Vector3d step = Eigen::Vector3d::Zero(), gp, gm;
      step[c] = hessian_step_;
      in.field->distance_and_gradient(from[k] + step, gp);
      in.field->distance_and_gradient(from[k] - step, gm);
      hessian.col(c) = (gp - gm) / (2 * hessian_step_);
    }
    const Eigen::Vector3d dr_dfrom = -dr_du - hessian.transpose() * e;
    const Eigen::Vector3d* rows[2] = {&dr_dfrom, &dr_du};
    for (int s = 0; s < 2; ++s) {
      if (jacobians[s] != nullptr)
        write_point_derivative(jacobians[s] + k * kWaypointTangentDim, k, *rows[s]);
    }
  }
  return Status::kOk;
}

}  // namespace emma::costs
