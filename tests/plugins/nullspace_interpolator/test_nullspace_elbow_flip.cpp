// nullspace_interpolator (Algorithm 2) through an elbow flip: a branch switch at a fixed EE is refined, and
// on planned paths a folding target is reported while an extending one is refined.
#include <gtest/gtest.h>

#include <cstdio>

#include "nullspace_paths.hpp"

namespace emma {
namespace {

using namespace nullspace_test;  // the suite's helpers

class ElbowFlip : public ::testing::TestWithParam<const char*> {};

TEST_P(ElbowFlip, BranchSwitchAtAFixedEeIsRefined) {
  const std::string manifest = kSource + "/robots/" + GetParam() + "/manifest.yaml";
  const Loaded l = load({}, manifest);
  ASSERT_NE(l.interpolator, nullptr);
  ASSERT_NE(l.ik, nullptr);
  const RobotModel& m = l.robot->model();
  const Pose2 base{0.5, -0.2, 0.3};
  const JointVector q_up = joints({0.2, -1.3, 1.5, -1.8, -1.6, 0.4});
  const Eigen::Isometry3d world_T_chassis = to_isometry(base);
  const Eigen::Isometry3d world_T_ee = world_T_chassis * chassis_T_ee(m, q_up);
  IkRequest request;
  request.target =
      m.chassis_T_arm_base().inverse(Eigen::Isometry) * world_T_chassis.inverse(Eigen::Isometry) * world_T_ee;
  request.seed = &q_up;
  IkSolutions solutions;
  auto ws = l.ik->make_workspace();
  ASSERT_EQ(l.ik->solve(request, solutions, *ws), Status::kOk);
  std::uint32_t branch_up = kBranchUnknown;
  for (int s = 0; s < solutions.count; ++s)
    if ((solutions.items[s].q - q_up).cwiseAbs().maxCoeff() < 1e-9) branch_up = solutions.items[s].branch;
  ASSERT_NE(branch_up, kBranchUnknown);
  ASSERT_NE(branch_up & kBranchElbowUp, 0u) << "the seed configuration should be elbow-up";
  const JointVector* q_down = nullptr;
  for (int s = 0; s < solutions.count; ++s) {
    const IkSolution& sol = solutions.items[s];
    if (sol.branch != (branch_up ^ kBranchElbowUp) || m.first_limit_violation(sol.q) >= 0) continue;
    if (q_down == nullptr || (sol.q - q_up).cwiseAbs().maxCoeff() < (*q_down - q_up).cwiseAbs().maxCoeff())
      q_down = &sol.q;
  }
  ASSERT_NE(q_down, nullptr);
  ws.reset();

  Path path = {consistent(m, base, q_up, 0.0), consistent(m, base, *q_down, 1.0)};
  ASSERT_LE(pose_distance(path[0].ee, path[1].ee), 1e-9);
  const double flip = max_step(path[0], path[1]);
  const InterpolationReport report = l.interpolator->interpolate(path);
  ASSERT_TRUE(report.status == Status::kOk || report.status == Status::kNotConverged)
      << to_string(report.status);
  ASSERT_EQ(path.size(), 2u + report.waypoints_inserted);
  EXPECT_GE(report.segments_refined, 1);
  const Consistency c = measure(m, path);
  // Either smooth, or the report says the passes ran out.
  EXPECT_TRUE(c.joint_step <= 0.2 || report.status == Status::kNotConverged) << c.joint_step;
  EXPECT_LE(c.plane, 1e-9);
  EXPECT_LE(c.ee_vs_base, 1e-9);
  double worst_ee = 0.0, min_elbow = HUGE_VAL;
  for (const Waypoint& w : path) {
    worst_ee = std::max(worst_ee, pose_distance(w.ee, world_T_ee));
    min_elbow = std::min(min_elbow, std::abs(w.q[2]));
  }
  EXPECT_LE(worst_ee, 1e-9);
  std::printf(
      "%s elbow flip (largest joint jump %.3f rad, q3 %.3f -> %.3f, |J|_F %.3f -> %.3f): status %s, %d "
      "segments refined, %d inserted, max joint step after %.3f rad; base swings up to %.3f m and %.3f rad "
      "from its pose; closest to the elbow singularity |q3| = %.3f; base z/roll/pitch %.1e\n",
      GetParam(), flip, q_up[2], (*q_down)[2], m.jacobian(q_up, JacobianFrame::kChassis).norm(),
      m.jacobian(*q_down, JacobianFrame::kChassis).norm(), to_string(report.status), report.segments_refined,
      report.waypoints_inserted, c.joint_step, c.base_offset, c.yaw_offset, min_elbow, c.plane);

  const Loaded first = load_first_order(manifest);
  Path literal = {consistent(m, base, q_up, 0.0), consistent(m, base, *q_down, 1.0)};
  const InterpolationReport literal_report = first.interpolator->interpolate(literal);
  const Consistency cl = measure(m, literal);
  std::printf(
      "  first-order only: status %s, %d inserted, max joint step %.3f, base z/roll/pitch up to %.1e (step "
      "%.1e between neighbours)\n",
      to_string(literal_report.status), literal_report.waypoints_inserted, cl.joint_step, cl.plane,
      cl.plane_step);
}

INSTANTIATE_TEST_SUITE_P(Robots, ElbowFlip, ::testing::Values("raigor_ur5e", "raigor_ur10e"));

// (3b) The planner's elbow flip: the EE barely moves (0.45 m, 0.06 m up) while the arm switches from elbow
// down to elbow up (same shoulder and wrist labels), and the same flip with the EE and base held. ur_ik's
// shift_to_seed puts the other elbow's q3 at -1.63 + 2 pi = 4.65 (nearer A's 1.63 than -1.63 is), so the
// straight joint path folds the elbow through q3 = pi. There the wrist-1 point would be |l2 - l3| = 0.033 m
// from the shoulder in the arm plane, yet with the EE held and the chassis level it stays 0.10-0.16 m above
// or below it: no planar-base path exists, the projected steps die out at q3 ~ 2.3 (sJ is well conditioned
// there, P (q_B - q) -> 0) and more passes only pile waypoints onto that point. The refinement reports it
// as a dead end. The same pose with q3 in (-pi, pi] flips through full extension and is refined smoothly.
struct PlannerFlip {
  Waypoint a, b;
};

PlannerFlip planner_flip(const Loaded& l, bool hold_ee) {
  const RobotModel& m = l.robot->model();
  PlannerFlip f;
  f.a.ee = make_pose({2.896755097, -0.164368698, 0.544212091}, {-3.141538552, 0.000031720, -0.000029086});
  f.a.base = Pose2{2.581985363, -0.722742846, -0.414261083};
  f.a.q = joints({-1.084233594, -3.732940873, 1.631352686, -2.610744542, 1.570824054, 0.072330738});
  f.b.ee = make_pose({3.284655253, 0.039113648, 0.601004539}, {-3.141572616, 0.000011749, -0.000010774});
  f.b.base = Pose2{2.826517668, -0.542742943, -0.178574753};
  f.b.t = 1.0;
  if (hold_ee) {
    f.b.ee = f.a.ee;
    f.b.base = f.a.base;
  }
  auto ws = l.ik->make_workspace();
  const auto solve = [&](const Waypoint& w, IkSolutions& out) {
    IkRequest request;
    request.target = (to_isometry(w.base) * m.chassis_T_arm_base()).inverse(Eigen::Isometry) * w.ee;
    request.seed = &f.a.q;
    return l.ik->solve(request, out, *ws);
  };
  IkSolutions at_a, at_b;
  EXPECT_EQ(solve(f.a, at_a), Status::kOk);
  EXPECT_LE((at_a.items[0].q - f.a.q).cwiseAbs().maxCoeff(), 1e-6);
  const std::uint32_t branch = at_a.items[0].branch ^ kBranchElbowUp;
  EXPECT_EQ(solve(f.b, at_b), Status::kOk);
  bool found = false;
  for (int s = 0; s < at_b.count && !found; ++s) {
    if (at_b.items[s].branch != branch) continue;
    f.b.q = at_b.items[s].q;
    found = true;
  }
  EXPECT_TRUE(found);
  return f;
}

Eigen::Vector3d shoulder_point(const RobotModel& m) {
  // As emma_costs' shoulder_of(): the origin of the link the second chain joint moves, at q = 0.
  for (int l = 0; l < m.link_count(); ++l)
    if (m.links()[l].chain_joint == 1) return m.link_pose(l, JointVector::Zero(m.dof())).translation();
  ADD_FAILURE() << "no link is moved by the second chain joint";
  return Eigen::Vector3d::Zero();
}

class PlannerElbowFlip : public ::testing::TestWithParam<bool> {};

TEST_P(PlannerElbowFlip, FoldingTargetIsReportedAndExtendingOneIsRefined) {
  const bool hold_ee = GetParam();
  RobotLoadOptions options;
  options.overrides.push_back({"interpolator", RawParameter{"max_passes", "8", "test", {}}});
  const Loaded l = load(options);
  ASSERT_NE(l.interpolator, nullptr);
  ASSERT_NE(l.ik, nullptr);
  const RobotModel& m = l.robot->model();
  const PlannerFlip f = planner_flip(l, hold_ee);
  ASSERT_FALSE(HasFailure());
  // ur_ik keeps the elbow in [-pi, pi] (it does not seed-shift it): the flip it hands over can be made.
  ASSERT_LE(std::abs(f.b.q[2]), M_PI) << "ur_ik shifted the elbow";
  const char* name = hold_ee ? "fixed-EE" : "planner";

  // The same pose with the elbow 2 pi away (what a seed-shifted elbow gave before): reaching it means
  // folding the forearm through the upper arm. A dead end, reported at once, the segment left as it was.
  Waypoint folded = f.b;
  folded.q[2] += f.b.q[2] < 0.0 ? 2.0 * M_PI : -2.0 * M_PI;
  ASSERT_LE(pose_distance(m.fk(folded.q), m.fk(f.b.q)), 1e-12);
  Path folding = {f.a, folded};
  const InterpolationReport dead = l.interpolator->interpolate(folding);
  EXPECT_EQ(dead.status, Status::kUnreachable) << to_string(dead.status);
  EXPECT_EQ(dead.segments_failed, 1);
  EXPECT_EQ(dead.waypoints_inserted, 0);
  ASSERT_EQ(folding.size(), 2u);
  EXPECT_EQ(folding[1].q, folded.q);

  // As the IK gives it, q3 in [-pi, pi]: the elbow flips through full extension.
  const Waypoint b = f.b;
  Path path = {f.a, b};
  const double jump = max_step(path[0], path[1]);
  const InterpolationReport report = l.interpolator->interpolate(path);
  ASSERT_EQ(report.status, Status::kOk) << to_string(report.status);
  ASSERT_EQ(path.size(), 2u + report.waypoints_inserted);
  const Consistency c = measure(m, path);
  EXPECT_LE(c.joint_step, 0.2);
  EXPECT_LE(c.plane, 1e-9);
  EXPECT_LE(c.ee_vs_base, 1e-9);
  const Eigen::Vector3d shoulder = shoulder_point(m);
  double worst_ee = 0.0, min_elbow = HUGE_VAL, max_reach = 0.0;
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    const Waypoint& w = path[i];
    worst_ee = std::max(worst_ee, pose_distance(w.ee, se3_interpolate(f.a.ee, b.ee, w.t)));
    min_elbow = std::min(min_elbow, std::abs(w.q[2]));
    max_reach = std::max(max_reach, (chassis_T_ee(m, w.q).translation() - shoulder).norm());
  }
  EXPECT_LE(worst_ee, 1e-9);
  std::printf(
      "%s elbow flip (jump %.3f rad): with q3 = %.3f %s, %d segments failed; with q3 = %.3f %s, %d refined, "
      "%d inserted (%d with the base sliding sideways), max joint step %.3f rad, EE off its interpolation "
      "%.1e, base z/roll/pitch %.1e, base up to %.3f m / %.3f rad from A (B is %.3f m from A), closest to "
      "extension |q3| = %.3f, shoulder-EE distance up to %.3f m\n",
      name, jump, folded.q[2], to_string(dead.status), dead.segments_failed, b.q[2], to_string(report.status),
      report.segments_refined, report.waypoints_inserted, report.segments_sliding, c.joint_step, worst_ee,
      c.plane, c.base_offset, c.yaw_offset, std::hypot(b.base.x - f.a.base.x, b.base.y - f.a.base.y),
      min_elbow, max_reach);
}

INSTANTIATE_TEST_SUITE_P(EeMovingOrHeld, PlannerElbowFlip, ::testing::Bool());

// (4) A smooth path (joint steps 0.03 rad, no Jacobian jump) is left exactly as it was.

}  // namespace
}  // namespace emma
