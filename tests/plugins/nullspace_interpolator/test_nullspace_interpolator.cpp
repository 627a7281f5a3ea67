// nullspace_interpolator (Algorithm 2, Eq. 18-21): the base Jacobian by finite differences, the null-space
// property of the projected step, and the refined paths through the plugin interface.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>

#include "emma/ik_solver.hpp"
#include "emma/interpolator.hpp"
#include "emma/kernel/robot.hpp"
#include "nullspace_projection.hpp"

namespace emma {
namespace {

const std::string kSource = EMMA_SOURCE_DIR;
const std::string kManifest = kSource + "/robots/raigor_ur5e/manifest.yaml";

Eigen::Isometry3d chassis_T_ee(const RobotModel& m, const JointVector& q) {
  return m.chassis_T_arm_base() * m.fk(q);
}

// A waypoint whose EE is its base (+) FK(q), as a planner hands them over.
Waypoint consistent(const RobotModel& m, const Pose2& base, const JointVector& q, double t) {
  Waypoint w;
  w.base = base;
  w.q = q;
  w.t = t;
  w.ee = to_isometry(base) * chassis_T_ee(m, q);
  return w;
}

JointVector joints(std::initializer_list<double> values) {
  JointVector q(static_cast<int>(values.size()));
  int i = 0;
  for (double v : values) q[i++] = v;
  return q;
}

// Uniform SE(3) interpolation: position linear, rotation R_a Exp(s Log(R_a^T R_b)).
Eigen::Isometry3d se3_interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s) {
  const Eigen::AngleAxisd rel(a.linear().transpose() * b.linear());
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = a.linear() * Eigen::AngleAxisd(s * rel.angle(), rel.axis()).toRotationMatrix();
  out.translation() = (1 - s) * a.translation() + s * b.translation();
  return out;
}

double pose_distance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return std::max((a.translation() - b.translation()).norm(),
                  Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle());
}

double max_step(const Waypoint& a, const Waypoint& b) {
  return (b.q - a.q).cwiseAbs().maxCoeff();
}

struct Loaded {
  std::unique_ptr<Robot> robot;
  const Interpolator* interpolator = nullptr;
  const IkSolver* ik = nullptr;
};

Loaded load(const RobotLoadOptions& options = {}, const std::string& manifest = kManifest) {
  Loaded l;
  l.robot = Robot::load(manifest, options);
  l.interpolator = l.robot->find<Interpolator>("interpolator");
  l.ik = l.robot->find<IkSolver>("ik");
  return l;
}

// The paper's first-order step alone (no planar correction).
Loaded load_first_order(const std::string& manifest = kManifest) {
  RobotLoadOptions options;
  options.overrides.push_back({"interpolator", RawParameter{"correction_iterations", "0", "test", {}}});
  return load(options, manifest);
}

// What test (2) measures over a refined path.
struct Consistency {
  double plane = 0.0;        // max |z|, |roll|, |pitch| of world_T_chassis = EE (+) FK(q)^-1
  double ee_vs_base = 0.0;   // max distance between EE and to_isometry(base) (+) FK(q)
  double plane_step = 0.0;   // max change of z/roll/pitch between neighbours
  double joint_step = 0.0;   // max joint step between neighbours
  double base_offset = 0.0;  // max |(x, y)| distance of an inserted base from the first waypoint's
  double yaw_offset = 0.0;
  double lateral = 0.0;  // max sideways base step into an inserted waypoint (nullspace::lateral_residual), m
};

Consistency measure(const RobotModel& m, const Path& path) {
  Consistency c;
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Waypoint& w = path[i];
    const Eigen::Isometry3d chassis = nullspace::chassis_pose(m, w.ee, w.q);
    const Eigen::Vector3d rpy = rotation_to_rpy(chassis.linear());
    const Eigen::Vector3d plane(chassis.translation().z(), rpy.x(), rpy.y());
    if (i > 0) {
      c.plane_step = std::max(c.plane_step, (plane - previous).cwiseAbs().maxCoeff());
      c.joint_step = std::max(c.joint_step, max_step(path[i - 1], w));
    }
    previous = plane;
    if ((w.flags & kWaypointInserted) == 0) continue;
    c.lateral = std::max(c.lateral, std::abs(nullspace::lateral_residual(chassis, path[i - 1].base)));
    c.plane = std::max(c.plane, plane.cwiseAbs().maxCoeff());
    c.ee_vs_base = std::max(c.ee_vs_base, pose_distance(w.ee, to_isometry(w.base) * chassis_T_ee(m, w.q)));
    c.base_offset =
        std::max(c.base_offset, std::hypot(w.base.x - path.front().base.x, w.base.y - path.front().base.y));
    c.yaw_offset = std::max(c.yaw_offset, std::abs(w.base.yaw - path.front().base.yaw));
  }
  return c;
}

// J_g^b (Eq. 18) against central differences of world_T_chassis(q) = world_T_ee * chassis_T_ee(q)^-1.
TEST(NullspaceProjection, BaseJacobianMatchesFiniteDifferences) {
  const Loaded l = load();
  const RobotModel& m = l.robot->model();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    JointVector q(6);
    for (int j = 0; j < 6; ++j) q[j] = u(rng);
    const Eigen::Isometry3d world_T_ee = to_isometry(Pose2{u(rng), u(rng), u(rng)}) * chassis_T_ee(m, q);
    Jacobian jb;
    Eigen::Isometry3d world_T_chassis;
    nullspace::base_jacobian(m, world_T_ee, q, jb, world_T_chassis);
    ASSERT_LE(pose_distance(world_T_chassis, nullspace::chassis_pose(m, world_T_ee, q)), 1e-12);
    constexpr double kH = 1e-6;
    for (int j = 0; j < 6; ++j) {
      JointVector qp = q, qm = q;
      qp[j] += kH;
      qm[j] -= kH;
      const Eigen::Isometry3d tp = nullspace::chassis_pose(m, world_T_ee, qp);
      const Eigen::Isometry3d tm = nullspace::chassis_pose(m, world_T_ee, qm);
      Twist fd;
      fd.head<3>() = (tp.translation() - tm.translation()) / (2 * kH);
      const Eigen::AngleAxisd w(tp.linear() * tm.linear().transpose());  // world-frame rotation increment
      fd.tail<3>() = w.angle() * w.axis() / (2 * kH);
      worst = std::max(worst, (fd - jb.col(j)).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LE(worst, 1e-7);
  std::printf("J_g^b vs central differences: max error %.2e\n", worst);
}

// Eq. (18)-(21): a step eps * P v moves the base's z, roll, pitch at O(eps^2) only, x, y, yaw at O(eps).
// `cols` orthonormal columns of length `rows` (Gram-Schmidt on normal samples).
Eigen::MatrixXd orthonormal_columns(int rows, int cols, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd q(rows, cols);
  for (int c = 0; c < cols; ++c) {
    Eigen::VectorXd v(rows);
    for (int r = 0; r < rows; ++r) v[r] = n(rng);
    for (int k = 0; k < c; ++k) v -= q.col(k).dot(v) * q.col(k);
    q.col(c) = v.normalized();
  }
  return q;
}

// min_norm_solve's two ways (Cholesky where every direction is kept, the eigen-decomposition near a rank
// loss) against the truncated pseudo-inverse of A = U diag(sigma) V^T built from known singular values: all
// kept, one zero (a rank loss), one 1e-8 (below the tolerance: dropped).
TEST(NullspaceProjection, MinimumNormSolveIsTheTruncatedPseudoInverse) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> sigma_of(0.1, 2.0);
  std::normal_distribution<double> n(0.0, 1.0);
  const double tolerance = 1e-6;
  for (int trial = 0; trial < 300; ++trial) {
    const int rows = 3 + trial % 2;
    const Eigen::MatrixXd u = orthonormal_columns(rows, rows, rng), v = orthonormal_columns(6, rows, rng);
    Eigen::VectorXd sigma(rows), b(rows);
    for (int k = 0; k < rows; ++k) {
      sigma[k] = sigma_of(rng);
      b[k] = n(rng);
    }
    const int kind = trial % 3;  // 0 full rank, 1 a zero singular value, 2 one below the tolerance
    if (kind == 1) sigma[rows - 1] = 0.0;
    if (kind == 2) sigma[rows - 1] = 1e-8;
    const nullspace::ConstraintJacobian a = u * sigma.asDiagonal() * v.transpose();
    Eigen::VectorXd inverse(rows);
    for (int k = 0; k < rows; ++k) inverse[k] = sigma[k] > tolerance ? 1.0 / sigma[k] : 0.0;
    const Eigen::VectorXd expected = v * inverse.asDiagonal() * u.transpose() * b;
    const JointVector x = nullspace::min_norm_solve(a, nullspace::ConstraintVector(b), tolerance);
    ASSERT_LE((x - expected).norm(), 1e-8 * std::max(1.0, expected.norm())) << "trial " << trial;
    if (kind == 0) {
      EXPECT_LE((a * x - b).norm(), 1e-9) << "trial " << trial;
    }
  }
}

TEST(NullspaceProjection, ProjectedStepLeavesThePlaneOnlyAtSecondOrder) {
  const Loaded l = load();
  const RobotModel& m = l.robot->model();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  std::normal_distribution<double> n(0.0, 1.0);
  double worst_ratio_constrained = 0.0, worst_in_row_space = 0.0, worst_second_order_coefficient = 0.0;
  int moved_in_plane = 0;
  constexpr int kTrials = 200;
  for (int trial = 0; trial < kTrials; ++trial) {
    JointVector q(6), v(6);
    for (int j = 0; j < 6; ++j) {
      q[j] = u(rng);
      v[j] = n(rng);
    }
    v.normalize();
    const Eigen::Isometry3d world_T_ee = to_isometry(Pose2{u(rng), u(rng), u(rng)}) * chassis_T_ee(m, q);
    Jacobian jb;
    Eigen::Isometry3d world_T_chassis;
    nullspace::base_jacobian(m, world_T_ee, q, jb, world_T_chassis);
    const nullspace::ConstraintJacobian sj = nullspace::plane_rows(jb);
    const JointVector pv = nullspace::project(sj, v, 1e-6);
    worst_in_row_space = std::max(worst_in_row_space, (sj * pv).cwiseAbs().maxCoeff());
    // P is a projector: P P v = P v.
    ASSERT_LE((nullspace::project(sj, pv, 1e-6) - pv).norm(), 1e-12);
    const auto change = [&](double eps, Eigen::Vector3d& constrained, Eigen::Vector3d& free) {
      const Eigen::Isometry3d t = nullspace::chassis_pose(m, world_T_ee, q + eps * pv);
      const Eigen::Vector3d rpy = rotation_to_rpy(t.linear());
      constrained = Eigen::Vector3d(t.translation().z(), rpy.x(), rpy.y());
      const Eigen::Vector3d rpy0 = rotation_to_rpy(world_T_chassis.linear());
      free = Eigen::Vector3d(t.translation().x() - world_T_chassis.translation().x(),
                             t.translation().y() - world_T_chassis.translation().y(),
                             wrap_angle(rpy.z() - rpy0.z()));
    };
    Eigen::Vector3d c1, f1, c2, f2;
    change(1e-2, c1, f1);
    change(1e-3, c2, f2);
    // Second order: ten times smaller eps, a hundred times smaller change (up to third-order terms).
    if (c1.norm() > 1e-12) worst_ratio_constrained = std::max(worst_ratio_constrained, c2.norm() / c1.norm());
    worst_second_order_coefficient = std::max(worst_second_order_coefficient, c2.norm() / 1e-6);
    // First order in general: the free coordinates scale by ten.
    if (f1.norm() > 1e-4 && std::abs(f2.norm() / f1.norm() - 0.1) < 0.01) ++moved_in_plane;
  }
  EXPECT_LE(worst_in_row_space, 1e-12);
  EXPECT_LE(worst_ratio_constrained, 0.012);
  EXPECT_GE(moved_in_plane, kTrials * 9 / 10);
  std::printf(
      "projected step: |sJ P v| <= %.1e; z/roll/pitch change ratio for eps 1e-2 -> 1e-3: <= %.4f "
      "(second order: 0.01), |change| / eps^2 <= %.2f; x/y/yaw first order in %d of %d trials\n",
      worst_in_row_space, worst_ratio_constrained, worst_second_order_coefficient, moved_in_plane, kTrials);
}

// A path whose joints jump (0.6 rad) while the EE moves 0.3 m and turns: refined, with (1) every inserted
// EE pose on the SE(3) interpolation of the original ends, and (2) every inserted waypoint consistent
// (EE = base (+) FK(q)) with the base on the XOY plane.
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
