// Plugin dls_ik (IkSolver): seeded damped-least-squares (Levenberg-Marquardt) IK for any arm chain of the
// RobotModel, within the joint limits. Allocation-free: fixed-capacity matrices up to kMaxDof joints.
// README.md beside this file: the method and the parameters.
#include <cmath>
#include <stdexcept>

#include "emma/ik_solver.hpp"
#include "emma/param_spec.hpp"
#include "emma/plugin_export.hpp"
#include "emma/sdk/math/so3.hpp"
#include "emma/sdk/robot_model.hpp"

namespace emma {
namespace {

const ParamSpec kParams[] = {
    real_param("position_tolerance", "1e-9", "m", "success when |dp| is below").range(1e-14, 1.0),
    real_param("orientation_tolerance", "1e-9", "rad", "success when the rotation error angle is below")
        .range(1e-14, 1.0),
    int_param("max_iterations", "100", "", "iteration budget per call").range(1, 100000),
    real_param("initial_damping", "1e-4", "",
               "starting Levenberg-Marquardt damping lambda (J^T J + lambda I)")
        .range(0.0, 1e6),
    real_param("max_step", "0.5", "rad", "largest joint change per iteration").range(1e-6, 10.0),
};

using Square = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxDof, kMaxDof>;

// 6-D pose error [target - p; rotation vector of R_target R^T], in the arm-base frame.
Eigen::Matrix<double, 6, 1> pose_error(const Eigen::Isometry3d& target, const Eigen::Isometry3d& fk) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - fk.translation();
  e.tail<3>() = so3::log(target.linear() * fk.linear().transpose());
  return e;
}

class DlsIk final : public IkSolver {
 public:
  explicit DlsIk(const PluginContext& c)
      : model_(c.robot()),
        position_tolerance_(c.parameters().get_double("position_tolerance")),
        orientation_tolerance_(c.parameters().get_double("orientation_tolerance")),
        max_iterations_(static_cast<int>(c.parameters().get_int("max_iterations"))),
        initial_damping_(c.parameters().get_double("initial_damping")),
        max_step_(c.parameters().get_double("max_step")) {
    if (model_ == nullptr)
      throw std::runtime_error("dls_ik needs the robot model (load it through a manifest)");
  }

  int dof() const noexcept override { return model_->dof(); }

  Status solve(const IkRequest& request, IkSolutions& out, Workspace&) const noexcept override {
    out.clear();
    const int n = model_->dof();
    if (!request.target.matrix().allFinite()) return Status::kInvalidInput;
    JointVector q(n);
    if (request.seed != nullptr) {
      if (request.seed->size() != n || !request.seed->allFinite()) return Status::kInvalidInput;
      q = *request.seed;
    } else {
      q.setZero();  // no seed: start from zero (clamped into the limits below)
    }
    clamp(q);
    Eigen::Isometry3d fk;
    Jacobian jacobian;
    model_->fk_jacobian(q, fk, jacobian);
    Eigen::Matrix<double, 6, 1> error = pose_error(request.target, fk);
    double cost = error.squaredNorm();
    double lambda = initial_damping_;
    for (int iteration = 0; iteration <= max_iterations_; ++iteration) {
      if (error.head<3>().norm() <= position_tolerance_ && error.tail<3>().norm() <= orientation_tolerance_) {
        IkSolution& s = out.items[out.count++];
        s.q = q;
        s.branch = kBranchUnknown;
        s.position_error = error.head<3>().norm();
        s.orientation_error = error.tail<3>().norm();
        return Status::kOk;
      }
      if (iteration == max_iterations_) break;
      // Levenberg-Marquardt step: (J^T J + lambda I) dq = J^T e.
      Square normal = jacobian.transpose() * jacobian;
      normal.diagonal().array() += lambda;
      JointVector step = normal.ldlt().solve(jacobian.transpose() * error);
      if (!step.allFinite()) return Status::kNotConverged;
      const double largest = step.cwiseAbs().maxCoeff();
      if (largest > max_step_) step *= max_step_ / largest;
      JointVector candidate = q + step;
      clamp(candidate);
      Eigen::Isometry3d candidate_fk;
      Jacobian candidate_jacobian;
      model_->fk_jacobian(candidate, candidate_fk, candidate_jacobian);
      const Eigen::Matrix<double, 6, 1> candidate_error = pose_error(request.target, candidate_fk);
      const double candidate_cost = candidate_error.squaredNorm();
      if (candidate_cost < cost) {  // accept; trust the linear model more
        q = candidate;
        jacobian = candidate_jacobian;
        error = candidate_error;
        cost = candidate_cost;
        lambda = std::max(lambda * 0.1, 1e-12);
      } else {  // reject; damp harder
        lambda = std::min(std::max(lambda, 1e-9) * 10.0, 1e9);
        if (lambda >= 1e9) break;  // stuck (a limit or a local minimum)
      }
    }
    return Status::kNotConverged;
  }

 private:
  void clamp(JointVector& q) const {
    q = q.cwiseMax(model_->lower_limits()).cwiseMin(model_->upper_limits());
  }

  const RobotModel* model_;
  double position_tolerance_;
  double orientation_tolerance_;
  int max_iterations_;
  double initial_damping_;
  double max_step_;
};

const PluginDescriptor kPlugins[] = {describe<DlsIk>(
    "dls_ik", "seeded Levenberg-Marquardt IK for any serial chain, within the joint limits", kParams)};

}  // namespace
}  // namespace emma

EMMA_PLUGIN_LIBRARY("0.1.0", emma::kPlugins)
