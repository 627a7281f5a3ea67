// A simulated plant as the plant tests drive it: the robot that holds it, a workspace, the command, and the
// true state and the measurement after every reset and step.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "emma/kernel/robot.hpp"
#include "emma/plant.hpp"

namespace emma::test_support {

struct PlantSim {
  std::unique_ptr<Robot> robot;
  const Plant* plant = nullptr;
  std::unique_ptr<Workspace> ws;
  PlantCommand command;
  PlantState state;
  PlantMeasurement measurement;

  int dof() const { return robot->model().dof(); }
  Status step() {
    const Status s = plant->step(command, *ws);
    plant->state(*ws, state);
    plant->measure(*ws, measurement);
    return s;
  }
  void run(double seconds) {
    const int n = static_cast<int>(std::lround(seconds / plant->time_step()));
    for (int k = 0; k < n; ++k) ASSERT_EQ(step(), Status::kOk);
  }
  // Resets at a planar pose (z, roll, pitch from the terrain) with the arm at q (zero if empty).
  void reset(const Pose2& base, JointVector q = {}) {
    PlantState initial;
    initial.world_T_chassis = to_isometry(base);
    initial.q = q.size() == 0 ? JointVector::Zero(dof()) : q;
    ASSERT_EQ(plant->reset(initial, *ws), Status::kOk);
    plant->state(*ws, state);
    plant->measure(*ws, measurement);
  }
  Eigen::Vector3d body_velocity() const {
    return state.world_T_chassis.linear().transpose() * state.chassis_twist.head<3>();
  }
  Eigen::Vector3d rpy() const { return rotation_to_rpy(state.world_T_chassis.linear()); }
};

}  // namespace emma::test_support
