// Plugin nullspace_interpolator (Interpolator): Algorithm 2, joint-configuration interpolation with the EE
// held on its SE(3) interpolation and the joint-induced base motion kept in the XOY plane by the null-space
// projection of Eq. (18)-(21) (nullspace_projection.hpp). README.md beside this file gives the choices where
// the paper cannot be coded literally (trigger, insertion, planar correction, sideways motion, dead ends) and
// the parameters.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "emma/interpolator.hpp"
#include "emma/param_spec.hpp"
#include "emma/plugin_export.hpp"
#include "emma/sdk/math/so3.hpp"
#include "emma/sdk/robot_model.hpp"
#include "nullspace_projection.hpp"

namespace emma {
namespace {

const ParamSpec kParams[] = {
    real_param("delta_j", "3.0", "",
               "delta_J of Alg. 2 Line 2: refine a segment when the chassis-frame EE Jacobians' Frobenius "
               "norms differ by more")
        .at_least(0.0),
    int_param("steps", "7", "", "n of Alg. 2: waypoints inserted per refinement").range(1, 64),
    real_param("max_joint_step", "0.2", "rad",
               "also refine when a joint moves more than this between waypoints (our reading of 'until a "
               "smooth transition across the segment is achieved')")
        .at_least(1.0e-6),
    int_param("max_passes", "4", "", "whole-path refinement passes before giving up (status not_converged)")
        .range(1, 16),
    int_param("correction_iterations", "10", "",
              "Gauss-Newton steps that put the base back on the XOY plane exactly (0: Eq. 20 first-order "
              "step only)")
        .range(0, 100),
    real_param("correction_tolerance", "1.0e-10", "m",
               "largest base z / tilt left after the correction; more is status unreachable")
        .range(1.0e-15, 1.0),
    bool_param("nonholonomic", "true",
               "inserted base poses do not slide sideways (a tracked chassis); false: Eq. (18) as printed"),
    real_param("rank_tolerance", "1.0e-6", "",
               "singular values of sJ below this count as zero in the Eq. (21) inverse")
        .range(0.0, 1.0),
};

bool finite(const Waypoint& w) {
  return w.ee.matrix().allFinite() && w.q.allFinite() && std::isfinite(w.base.x) && std::isfinite(w.base.y) &&
         std::isfinite(w.base.yaw) && std::isfinite(w.t);
}

// Keeps the first failure: later statuses are consequences of it.
void fail(InterpolationReport& report, Status s) {
  if (report.status == Status::kOk) report.status = s;
}

class NullspaceInterpolator final : public Interpolator {
 public:
  explicit NullspaceInterpolator(const PluginContext& c) : model_(c.robot()) {
    if (model_ == nullptr)
      throw std::runtime_error("nullspace_interpolator needs the robot model (load it through a manifest)");
    const ParameterSet& p = c.parameters();
    delta_j_ = p.get_double("delta_j");
    steps_ = static_cast<int>(p.get_int("steps"));
    max_joint_step_ = p.get_double("max_joint_step");
    max_passes_ = static_cast<int>(p.get_int("max_passes"));
    correction_iterations_ = static_cast<int>(p.get_int("correction_iterations"));
    correction_tolerance_ = p.get_double("correction_tolerance");
    rank_tolerance_ = p.get_double("rank_tolerance");
    nonholonomic_ = p.get_bool("nonholonomic");
  }

  InterpolationReport interpolate(Path& path) const override {
    InterpolationReport report;
    for (const Waypoint& w : path) {
      if (w.q.size() != model_->dof() || !finite(w)) {
        report.status = Status::kInvalidInput;
        return report;
      }
    }
    if (path.size() < 2) return report;

    // ‖J_b^e(q)‖_F per waypoint (Alg. 2, Line 2), carried along with the path so each is computed once.
    std::vector<double> norms(path.size());
    for (std::size_t i = 0; i < path.size(); ++i)
      norms[i] = model_->jacobian(path[i].q, JacobianFrame::kChassis).norm();

    // failed[i]: the segment from waypoint i to i + 1 could not be refined. Its cause (limits, dead end)
    // does not change between passes, so retrying it would only count it again.
    std::vector<char> failed(path.size(), 0);
    const auto pending = [&](const Path& p, const std::vector<double>& n, const std::vector<char>& f,
                             std::size_t i) {
      return f[i] == 0 && needs_refinement(p[i], p[i + 1], n[i], n[i + 1]);
    };

    Path work = path;
    Path next;
    std::vector<double> next_norms;
    std::vector<char> next_failed;
    for (int pass = 0;; ++pass) {
      bool triggered = false;
      for (std::size_t i = 0; i + 1 < work.size() && !triggered; ++i)
        triggered = pending(work, norms, failed, i);
      if (!triggered) break;
      if (pass == max_passes_) {
        // Passes ran out with a segment still jumping: the path is valid but not as smooth as asked. An
        // earlier segment failure stays the status: it is the more specific diagnosis.
        fail(report, Status::kNotConverged);
        break;
      }
      next.clear();
      next_norms.clear();
      next_failed.clear();
      next.reserve(work.size() * 2);
      next_norms.reserve(work.size() * 2);
      next_failed.reserve(work.size() * 2);
      for (std::size_t i = 0; i < work.size(); ++i) {
        next.push_back(work[i]);
        next_norms.push_back(norms[i]);
        next_failed.push_back(failed[i]);
        if (i + 1 == work.size() || !pending(work, norms, failed, i)) continue;
        // A segment that cannot be refined (joint limits, no planar base, dead end) stays as it is and is
        // reported; the others are still refined, so the path returned is the best this stage can give.
        const std::size_t kept = next.size();
        InterpolationReport segment;
        refine_segment(work[i], work[i + 1], nonholonomic_, next, next_norms, segment);
        if (segment.status != Status::kOk && nonholonomic_) {
          next.resize(kept);
          next_norms.resize(kept);
          segment = InterpolationReport{};
          refine_segment(work[i], work[i + 1], false, next, next_norms, segment);
          if (segment.status == Status::kOk) ++report.segments_sliding;
        }
        next_failed.resize(next.size(), 0);
        if (segment.status != Status::kOk) {
          next.resize(kept);
          next_norms.resize(kept);
          next_failed.resize(kept);
          next_failed.back() = 1;
          fail(report, segment.status);
          ++report.segments_failed;
          continue;
        }
        ++report.segments_refined;
        report.waypoints_inserted += steps_;
      }
      work.swap(next);
      norms.swap(next_norms);
      failed.swap(next_failed);
    }
    path.swap(work);
    return report;
  }

 private:
  bool needs_refinement(const Waypoint& a, const Waypoint& b, double norm_a, double norm_b) const {
    // Alg. 2, Line 2.
    if (std::abs(norm_a - norm_b) > delta_j_) return true;
    // Our reading of "until a smooth transition across the segment is achieved" (after Eq. 21).
    return (b.q - a.q).cwiseAbs().maxCoeff() > max_joint_step_;
  }

  // Alg. 2, Lines 3-13 for one segment: appends `steps_` waypoints strictly between a and b to `out`.
  void refine_segment(const Waypoint& a, const Waypoint& b, bool nonholonomic, Path& out,
                      std::vector<double>& out_norms, InterpolationReport& report) const {
    const int n = steps_;
    // Line 4, in SE(3): position linear, rotation R_a Exp(s Log(R_a^T R_b)).
    const so3::AngleAxis relative = so3::log_angle_axis(a.ee.linear().transpose() * b.ee.linear());
    const std::uint8_t flags = kWaypointInserted | (a.flags & b.flags & kWaypointFixed);

    JointVector q = a.q;
    Pose2 previous = a.base;
    // J_g^b, the chassis pose and ‖J_b^e‖_F at the current waypoint; after each step they are those of the
    // waypoint just inserted, which is the next step's "current" one (Alg. 2: q_i+a), so each is computed
    // once.
    Jacobian jb;
    Eigen::Isometry3d world_T_chassis;
    double norm = 0.0;
    nullspace::base_jacobian(*model_, a.ee, q, jb, world_T_chassis, &norm);
    for (int k = 1; k <= n; ++k) {
      const double s = static_cast<double>(k) / (n + 1);
      Waypoint w;
      w.ee.linear() = a.ee.linear() * so3::exp(so3::AngleAxis{s * relative.angle, relative.axis});
      w.ee.translation() = (1.0 - s) * a.ee.translation() + s * b.ee.translation();
      w.t = (1.0 - s) * a.t + s * b.t;
      w.flags = flags;

      // Line 3, remaining distance over remaining segments (n - k + 2 of them from the current waypoint).
      const JointVector dq_tilde = (b.q - q) / static_cast<double>(n - k + 2);
      // The sideways step this waypoint may take: what the segment's end still lies sideways of the current
      // base, shared evenly over the remaining steps. Zero when the ends are drivably aligned; otherwise an
      // even slide (a slight heading error the base controller steers out) instead of the whole offset in
      // the last step into x_i+1, which the chassis cannot follow.
      const double lateral_target =
          nonholonomic ? sideways_offset(previous, b.base) / static_cast<double>(n - k + 2) : 0.0;
      // Lines 7-9, Eq. (18)-(21): dq* = P dq~ with sJ at the current configuration.
      JointVector q_new = q + nullspace::project(constraint_rows(jb, world_T_chassis, previous, nonholonomic),
                                                 dq_tilde, rank_tolerance_);
      nullspace::base_jacobian(*model_, w.ee, q_new, jb, world_T_chassis, &norm);

      // Planar correction (see the file comment): Gauss-Newton on plane_residual at the new EE pose. The
      // minimum-norm step lies in the row space of the residual Jacobian, orthogonal to the null space the
      // projected step moved in.
      if (correction_iterations_ > 0) {
        double residual_norm =
            correction_residual(world_T_chassis, previous, nonholonomic, lateral_target).norm();
        for (int it = 0; it < correction_iterations_ && residual_norm > correction_tolerance_; ++it) {
          q_new -= nullspace::min_norm_solve(
              correction_jacobian(jb, world_T_chassis, previous, nonholonomic),
              correction_residual(world_T_chassis, previous, nonholonomic, lateral_target), rank_tolerance_);
          nullspace::base_jacobian(*model_, w.ee, q_new, jb, world_T_chassis, &norm);
          residual_norm = correction_residual(world_T_chassis, previous, nonholonomic, lateral_target).norm();
        }
        if (!std::isfinite(residual_norm)) return fail(report, Status::kDiverged);
        // No configuration near the projected one keeps this EE pose with a planar base.
        if (residual_norm > correction_tolerance_) return fail(report, Status::kUnreachable);
      }

      // Lines 10-13: base pose from FK, the planar part of world_T_chassis (the paper plans the base in
      // SE(2)); yaw unwrapped against the previous waypoint so the path's yaw stays continuous.
      const Pose2 planar = planar_pose(world_T_chassis);
      w.base = Pose2{planar.x, planar.y, previous.yaw + wrap_angle(planar.yaw - previous.yaw)};
      w.q = q_new;
      if (!finite(w) || !std::isfinite(norm)) return fail(report, Status::kDiverged);
      if (model_->first_limit_violation(q_new) >= 0) return fail(report, Status::kJointLimits);

      out.push_back(w);
      out_norms.push_back(norm);
      q = q_new;
      previous = w.base;
    }

    // Dead end (see the file comment). Were nothing projected away, the stepping would leave 1/(n+1) of
    // the jump to the last segment; a gap that has not come down by half of that reduction means the
    // projection is removing (nearly) all of (q_i+1 - q): q is closing in on the point of the constraint
    // set nearest q_i+1, not on q_i+1. Segments whose last gap is already small enough are fine either way.
    // Only with the planar correction: the first-order step alone is not confined to that set (its base
    // leaves the plane), and that mode is kept as the paper prints it, passes running out included.
    const double gap_before = (b.q - a.q).cwiseAbs().maxCoeff();
    const double gap_after = (b.q - q).cwiseAbs().maxCoeff();
    const double aimed = 1.0 / (n + 1);
    if (correction_iterations_ > 0 && gap_after > max_joint_step_ &&
        gap_after > 0.5 * (1.0 + aimed) * gap_before)
      return fail(report, Status::kUnreachable);
  }

  // The rows the projected step must not move (Eq. 18's sJ, and the sideways row when nonholonomic), at the
  // configuration of `jb` relative to the previous waypoint's base.
  static nullspace::ConstraintJacobian constraint_rows(const Jacobian& jb,
                                                       const Eigen::Isometry3d& world_T_chassis,
                                                       const Pose2& previous, bool nonholonomic) {
    nullspace::ConstraintJacobian a(nonholonomic ? 4 : 3, jb.cols());
    a.topRows<3>() = nullspace::plane_rows(jb);
    if (nonholonomic) a.row(3) = nullspace::lateral_jacobian(jb, world_T_chassis, previous);
    return a;
  }

  // The planar correction's residual and its Jacobian (the sideways displacement is included when
  // nonholonomic).
  static nullspace::ConstraintVector correction_residual(const Eigen::Isometry3d& world_T_chassis,
                                                         const Pose2& previous, bool nonholonomic,
                                                         double lateral_target) {
    nullspace::ConstraintVector r(nonholonomic ? 4 : 3);
    r.head<3>() = nullspace::plane_residual(world_T_chassis);
    if (nonholonomic) r[3] = nullspace::lateral_residual(world_T_chassis, previous) - lateral_target;
    return r;
  }
  static nullspace::ConstraintJacobian correction_jacobian(const Jacobian& jb,
                                                           const Eigen::Isometry3d& world_T_chassis,
                                                           const Pose2& previous, bool nonholonomic) {
    nullspace::ConstraintJacobian a(nonholonomic ? 4 : 3, jb.cols());
    a.topRows<3>() = nullspace::plane_residual_jacobian(jb, world_T_chassis);
    if (nonholonomic) a.row(3) = nullspace::lateral_jacobian(jb, world_T_chassis, previous);
    return a;
  }

  const RobotModel* model_;
  double delta_j_ = 3.0;
  int steps_ = 7;
  double max_joint_step_ = 0.2;
  int max_passes_ = 4;
  int correction_iterations_ = 10;
  double correction_tolerance_ = 1e-10;
  double rank_tolerance_ = 1e-6;
  bool nonholonomic_ = true;
};

const PluginDescriptor kPlugins[] = {
    describe<NullspaceInterpolator>("nullspace_interpolator",
                                    "Algorithm 2: refines segments with abrupt joint changes, EE on its "
                                    "SE(3) interpolation, base kept on the "
                                    "XOY plane by the null-space projection of Eq. (18)-(21)",
                                    kParams)};

}  // namespace
}  // namespace emma

EMMA_PLUGIN_LIBRARY("0.1.0", emma::kPlugins)
