// redyn (the ReDyn baseline) on ideal kinematics (the chassis integrates (v, omega) as a unicycle, the joints
// their commands) and once closed loop on the plant: the EE servo, the chassis drawn along its planned path
// while the EE is held, the joint-limit and distance dampers, the speed limits, the sensor guard, and the
// execution loop's rule of one controller per chassis.
#include <gtest/gtest.h>

#include <cmath>

#include "emma/controller.hpp"
#include "emma/distance_field.hpp"
#include "emma/kernel/execution.hpp"
#include "emma/kernel/reference.hpp"
#include "emma/kernel/robot.hpp"
#include "emma/kernel/scenario.hpp"
#include "sensor_faults.hpp"

namespace emma {
namespace {

constexpr double kDt = 1e-3;
const std::string kSource = EMMA_SOURCE_DIR;
const JointVector kQ0 = (JointVector(6) << 0.0, -1.2, 1.6, -0.4, 1.5708, 0.0).finished();

// The ablation's posture (EE 0.86 m ahead of the chassis centre, gripper forward) on a still or moving base.
struct Fixture {
  explicit Fixture(const std::string& scenario = "") {
    if (scenario.empty()) {
      robot = Robot::load(kSource + "/robots/raigor_ur5e/manifest.yaml");
    } else {
      loaded = load_scenario(kSource + "/tests/data/good/" + scenario);
      robot = load_robot(loaded);
    }
    redyn = robot->find<Controller>("redyn");
  }
  Scenario loaded;
  std::unique_ptr<Robot> robot;
  const Controller* redyn = nullptr;
  const RobotModel& model() const { return robot->model(); }
};

// A reference whose base drives straight along x at `speed` (from `x0`) for `seconds`, the arm fixed at `q`
// (the EE carried along), waypoints every 0.1 s.
Path carried_path(const Fixture& f, const JointVector& q, double x0, double speed, double seconds) {
  Path p;
  for (int k = 0; k * 0.1 <= seconds + 1e-9; ++k) {
    Waypoint w;
    w.t = 0.1 * k;
    w.base = Pose2{x0 + speed * w.t, 0.0, 0.0};
    w.q = q;
    w.ee = f.model().ee_pose_world(to_isometry(w.base), q);
    p.push_back(w);
  }
  return p;
}

// The EE held in the world at its pose at t = 0 while the chassis' path stands for `start` s and then drives
// straight on at 0.1 m/s, `seconds` long.
Path held_path(const Fixture& f, double seconds, double start) {
  std::vector<double> times;
  for (int k = 0; k * 0.1 <= seconds + 1e-9; ++k) times.push_back(0.1 * k);
  return held_ee_path(
      *f.robot, std::vector<double>(kQ0.data(), kQ0.data() + 6), times,
      [start](double t) {
        return Pose2{0.1 * std::max(0.0, t - start), 0.0, 0.0};
      },
      "test");
}

struct Sim {
  Pose2 base;
  JointVector q;
  double worst_error = 0.0;  // m, largest |EE - reference| after `skip`
  double v_max = 0.0, omega_max = 0.0;
};

// Runs the controller for `seconds` on ideal kinematics from sim's state; `each(t, sim, reference EE)` is
// called every tick before the step. Returns the first status other than kOk.
template <class Each>
Status simulate(const Fixture& f, const Path& path, Sim& s, double seconds, double skip, Each&& each) {
  const Controller& c = *f.redyn;
  std::unique_ptr<Workspace> ws = c.make_workspace();
  EXPECT_EQ(c.reset(view(path), *ws), Status::kOk);
  ControllerInput in;
  ControllerOutput out;
  JointVector qdot = JointVector::Zero(6);
  double v = 0.0, omega = 0.0;
  for (int k = 0; k * kDt <= seconds; ++k) {
    in.t = k * kDt;
    in.world_T_chassis = to_isometry(s.base);
    in.chassis_twist << v * std::cos(s.base.yaw), v * std::sin(s.base.yaw), 0.0, 0.0, 0.0, omega;
    in.q = s.q;
    in.qdot = qdot;
    const Status status = c.tick(in, out, *ws);
    if (status != Status::kOk) return status;
    EXPECT_EQ(out.channels, kChannelBase | kChannelArm);
    ReferenceCursor cursor;
    ReferenceSample r;
    cursor.sample(view(path), in.t, r);
    const Eigen::Isometry3d ee = f.model().ee_pose_world(in.world_T_chassis, s.q);
    if (in.t >= skip) s.worst_error = std::max(s.worst_error, (ee.translation() - r.ee.translation()).norm());
    each(in.t, s, ee);
    qdot = out.qdot_command;
    v = out.v;
    omega = out.omega;
    s.v_max = std::max(s.v_max, std::abs(v));
    s.omega_max = std::max(s.omega_max, std::abs(omega));
    s.q += kDt * qdot;
    s.base.x += kDt * v * std::cos(s.base.yaw);  // a tracked chassis: no sideways motion
    s.base.y += kDt * v * std::sin(s.base.yaw);
    s.base.yaw += kDt * omega;
  }
  return Status::kOk;
}

Status simulate(const Fixture& f, const Path& path, Sim& s, double seconds, double skip = 0.0) {
  return simulate(f, path, s, seconds, skip, [](double, const Sim&, const Eigen::Isometry3d&) {});
}

TEST(Redyn, DrivesTheChassisToCarryTheEeWithinTheSpeedLimits) {
  Fixture f;
  ASSERT_NE(f.redyn, nullptr);
  EXPECT_EQ(f.redyn->channels(), kChannelBase | kChannelArm);
  // 0.3 m/s from rest: the chassis accelerates within its 1 m/s^2 while the arm makes up the gap.
  const Path path = carried_path(f, kQ0, 0.0, 0.3, 4.0);
  Sim s{Pose2{}, kQ0};
  ASSERT_EQ(simulate(f, path, s, 4.0, 1.5), Status::kOk);
  EXPECT_LT(s.worst_error, 2e-3);
  EXPECT_NEAR(s.base.x, 1.2, 0.05);  // the chassis carried it, not the arm's reach
  EXPECT_LE(s.v_max, 0.5 + 1e-9);
  EXPECT_LE(s.omega_max, 1.0 + 1e-9);
  // A reference beyond the chassis' 0.5 m/s is not followed faster than that.
  Sim fast{Pose2{}, kQ0};
  EXPECT_EQ(simulate(f, carried_path(f, kQ0, 0.0, 0.8, 1.0), fast, 1.0), Status::kOk);
  EXPECT_LE(fast.v_max, 0.5 + 1e-9);
  EXPECT_LE(fast.omega_max, 1.0 + 1e-9);
}

TEST(Redyn, ServoClosesAnInitialPoseError) {
  Fixture f;
  const Path path = carried_path(f, kQ0, 0.0, 0.0, 3.0);
  Sim s{Pose2{}, kQ0};
  s.q[1] += 0.08;
  s.q[3] -= 0.05;
  const double initial =
      (f.model().ee_pose_world(Eigen::Isometry3d::Identity(), s.q).translation() - path[0].ee.translation())
          .norm();
  ASSERT_GT(initial, 0.03);
  double at_half_second = 0.0;
  ASSERT_EQ(simulate(f, path, s, 2.0, 1.5,
                     [&](double t, const Sim&, const Eigen::Isometry3d& ee) {
                       if (std::abs(t - 0.5) < 1e-9)
                         at_half_second = (ee.translation() - path[0].ee.translation()).norm();
                     }),
            Status::kOk);
  EXPECT_LT(at_half_second, 0.1 * initial);  // exponential at the 8/s gain: e^-4 = 0.02
  EXPECT_LT(s.worst_error, 1e-3);
}

TEST(Redyn, HoldsTheEeInTheWorldWhileTheChassisDrivesItsPath) {
  Fixture f;
  const Path path = held_path(f, 3.5, 0.0);
  Sim s{Pose2{}, kQ0};
  ASSERT_EQ(simulate(f, path, s, 3.5), Status::kOk);
  EXPECT_LT(s.worst_error, 2e-3);
  EXPECT_GT(s.base.x, 0.3);  // the chassis went on along its path, the arm held the EE
}

TEST(Redyn, HoldsTheEeClosedLoopOnThePlant) {
  Fixture f;
  // Standing for 0.5 s, then 0.1 m/s forward (through the plant's 0.25 s velocity lag, slip and cleats).
  const Path path = held_path(f, 4.0, 0.5);
  ExecutionSettings settings;
  settings.base_controller = "none";
  settings.arm_controller = "redyn";
  settings.settle = 0.0;
  const RunResult run = run_closed_loop(*f.robot, path, settings, "redyn", 3);
  ASSERT_EQ(run.status, Status::kOk) << run.stop_reason;
  double worst = 0.0;
  for (const RunSample& s : run.samples) {
    worst = std::max(worst, (s.ee.translation() - s.ee_reference.translation()).norm());
    ASSERT_LE(std::abs(s.v_command), 0.5 + 1e-9);
  }
  EXPECT_LT(worst, 0.015);  // 4 mm seen: the plant's lags, slip and cleat vibration against the servo
  EXPECT_GT(run.samples.back().chassis.translation().x(), 0.25);  // the whole-body command drove the plant
}

TEST(Redyn, JointLimitDamperStopsTheJointBeforeItsLimit) {
  Fixture f;
  const double upper = f.model().upper_limits()[5];
  JointVector start = kQ0, beyond = kQ0;
  start[5] = upper - 0.5;
  beyond[5] = upper + 0.5;  // the same pose as upper + 0.5 - 2 pi; the local servo heads the short way
  Path path = carried_path(f, beyond, 0.0, 0.0, 3.0);
  Sim s{Pose2{}, start};
  double highest = -HUGE_VAL;
  const Status status = simulate(f, path, s, 3.0, 0.0, [&](double, const Sim& now, const Eigen::Isometry3d&) {
    highest = std::max(highest, now.q[5]);
  });
  EXPECT_EQ(status, Status::kOk);
  EXPECT_LE(highest, upper - 0.1 + 1e-6);  // the damper's stop angle (joint_stop 0.1 rad)
  EXPECT_GT(highest, upper - 0.2);         // and it did get there
}

TEST(Redyn, DistanceDampersKeepTheEeAndTheHullOutsideTheirStopDistances) {
  Fixture f("redyn_obstacles.yaml");
  const auto* field = f.robot->find<DistanceField>("field");
  ASSERT_NE(field, nullptr);
  // The EE reference runs 0.5 m straight ahead into the box in front of it (the chassis still).
  const Eigen::Isometry3d ee0 = f.model().ee_pose_world(Eigen::Isometry3d::Identity(), kQ0);
  Path into(2);
  for (int i = 0; i < 2; ++i) {
    into[i].t = 5.0 * i;
    into[i].q = kQ0;
    into[i].ee = ee0;
    into[i].ee.translation().x() += 0.5 * i;
  }
  Sim s{Pose2{}, kQ0};
  double nearest = HUGE_VAL;
  EXPECT_EQ(simulate(f, into, s, 5.0, 0.0,
                     [&](double, const Sim&, const Eigen::Isometry3d& ee) {
                       nearest = std::min(nearest, field->distance(ee.translation()));
                     }),
            Status::kOk);
  EXPECT_GE(nearest, 0.1 - 2e-3);  // ee_stop
  EXPECT_LT(nearest, 0.1 + 0.02);  // it approached as far as allowed
  // The chassis' path backs it 0.4 m into the wall behind it (the arm fixed): the hull stops 0.2 m short.
  Sim b{Pose2{}, kQ0};
  double hull = HUGE_VAL;
  const Status status = simulate(f, carried_path(f, kQ0, 0.0, -0.2, 2.0), b, 3.0, 0.0,
                                 [&](double, const Sim& now, const Eigen::Isometry3d&) {
                                   for (const double y : {-0.44, 0.0, 0.44}) {
                                     const Eigen::Vector3d rear =
                                         to_isometry(now.base) * Eigen::Vector3d(-0.55, y, 0.23);
                                     hull = std::min(hull, field->distance(rear));
                                   }
                                 });
  EXPECT_EQ(status, Status::kOk);
  EXPECT_GE(hull, 0.2 - 2e-3);  // base_stop
  EXPECT_LT(hull, 0.2 + 0.03);
}

TEST(Redyn, NanInAnySensorStopsChassisAndArm) {
  Fixture f;
  const Path path = carried_path(f, kQ0, 0.0, 0.3, 2.0);
  std::unique_ptr<Workspace> ws = f.redyn->make_workspace();
  ASSERT_EQ(f.redyn->reset(view(path), *ws), Status::kOk);
  ControllerInput in;
  ControllerOutput out;
  in.q = kQ0;
  in.qdot = JointVector::Zero(6);
  in.q[1] += 0.05;
  ASSERT_EQ(f.redyn->tick(in, out, *ws), Status::kOk);
  ASSERT_GT(out.qdot_command.norm() + std::abs(out.v), 0.05);
  for (int which = 0; which < test_support::kSensorFaults; ++which) {
    EXPECT_EQ(f.redyn->tick(test_support::with_sensor_fault(in, which), out, *ws), Status::kDiverged)
        << which;
    EXPECT_EQ(out.qdot_command.size(), 6);
    EXPECT_EQ(out.qdot_command.norm(), 0.0) << which;
    EXPECT_EQ(out.v, 0.0) << which;
    EXPECT_EQ(out.omega, 0.0) << which;
  }
}

TEST(Redyn, OneControllerPerChassis) {
  Fixture f;
  ExecutionSettings settings;
  settings.arm_controller = "redyn";  // beside the default base_mpc
  try {
    check_execution(settings, *f.robot);
    ADD_FAILURE() << "a whole-body controller beside base_mpc was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("base_controller: none"), std::string::npos) << e.what();
  }
  EXPECT_THROW(run_closed_loop(*f.robot, carried_path(f, kQ0, 0.0, 0.0, 1.0), settings, "redyn", 1), Error);
  settings.base_controller = "none";
  EXPECT_NO_THROW(check_execution(settings, *f.robot));
  // Per variant: the EMMa pair (f3b on the arm, base_mpc on the chassis) beside ReDyn alone.
  ExecutionVariant emma, redyn;
  emma.arm_controller = "f3b";
  redyn.arm_controller = "redyn";
  redyn.base_controller = "none";
  settings.base_controller = "base_mpc";
  settings.arm_controller = "f3b";
  settings.variants = {emma, redyn};
  EXPECT_NO_THROW(check_execution(settings, *f.robot));
  settings.variants[1].base_controller = "base_mpc";
  EXPECT_THROW(check_execution(settings, *f.robot), ConfigError);
}

}  // namespace
}  // namespace emma
