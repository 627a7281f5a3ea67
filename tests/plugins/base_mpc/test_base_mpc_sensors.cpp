// base_mpc's sensor guard (emma/controller.hpp: every controller checks every sensor first): the chassis MPC
// reads no encoder, yet a NaN or missing joint reading stops the chassis with an error status, as a NaN base
// pose does, and the MPC tracks again once the readings are sane.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "emma/controller.hpp"
#include "emma/kernel/robot.hpp"

namespace emma {
namespace base_mpc_sensors_test {

constexpr double kTick = 1e-3;  // s

struct Mpc {
  std::unique_ptr<Robot> robot =
      Robot::load(std::string(EMMA_SOURCE_DIR) + "/robots/raigor_ur5e/manifest.yaml");
  const Controller* controller = robot->find<Controller>("base_mpc");
  std::unique_ptr<Workspace> workspace = controller->make_workspace();
  Path path;
  Mpc() {
    for (int i = 0; i <= 50; ++i) {  // 5 s straight ahead at 0.3 m/s
      Waypoint& w = path.emplace_back();
      w.t = 0.1 * i;
      w.base = Pose2{0.03 * i, 0.0, 0.0};
    }
  }
};

// The chassis 5 cm behind its reference at t: the MPC drives forwards.
ControllerInput behind(double t, int dof) {
  ControllerInput in;
  in.t = t;
  in.world_T_chassis = to_isometry(Pose2{0.3 * t - 0.05, 0.0, 0.0});
  in.chassis_twist << 0.3, 0.0, 0.0, 0.0, 0.0, 0.0;
  in.q = JointVector::Zero(dof);
  in.qdot = JointVector::Zero(dof);
  return in;
}

TEST(BaseMpcSensors, ABadEncoderReadingStopsTheChassisUntilTheReadingsAreSane) {
  Mpc mpc;
  ASSERT_NE(mpc.controller, nullptr);
  ASSERT_EQ(mpc.controller->reset(view(mpc.path), *mpc.workspace), Status::kOk);
  const int dof = mpc.robot->model().dof();
  ControllerOutput out;
  for (int k = 0; k < 100; ++k)
    ASSERT_EQ(mpc.controller->tick(behind(k * kTick, dof), out, *mpc.workspace), Status::kOk);
  ASSERT_GT(out.v, 0.1);

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const char* what[] = {"a NaN encoder", "a NaN joint velocity", "an Inf encoder",
                        "encoders of one joint too few"};
  for (int bad = 0; bad < 4; ++bad) {
    ControllerInput in = behind(0.1, dof);
    if (bad == 0) in.q[2] = nan;
    if (bad == 1) in.qdot[5] = nan;
    if (bad == 2) in.q[0] = std::numeric_limits<double>::infinity();
    if (bad == 3) in.q = in.qdot = JointVector::Zero(dof - 1);
    out.v = out.omega = 1.0;
    EXPECT_EQ(mpc.controller->tick(in, out, *mpc.workspace), Status::kInvalidInput) << what[bad];
    EXPECT_EQ(out.v, 0.0) << what[bad];
    EXPECT_EQ(out.omega, 0.0) << what[bad];
    EXPECT_EQ(out.channels, kChannelBase) << what[bad];
  }
  // Sane again: it solves afresh from the measured state and drives on.
  for (int k = 101; k < 200; ++k)
    ASSERT_EQ(mpc.controller->tick(behind(k * kTick, dof), out, *mpc.workspace), Status::kOk) << k;
  EXPECT_GT(out.v, 0.1);
}

}  // namespace base_mpc_sensors_test
}  // namespace emma
