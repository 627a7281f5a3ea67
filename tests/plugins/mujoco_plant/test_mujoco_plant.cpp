// mujoco_plant: the hull at rest on flat ground and on a ramp, shaken by the cleats only when driving, an
// obstacle in the arm's way, the
// chassis following tracked_plant's drive model, the arm's velocity servos and their torque limits, a slosh
// pendulum that hangs and swings, input and parameter checks, determinism (the same seed gives the same bits,
// another seed other noise) and an allocation-free step. The plant is the manifests' `mujoco` instance,
// enabled for these tests.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "emma/testing/allocation_counter.hpp"
#include "plant_sim.hpp"
#include "emma/kernel/robot.hpp"
#include "emma/sdk/world.hpp"
#include "emma/plant.hpp"

namespace emma {
namespace {

const std::string kManifest = std::string(EMMA_SOURCE_DIR) + "/robots/raigor_ur5e/manifest.yaml";
const std::string kUr10eManifest = std::string(EMMA_SOURCE_DIR) + "/robots/raigor_ur10e/manifest.yaml";

using Params = std::vector<std::pair<std::string, std::string>>;

// The elbow-up posture of the ablation (the EE 0.86 m ahead of the chassis centre).
JointVector posture() {
  JointVector q(6);
  q << 0.0, -1.2, 1.6, -0.4, 1.5708, 0.0;
  return q;
}

using Sim = test_support::PlantSim;

// `instance` of the manifest (enabled), its parameters with `params` on top, in `world`.
Sim load(const Params& params = {}, const World* world = nullptr, std::uint64_t seed = 1,
         const std::string& instance = "mujoco", const std::string& manifest = kManifest) {
  RobotLoadOptions options;
  options.world = world;
  options.enable = {"mujoco"};
  for (const auto& [key, yaml] : params) {
    RawParameter p;
    p.key = key;
    p.yaml = yaml;
    options.overrides.push_back({instance, p});
  }
  Sim sim;
  sim.robot = Robot::load(manifest, options);
  sim.plant = sim.robot->find<Plant>(instance);
  if (sim.plant == nullptr) throw std::runtime_error("no plant instance " + instance);
  sim.ws = sim.plant->make_workspace(seed);
  sim.command.qdot = JointVector::Zero(6);
  sim.reset(Pose2{0.0, 0.0, 0.0}, posture());
  return sim;
}

TEST(MujocoPlant, RestsOnFlatGroundWithTheArmHeld) {
  Sim sim = load();
  sim.run(1.0);
  const Eigen::Vector3d rpy = rotation_to_rpy(sim.state.world_T_chassis.linear());
  EXPECT_NEAR(sim.state.world_T_chassis.translation().z(), 0.0, 2e-4);  // the static sink is taken out
  EXPECT_LT(std::abs(rpy.x()), 1e-3);
  EXPECT_LT(std::abs(rpy.y()), 3e-3);  // the arm's weight ahead of the centre tips the hull forward a little
  EXPECT_LT((sim.state.q - posture()).cwiseAbs().maxCoeff(), 1e-4);  // gravity fed forward
  EXPECT_LT(sim.state.qdot.cwiseAbs().maxCoeff(), 1e-4);
}

TEST(MujocoPlant, ChassisFollowsTheDriveModelOfTrackedPlant) {
  // Both plants take the same (v, omega) through the same lag, slip and ICR model: on flat ground their
  // planar paths agree (the hull's small pitch under the arm tilts mujoco_plant's ground plane a little).
  Sim mujoco = load();
  Sim tracked = load({{"vibration_z", "0.0"}, {"vibration_roll", "0.0"}, {"vibration_pitch", "0.0"}}, nullptr,
                     1, "plant");
  for (Sim* s : {&mujoco, &tracked}) {
    s->command.v = 0.4;
    s->command.omega = 0.3;
    s->run(4.0);
  }
  const Eigen::Vector3d a = mujoco.state.world_T_chassis.translation();
  const Eigen::Vector3d b = tracked.state.world_T_chassis.translation();
  EXPECT_NEAR(a.x(), b.x(), 1e-4);
  EXPECT_NEAR(a.y(), b.y(), 1e-4);
  EXPECT_NEAR(rotation_to_rpy(mujoco.state.world_T_chassis.linear()).z(),
              rotation_to_rpy(tracked.state.world_T_chassis.linear()).z(), 1e-6);
  EXPECT_GT(a.norm(), 0.8);
}

TEST(MujocoPlant, CleatVibrationShakesTheHullOnlyWhenItDrives) {
  Sim sim = load();
  // How far the hull's corners move over `seconds`: heave, roll over half the gauge, pitch over half the
  // length, each as its range.
  const auto shake = [&](double seconds) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(HUGE_VAL), hi = -lo;
    for (int k = 0; k < std::lround(seconds / sim.plant->time_step()); ++k) {
      EXPECT_EQ(sim.step(), Status::kOk);
      const Eigen::Vector3d rpy = rotation_to_rpy(sim.state.world_T_chassis.linear());
      const Eigen::Vector3d x(sim.state.world_T_chassis.translation().z(), rpy.x(), rpy.y());
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
    const Eigen::Vector3d range = hi - lo;
    return range[0] + 0.36 * range[1] + 0.55 * range[2];
  };
  EXPECT_LT(shake(1.0), 1e-5);
  sim.command.v = 0.3;
  shake(1.0);
  // tracked_plant's cleat vibration (+-2 mm, +-2 mrad), followed through the foundation (its 3 Hz at
  // 0.3 m/s well below the 10 Hz bounce).
  EXPECT_GT(shake(2.0), 1.5e-3);
}

TEST(MujocoPlant, HullRidesTheTerrain) {
  World world;  // the manifest's distance field is built over its bounds
  world.resolution = 0.1;
  world.bounds.min = Eigen::Vector3d(-3.0, -3.0, -0.5);
  world.bounds.max = Eigen::Vector3d(3.0, 3.0, 1.5);
  Terrain& t = world.terrain;
  t.origin = Eigen::Vector2d(-3.0, -3.0);
  t.resolution = 0.05;
  t.nx = t.ny = 121;
  t.heights.assign(static_cast<std::size_t>(t.nx) * t.ny, 0.0);
  for (int iy = 0; iy < t.ny; ++iy)  // a ramp rising 0.1 m per m along y, under both tracks
    for (int ix = 0; ix < t.nx; ++ix) t.heights[iy * t.nx + ix] = 0.1 * (t.origin.y() + iy * t.resolution);
  Sim sim = load({}, &world);
  sim.reset(Pose2{0.0, 1.0, 0.0}, posture());
  sim.run(1.0);
  const Eigen::Vector3d rpy = rotation_to_rpy(sim.state.world_T_chassis.linear());
  EXPECT_NEAR(sim.state.world_T_chassis.translation().z(), 0.1, 2e-3);
  EXPECT_NEAR(rpy.x(), std::atan(0.1), 5e-3);  // left track (+y) higher: positive roll
}

TEST(MujocoPlant, AnObstacleStopsTheArm) {
  World world;  // a post ahead and to the left of the EE; the shoulder pans the arm into it
  world.resolution = 0.1;
  world.bounds.min = Eigen::Vector3d(-3.0, -3.0, -0.5);
  world.bounds.max = Eigen::Vector3d(3.0, 3.0, 1.5);
  WorldShape post;
  post.type = WorldShape::Type::kBox;
  post.pose.translation() =
      Eigen::Vector3d(0.753, 0.344, 0.7);  // on the EE's circle about the shoulder, 0.6 rad on
  post.size = Eigen::Vector3d(0.1, 0.1, 1.4);
  world.shapes.push_back(post);
  Sim free = load(), blocked = load({}, &world);
  for (Sim* s : {&free, &blocked}) {
    s->command.qdot[0] = 0.5;
    s->run(1.5);
  }
  EXPECT_GT(free.state.q[0], 0.7);
  EXPECT_LT(blocked.state.q[0], 0.6);
  EXPECT_GT(blocked.state.q[0], 0.1);
}

TEST(MujocoPlant, ServoFollowsASpeedCommandWithinItsDelay) {
  Sim sim = load();
  sim.command.qdot[0] = 0.5;  // shoulder pan
  sim.run(1.0);
  EXPECT_NEAR(sim.state.qdot[0], 0.5, 0.01);
  // 1 s at 0.5 rad/s, less the 14 ms dead time and the servo's own lag of a few tens of ms.
  EXPECT_NEAR(sim.state.q[0], 0.5 * (1.0 - 0.014), 0.03);
  EXPECT_LT(sim.state.q[0], 0.5);
}

TEST(MujocoPlant, TorqueLimitsLetAnOverloadedArmSag) {
  // 30 kg at the tool, 0.86 m out, needs about 250 N m at the shoulder: above the UR5e's 150 N m.
  Sim light = load({{"payload_mass", "2.0"}});
  Sim heavy = load({{"payload_mass", "30.0"}});
  light.run(1.0);
  heavy.run(1.0);
  EXPECT_LT(std::abs(light.state.q[1] - posture()[1]), 1e-3);
  EXPECT_GT(std::abs(heavy.state.q[1] - posture()[1]), 0.1);
}

TEST(MujocoPlant, SloshPendulumHangsStillAndStaysStableWhileTheHullTurns) {
  Sim sim = load({{"payload_mass", "0.28"},
                  {"payload_com", "[0, 0, 0.12]"},
                  {"slosh_mass", "0.06"},
                  {"slosh_length", "0.019"}});
  sim.run(0.5);
  EXPECT_LT((sim.state.q - posture()).cwiseAbs().maxCoeff(), 1e-4);
  sim.command.omega = 0.5;
  sim.run(1.0);
  EXPECT_EQ(sim.step(), Status::kOk);
}

TEST(MujocoPlant, RejectsBadCommandsAndParameters) {
  Sim sim = load();
  sim.command.v = std::nan("");
  EXPECT_EQ(sim.plant->step(sim.command, *sim.ws), Status::kInvalidInput);
  sim.command.v = 0.0;
  sim.command.qdot = JointVector::Zero(5);
  EXPECT_EQ(sim.plant->step(sim.command, *sim.ws), Status::kInvalidInput);
  PlantState bad;
  bad.q = JointVector::Zero(4);
  EXPECT_EQ(sim.plant->reset(bad, *sim.ws), Status::kInvalidInput);
  EXPECT_THROW(load({{"servo_stiffness", "[1, 2, 3]"}}), std::exception);
}

TEST(MujocoPlant, TheUr10eManifestLoadsItWithItsOwnGains) {
  Sim sim = load({}, nullptr, 1, "mujoco", kUr10eManifest);
  sim.run(1.0);
  EXPECT_LT((sim.state.q - posture()).cwiseAbs().maxCoeff(), 1e-3);
}

// Bitwise equality of the doubles of two measurements and states.
bool same_bits(const Sim& a, const Sim& b) {
  const auto same = [](const double* x, const double* y, std::size_t n) {
    return std::memcmp(x, y, n * sizeof(double)) == 0;
  };
  return same(a.state.world_T_chassis.data(), b.state.world_T_chassis.data(), 16) &&
         same(a.state.q.data(), b.state.q.data(), 6) &&
         same(a.measurement.world_T_chassis.data(), b.measurement.world_T_chassis.data(), 16) &&
         same(a.measurement.q.data(), b.measurement.q.data(), 6) &&
         same(a.measurement.chassis_twist.data(), b.measurement.chassis_twist.data(), 6);
}

TEST(MujocoPlant, SameSeedSameBitsOtherSeedOtherNoise) {
  Sim a = load({}, nullptr, 7), b = load({}, nullptr, 7), c = load({}, nullptr, 8);
  bool same = true, differs = false;
  for (int k = 0; k < 2000; ++k) {
    for (Sim* s : {&a, &b, &c}) {
      s->command.v = 0.3 * std::sin(0.002 * k);
      s->command.omega = 0.2;
      s->command.qdot[1] = 0.2 * std::cos(0.003 * k);
      ASSERT_EQ(s->step(), Status::kOk);
    }
    same = same && same_bits(a, b);
    differs = differs || !same_bits(a, c);
  }
  EXPECT_TRUE(same);
  EXPECT_TRUE(differs);
  // A reset starts the same run over.
  a.reset(Pose2{0.0, 0.0, 0.0}, posture());
  b.reset(Pose2{0.0, 0.0, 0.0}, posture());
  for (int k = 0; k < 100; ++k) {
    ASSERT_EQ(a.step(), Status::kOk);
    ASSERT_EQ(b.step(), Status::kOk);
  }
  EXPECT_TRUE(same_bits(a, b));
}

TEST(MujocoPlant, StepAllocatesNothing) {
  EMMA_REQUIRE_ALLOCATION_COUNTING();
  Sim sim = load({{"payload_mass", "0.28"}, {"slosh_mass", "0.06"}});
  sim.command.v = 0.3;
  sim.command.omega = 0.2;
  sim.command.qdot[2] = 0.1;
  sim.run(0.1);  // warm
  EXPECT_EQ(emma::testing::allocations_during([&] {
              for (int k = 0; k < 1000; ++k) {
                sim.plant->step(sim.command, *sim.ws);
                sim.plant->state(*sim.ws, sim.state);
                sim.plant->measure(*sim.ws, sim.measurement);
              }
            }),
            0);
}

}  // namespace
}  // namespace emma
