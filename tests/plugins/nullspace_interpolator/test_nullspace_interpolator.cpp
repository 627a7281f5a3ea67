// nullspace_interpolator (Algorithm 2, Eq. 18-21) through the plugin interface: inserted waypoints follow
// the EE interpolation and stay on the plane, a smooth path is untouched, Line 2's Jacobian-norm trigger,
// bad input. The projection's kinematics: test_nullspace_projection.cpp; elbow flips:
// test_nullspace_elbow_flip.cpp.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "nullspace_paths.hpp"

namespace emma {
namespace {

using namespace nullspace_test;  // the suite's helpers

TEST(NullspaceInterpolator, InsertedWaypointsFollowTheEeInterpolationAndStayOnThePlane) {
  const Loaded l = load();
  ASSERT_NE(l.interpolator, nullptr);
  const RobotModel& m = l.robot->model();
  const JointVector q0 = joints({0.3, -1.4, 1.6, -1.8, -1.5, 0.2});
  const JointVector q1 = q0 + joints({0.5, 0.4, -0.6, 0.3, 0.4, -0.5});
  const Waypoint a = consistent(m, Pose2{0.0, 0.0, 0.0}, q0, 0.0);
  Waypoint b = consistent(m, Pose2{0.3, 0.1, 0.2}, q1, 2.0);
  b.flags = kWaypointFixed;
  Path path = {a, b};
  const InterpolationReport report = l.interpolator->interpolate(path);
  ASSERT_EQ(report.status, Status::kOk) << to_string(report.status);
  EXPECT_GE(report.segments_refined, 1);
  EXPECT_EQ(report.waypoints_inserted, report.segments_refined * 7);
  ASSERT_EQ(path.size(), 2u + report.waypoints_inserted);
  EXPECT_EQ(path.front().q, q0);
  EXPECT_EQ(path.back().q, q1);
  EXPECT_EQ(path.back().flags, kWaypointFixed);
  double worst_ee = 0.0;
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    const Waypoint& w = path[i];
    EXPECT_EQ(w.flags, kWaypointInserted);  // only one end fixed: not copied
    EXPECT_GT(w.t, path[i - 1].t);
    worst_ee =
        std::max(worst_ee, pose_distance(w.ee, se3_interpolate(a.ee, b.ee, (w.t - a.t) / (b.t - a.t))));
  }
  EXPECT_LE(worst_ee, 1e-9);
  const Consistency c = measure(m, path);
  EXPECT_LE(c.plane, 1e-9);
  EXPECT_LE(c.ee_vs_base, 1e-9);
  EXPECT_LE(c.joint_step, 0.2);
  // The ends lie 7 cm sideways of each other (b is not where a drives to): the refinement shares that
  // slide evenly over the 8 steps instead of leaving it to the last one.
  EXPECT_EQ(report.segments_sliding, 0);
  const double slide = std::abs(nullspace::lateral_residual(to_isometry(b.base), a.base));
  double last_step = 0.0;
  {
    const Eigen::Isometry3d end = nullspace::chassis_pose(m, path.back().ee, path.back().q);
    last_step = std::abs(nullspace::lateral_residual(end, path[path.size() - 2].base));
  }
  EXPECT_GT(slide, 0.05);
  EXPECT_LE(c.lateral, 1.5 * slide / 8.0);
  EXPECT_LE(last_step, 1.5 * slide / 8.0);
  std::printf(
      "EE jump path: %d segments refined, %d inserted; EE off the SE(3) interpolation %.1e; base "
      "z/roll/pitch %.1e; sideways %.3f m between the ends, steps up to %.4f m (last %.4f); |EE - base (+) "
      "FK(q)| %.1e; max joint step %.3f rad\n",
      report.segments_refined, report.waypoints_inserted, worst_ee, c.plane, slide, c.lateral, last_step,
      c.ee_vs_base, c.joint_step);

  // The paper's first-order step alone: the EE's own rise/tilt between the ends is not compensated, so the
  // base leaves the plane by a first-order amount (reported, not a requirement of the method).
  const Loaded first = load_first_order();
  Path literal = {a, b};
  // The joints cannot change the EE's height and tilt relative to the chassis inside the null space, so
  // the part of q1 - q0 that does never shrinks: the last segment keeps a jump and the passes run out.
  const InterpolationReport literal_report = first.interpolator->interpolate(literal);
  EXPECT_TRUE(literal_report.status == Status::kOk || literal_report.status == Status::kNotConverged);
  const Consistency cl = measure(m, literal);
  std::printf(
      "  first-order only (correction_iterations 0): status %s, %d inserted, base z/roll/pitch up to %.1e, "
      "max change %.1e between neighbours, |EE - base (+) FK(q)| %.1e, max joint step %.3f\n",
      to_string(literal_report.status), literal_report.waypoints_inserted, cl.plane, cl.plane_step,
      cl.ee_vs_base, cl.joint_step);
}

// (3) Elbow-up -> elbow-down at the same EE pose and base: the flip is spread over inserted waypoints
// (the base swings so the arm can pass the elbow singularity with the EE held).

TEST(NullspaceInterpolator, SmoothPathIsUntouched) {
  const Loaded l = load();
  ASSERT_NE(l.interpolator, nullptr);
  const RobotModel& m = l.robot->model();
  const JointVector q0 = joints({0.1, -1.2, 1.4, -1.7, -1.5, 0.0});
  const JointVector dir = joints({0.03, -0.02, 0.03, 0.01, -0.03, 0.02});
  Path path;
  for (int k = 0; k < 25; ++k)
    path.push_back(consistent(m, Pose2{0.02 * k, 0.01 * k, 0.01 * k}, q0 + k * dir, 0.1 * k));
  const Path before = path;
  const InterpolationReport report = l.interpolator->interpolate(path);
  EXPECT_EQ(report.status, Status::kOk);
  EXPECT_EQ(report.segments_refined, 0);
  EXPECT_EQ(report.waypoints_inserted, 0);
  ASSERT_EQ(path.size(), before.size());
  for (std::size_t i = 0; i < path.size(); ++i) {
    EXPECT_TRUE(path[i].ee.isApprox(before[i].ee, 0.0));
    EXPECT_EQ(path[i].q, before[i].q);
    EXPECT_EQ(path[i].base.x, before[i].base.x);
    EXPECT_EQ(path[i].base.yaw, before[i].base.yaw);
    EXPECT_EQ(path[i].flags, before[i].flags);
  }
}

// The Jacobian-norm trigger of Line 2 alone: with max_joint_step out of the way, a segment refines only if
// the norms differ by more than delta_J.
TEST(NullspaceInterpolator, JacobianNormTriggerOfLineTwo) {
  RobotLoadOptions options;
  options.overrides.push_back({"interpolator", RawParameter{"max_joint_step", "100.0", "test", {}}});
  options.overrides.push_back({"interpolator", RawParameter{"delta_j", "0.05", "test", {}}});
  options.overrides.push_back({"interpolator", RawParameter{"max_passes", "1", "test", {}}});
  const Loaded l = load(options);
  const RobotModel& m = l.robot->model();
  const JointVector q0 = joints({0.3, -1.4, 1.6, -1.8, -1.5, 0.2});
  // Elbow bent more: the arm's lever arms shrink, so does ‖J‖_F.
  const JointVector q1 = q0 + joints({0.0, 0.0, 0.5, 0.0, 0.0, 0.0});
  const double dn = std::abs(m.jacobian(q0, JacobianFrame::kChassis).norm() -
                             m.jacobian(q1, JacobianFrame::kChassis).norm());
  ASSERT_GT(dn, 0.05);
  Path path = {consistent(m, Pose2{}, q0, 0.0), consistent(m, Pose2{}, q1, 1.0)};
  const InterpolationReport report = l.interpolator->interpolate(path);
  EXPECT_EQ(report.segments_refined, 1);
  EXPECT_EQ(path.size(), 9u);
  // Same path, threshold above the difference: untouched.
  RobotLoadOptions loose;
  loose.overrides.push_back({"interpolator", RawParameter{"max_joint_step", "100.0", "test", {}}});
  loose.overrides.push_back({"interpolator", RawParameter{"delta_j", std::to_string(dn * 1.01), "test", {}}});
  const Loaded l2 = load(loose);
  Path path2 = {consistent(m, Pose2{}, q0, 0.0), consistent(m, Pose2{}, q1, 1.0)};
  EXPECT_EQ(l2.interpolator->interpolate(path2).segments_refined, 0);
  EXPECT_EQ(path2.size(), 2u);
}

// Why max_joint_step exists: the three angular columns of a geometric Jacobian are unit axes, so ‖J‖_F >=
// sqrt(6) whatever q is, and the UR5e's lever arms add little. Over random configurations the spread of
// ‖J_b^e‖_F stays below the paper's delta_J = 3.0, so Line 2 alone never refines anything on this arm.
TEST(NullspaceInterpolator, PapersDeltaJCannotTriggerOnTheUr5e) {
  const Loaded l = load();
  const RobotModel& m = l.robot->model();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  double lo = HUGE_VAL, hi = 0.0;
  for (int k = 0; k < 100000; ++k) {
    JointVector q(6);
    for (int j = 0; j < 6; ++j) q[j] = u(rng);
    const double norm = m.jacobian(q, JacobianFrame::kChassis).norm();
    lo = std::min(lo, norm);
    hi = std::max(hi, norm);
  }
  EXPECT_GE(lo, std::sqrt(6.0) - 1e-12);
  EXPECT_LT(hi - lo, 3.0);
  std::printf("UR5e ‖J_b^e‖_F over 1e5 random q: %.3f .. %.3f (spread %.3f < delta_J 3.0)\n", lo, hi,
              hi - lo);
}

TEST(NullspaceInterpolator, NanInputIsRejectedAndThePathKept) {
  const Loaded l = load();
  const RobotModel& m = l.robot->model();
  const JointVector q0 = joints({0.3, -1.4, 1.6, -1.8, -1.5, 0.2});
  Path path = {consistent(m, Pose2{}, q0, 0.0),
               consistent(m, Pose2{}, q0 + JointVector::Constant(6, 0.5), 1)};
  path[1].q[3] = std::nan("");
  EXPECT_EQ(l.interpolator->interpolate(path).status, Status::kInvalidInput);
  EXPECT_EQ(path.size(), 2u);
  Path wrong_size = {consistent(m, Pose2{}, q0, 0.0), consistent(m, Pose2{}, q0, 1.0)};
  wrong_size[0].q.conservativeResize(5);
  EXPECT_EQ(l.interpolator->interpolate(wrong_size).status, Status::kInvalidInput);
  Path empty;
  EXPECT_EQ(l.interpolator->interpolate(empty).status, Status::kOk);
}

}  // namespace
}  // namespace emma
