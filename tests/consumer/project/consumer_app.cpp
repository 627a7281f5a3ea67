// Loads a manifest through the installed kernel, evaluates the project's own cost at the EE pose.
#include <iostream>

#include "emma/cost.hpp"
#include "emma/kernel/robot.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  try {
    const auto robot = emma::Robot::load(argv[1]);
    auto* cost = robot->find<emma::Cost>("reach");
    if (cost == nullptr) return 3;
    emma::Waypoint w;
    w.q = emma::JointVector::Zero(robot->model().dof());
    w.ee = robot->model().ee_pose_world(emma::to_isometry(w.base), w.q);
    const emma::Waypoint* stencil[] = {&w};
    emma::CostInput in;
    in.stencil = stencil;
    auto ws = cost->make_workspace(1);
    double r = 0.0;
    if (cost->evaluate(in, &r, nullptr, *ws) != emma::Status::kOk) return 4;
    std::cout << "consumer ok: dof " << robot->model().dof() << ", ee z " << w.ee.translation().z()
              << ", residual " << r << "\n";
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
