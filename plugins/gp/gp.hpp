// The gp controller's class: its settings from the parameters and the steps of a solve. gp_controller.cpp
// holds the Controller interface and the solve loop, gp_qp.cpp the QP's assembly; README.md the method.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "emma/controller.hpp"
#include "emma/distance_field.hpp"
#include "emma/plugin_common/whole_body.hpp"
#include "emma/sdk/robot_model.hpp"
#include "gp_workspace.hpp"

namespace emma::gp {

class Gp final : public Controller {
 public:
  explicit Gp(const PluginContext& c)
      : model_(c.robot()),
        horizon_(static_cast<int>(c.parameters().get_int("horizon"))),
        dt_(c.parameters().get_double("dt")),
        period_(1.0 / c.parameters().get_double("rate_hz")),
        iterations_(static_cast<int>(c.parameters().get_int("iterations"))),
        w_position_(c.parameters().get_double("position_weight")),
        w_orientation_(c.parameters().get_double("orientation_weight")),
        fixed_factor_(c.parameters().get_double("fixed_weight_factor")),
        w_base_(c.parameters().get_double("base_position_weight")),
        w_yaw_(c.parameters().get_double("base_yaw_weight")),
        w_final_position_(c.parameters().get_double("final_position_weight")),
        w_final_orientation_(c.parameters().get_double("final_orientation_weight")),
        w_posture_(c.parameters().get_double("posture_weight")),
        w_joint_speed_(c.parameters().get_double("joint_speed_weight")),
        w_linear_speed_(c.parameters().get_double("linear_speed_weight")),
        w_angular_speed_(c.parameters().get_double("angular_speed_weight")),
        w_joint_rate_(c.parameters().get_double("joint_rate_weight")),
        w_linear_rate_(c.parameters().get_double("linear_rate_weight")),
        w_angular_rate_(c.parameters().get_double("angular_rate_weight")),
        damping_(c.parameters().get_double("damping")),
        w_obstacle_(c.parameters().get_double("obstacle_weight")),
        ee_clearance_(c.parameters().get_double("ee_clearance")),
        base_clearance_(c.parameters().get_double("base_clearance")),
        v_max_(c.parameters().get_double("v_max")),
        omega_max_(c.parameters().get_double("omega_max")),
        limit_margin_(c.parameters().get_double("joint_limit_margin")),
        limit_band_(c.parameters().get_double("joint_limit_band")),
        max_qp_iterations_(static_cast<int>(c.parameters().get_int("max_qp_iterations"))),
        max_error_(c.parameters().get_double("max_position_error")) {
    if (model_ == nullptr) throw std::runtime_error("gp needs the robot model (load it through a manifest)");
    if (model_->dof() < 6) throw std::runtime_error("gp: the arm needs at least 6 joints");
    if ((model_->dof() + 2) * horizon_ > kMaxInputs)
      throw std::runtime_error("gp: horizon " + std::to_string(horizon_) + " with " +
                               std::to_string(model_->dof()) + " joints exceeds " +
                               std::to_string(kMaxInputs) + " inputs");
    field_ = find_field(c, "gp");
    base_points_ = read_base_points(c, "gp");
  }

  std::uint8_t channels() const noexcept override { return kChannelBase | kChannelArm; }
  std::unique_ptr<Workspace> make_workspace() const override;
  Status reset(const PathView& reference, Workspace& workspace) const override;
  Status tick(const ControllerInput& in, ControllerOutput& out, Workspace& workspace) const noexcept override;

 private:
  // Gauss-Newton iterations on the QP condensed about the shifted previous solution (gp_controller.cpp).
  Status solve(const ControllerInput& in, GpWorkspace& w) const;
  // The QP's terms (gp_qp.cpp).
  template <class PositionJacobian>
  void add_obstacle(const Eigen::Vector3d& p, const PositionJacobian& jp, double clearance, int columns,
                    int& row, GpWorkspace& w) const;
  void add_step(const Eigen::Isometry3d& measured, const Pose2& start, double t, int k, GpWorkspace& w) const;
  void add_input_terms(GpWorkspace& w) const;
  void add_joint_limits(GpWorkspace& w) const;

  const RobotModel* model_;
  const DistanceField* field_ = nullptr;
  std::vector<Eigen::Vector3d> base_points_;  // chassis frame
  int horizon_;
  double dt_, period_;
  int iterations_;
  double w_position_, w_orientation_, fixed_factor_, w_base_, w_yaw_, w_final_position_, w_final_orientation_,
      w_posture_;
  double w_joint_speed_, w_linear_speed_, w_angular_speed_, w_joint_rate_, w_linear_rate_, w_angular_rate_;
  double damping_, w_obstacle_, ee_clearance_, base_clearance_;
  double v_max_, omega_max_, limit_margin_, limit_band_;
  int max_qp_iterations_;
  double max_error_;
};

}  // namespace emma::gp
