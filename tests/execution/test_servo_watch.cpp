// The servo watch (kernel/src/execution_servo_watch.cpp) on one joint behind a servo like the plant's (14 ms
// dead time, 20 ms first-order lag, 10 rad/s^2, the URDF's 3.14 rad/s): the healthy motions that the paper
// suite's controllers produce (a speed step, chatter, a joint pushed against its limit) are no fault; a
// joint that stands while commanded is, after the window and the patience.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>

#include "emma/kernel/robot.hpp"
#include "execution_servo_watch.hpp"

namespace emma {
namespace servo_watch_test {

constexpr double kDt = 1e-3;

struct Servo {
  double q = 0.0, speed = 0.0;
  std::deque<double> pipe = std::deque<double>(14, 0.0);  // dead time, ticks
  bool stuck = false;
  void step(double command, double upper) {
    pipe.push_back(command);
    const double delayed = pipe.front();
    pipe.pop_front();
    const double alpha = 1.0 - std::exp(-kDt / 0.02);
    speed += std::clamp(alpha * (delayed - speed), -10.0 * kDt, 10.0 * kDt);
    speed = std::clamp(speed, -M_PI, M_PI);
    if (!stuck) q = std::min(q + speed * kDt, upper);
  }
};

struct Watched {
  std::unique_ptr<Robot> robot =
      Robot::load(std::string(EMMA_SOURCE_DIR) + "/robots/raigor_ur5e/manifest.yaml");
  ExecutionSettings settings;
  int dof = robot->model().dof();
  // Runs `ticks` ticks of command(t) on joint 1 (the others stand, uncommanded); the first tick that
  // reports a fault, or -1.
  long run(long ticks, const std::function<double(double)>& command, Servo& servo,
           double* longest = nullptr) {
    loop::ServoWatch watch(settings, robot->model(), kDt);
    JointVector q = JointVector::Zero(dof), last = JointVector::Zero(dof);
    q[0] = servo.q;
    for (long k = 0; k < ticks; ++k) {
      double commanded = 0.0;
      const int failed = watch.update(k * kDt, q, last, true, commanded);
      if (failed >= 0) {
        EXPECT_EQ(failed, 0);
        return k;
      }
      last[0] = command(k * kDt);
      servo.step(last[0], robot->model().upper_limits()[0]);
      q[0] = servo.q;
    }
    if (longest != nullptr) *longest = watch.longest().seconds;
    return -1;
  }
};

TEST(ServoWatch, AJointThatStandsWhileCommandedIsAFaultAfterTheWindowAndThePatience) {
  Watched w;
  Servo servo;
  servo.stuck = true;
  const long found = w.run(
      2000, [](double) { return 0.3; }, servo);
  // The window fills at tick 200 (0.06 rad asked, above servo_command 0.04); 100 ticks of patience.
  EXPECT_EQ(found, std::lround((w.settings.servo_window + w.settings.servo_still_time) / kDt) - 1);
}

TEST(ServoWatch, AJointThatSticksMidMotionIsFoundWithinAWindowAndThePatience) {
  Watched w;
  Servo servo;
  const long stick = 1000;
  long k = 0;
  const long found = w.run(
      3000,
      [&](double t) {
        if (++k == stick) servo.stuck = true;
        return 0.5 * std::sin(t);
      },
      servo);
  ASSERT_GT(found, stick);
  EXPECT_LE(found - stick, std::lround((w.settings.servo_window + w.settings.servo_still_time) / kDt));
}

TEST(ServoWatch, ASpeedStepIsNoFault) {  // F3B at a window's start: 1.76 rad/s from rest
  Watched w;
  Servo servo;
  double longest = 0.0;
  EXPECT_EQ(w.run(
                3000, [](double t) { return t < 1.0 ? 0.0 : 1.76; }, servo, &longest),
            -1);
  EXPECT_LT(longest, 0.5 * w.settings.servo_still_time);
}

// A controller that chatters (+0.6 / -1.4 rad/s every 10 ms, as GP on the rugged inspection): the servo's
// acceleration limit cannot follow it and the joint keeps the 0.12 rad/s it had, 0.08 rad from the 0.2 s
// window's commands; it does not follow, yet it moves: no fault.
TEST(ServoWatch, ChatterTheServoCannotFollowIsNoFault) {
  Watched w;
  Servo servo;
  double longest = 0.0;
  const auto chatter = [](double t) { return t < 1.0 ? 0.12 : std::fmod(t, 0.02) < 0.01 ? 0.6 : -1.4; };
  EXPECT_EQ(w.run(5000, chatter, servo, &longest), -1);
  EXPECT_EQ(longest, 0.0);
  EXPECT_GT(servo.q, 0.12 * 4.0);  // it moved on
}

TEST(ServoWatch, AJointPushedAgainstItsLimitIsNoFault) {
  Watched w;
  Servo servo;
  servo.q = w.robot->model().upper_limits()[0] - 0.05;
  EXPECT_EQ(w.run(
                3000, [](double) { return 0.5; }, servo),
            -1);
  EXPECT_EQ(servo.q, w.robot->model().upper_limits()[0]);
}

}  // namespace servo_watch_test
}  // namespace emma
