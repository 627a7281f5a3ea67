// Plugin ur_ik (IkSolver): closed-form IK of UR-family arms, every branch inside the joint limits, each
// checked (and if needed refined) against the DH forward kinematics. README.md beside this file: the branch
// labels, the choices and the parameters.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "emma/ik_solver.hpp"
#include "emma/param_spec.hpp"
#include "emma/plugin_export.hpp"
#include "emma/sdk/math/so3.hpp"
#include "emma/sdk/robot_model.hpp"
#include "ur_kinematics.hpp"

namespace emma {
namespace {

const char* const kPresets[] = {"ur3e", "ur5e", "ur10e", "ur16e", "custom", nullptr};

const ParamSpec kParams[] = {
    string_param("preset", "ur5e", "nominal DH table of the arm; 'custom' takes dh").choices(kPresets),
    vector_param("dh", "[]", "m", "custom or calibrated DH lengths [d1, a2, a3, d4, d5, d6] (preset: custom)")
        .range(-5.0, 5.0),
    real_param("tolerance", "1e-10", "m|rad",
               "largest FK error of a returned solution (position m, orientation rad)")
        .range(1e-15, 1e-3),
    real_param("singular_tolerance", "1e-9", "",
               "|sin q5| and wrist-centre distance from the base axis (m) below which a pose is singular")
        .range(0.0, 1e-2),
    int_param("refine_iterations", "3", "",
              "Newton steps for a branch whose closed-form error exceeds tolerance")
        .range(0, 50),
    bool_param(
        "shift_to_seed", "true",
        "move each joint but the elbow by a multiple of 2 pi to the value nearest the seed in the limits"),
    bool_param("check_against_robot", "true",
               "at creation, require the DH table to reproduce the robot's URDF chain to 1e-9 m"),
};

ur::DhParameters read_dh(const ParameterSet& p) {
  ur::DhParameters dh{};
  const std::string& name = p.get_string("preset");
  if (name != "custom") {
    ur::preset(name.c_str(), dh);
    return dh;
  }
  const std::vector<double>& v = p.get_vector("dh");
  if (v.size() != 6)
    throw std::runtime_error("preset 'custom' needs dh: [d1, a2, a3, d4, d5, d6] (6 numbers)");
  dh = {v[0], v[1], v[2], v[3], v[4], v[5]};
  if (dh.a2 == 0.0 || dh.a3 == 0.0) throw std::runtime_error("dh: a2 and a3 must be non-zero");
  return dh;
}

// The DH model must be the robot's chain: a preset that does not match the URDF would give wrong solutions.
void check_model(const ur::DhParameters& dh, const RobotModel& robot, const std::string& preset) {
  if (robot.dof() != 6) {
    throw std::runtime_error("the robot's arm chain has " + std::to_string(robot.dof()) +
                             " joints; ur_ik needs 6");
  }
  double worst = 0.0;
  for (int k = 0; k < 32; ++k) {
    ur::Joints q;
    JointVector qv(6);
    for (int i = 0; i < 6; ++i) qv[i] = q[i] = std::sin(1.7 * k + 0.9 * i) * 3.0;  // deterministic spread
    const Eigen::Isometry3d a = ur::forward(dh, q), b = robot.fk(qv);
    worst = std::max(worst, (a.matrix() - b.matrix()).cwiseAbs().maxCoeff());
  }
  if (worst > 1e-9) {
    throw std::runtime_error(
        "DH table '" + preset + "' does not reproduce the robot's chain (max FK difference " +
        std::to_string(worst) +
        "); pick the right preset, give calibrated dh, or set check_against_robot: false");
  }
}

class UrIk final : public IkSolver {
 public:
  explicit UrIk(const PluginContext& c)
      : dh_(read_dh(c.parameters())),
        tolerance_(c.parameters().get_double("tolerance")),
        singular_tolerance_(c.parameters().get_double("singular_tolerance")),
        refine_iterations_(static_cast<int>(c.parameters().get_int("refine_iterations"))),
        shift_to_seed_(c.parameters().get_bool("shift_to_seed")) {
    lower_.fill(-2.0 * M_PI);
    upper_.fill(2.0 * M_PI);
    if (const RobotModel* robot = c.robot()) {
      if (c.parameters().get_bool("check_against_robot"))
        check_model(dh_, *robot, c.parameters().get_string("preset"));
      for (int i = 0; i < 6 && i < robot->dof(); ++i) {
        lower_[i] = robot->lower_limits()[i];
        upper_[i] = robot->upper_limits()[i];
      }
    }
  }

  int dof() const noexcept override { return 6; }

  Status solve(const IkRequest& request, IkSolutions& out, Workspace&) const noexcept override {
    out.clear();
    const Eigen::Isometry3d& target = request.target;
    if (!target.matrix().allFinite()) return Status::kInvalidInput;
    const JointVector* seed = request.seed;
    if (seed != nullptr && (seed->size() != 6 || !seed->allFinite())) return Status::kInvalidInput;
    ur::BranchSet branches;
    const Status analytic =
        ur::analytic_branches(dh_, target, seed != nullptr ? (*seed)[5] : 0.0, singular_tolerance_, branches);
    if (analytic != Status::kOk) return analytic;

    bool any_singular = false;
    int outside_limits = 0;
    for (int b = 0; b < branches.count; ++b) {
      ur::Joints q = branches.items[b].q;
      double position = 0.0, orientation = 0.0;
      if (!accurate(target, q, position, orientation)) continue;  // not within tolerance even after refining
      if (!place_in_limits(q, seed)) {
        ++outside_limits;
        continue;
      }
      IkSolution& s = out.items[out.count++];
      s.q.resize(6);
      for (int i = 0; i < 6; ++i) s.q[i] = q[i];
      s.branch = branches.items[b].label;
      s.position_error = position;
      s.orientation_error = orientation;
      any_singular = any_singular || branches.items[b].singular;
    }
    if (out.count == 0) return outside_limits > 0 ? Status::kJointLimits : Status::kUnreachable;
    if (seed != nullptr) {
      std::sort(out.items.begin(), out.items.begin() + out.count,
                [seed](const IkSolution& a, const IkSolution& b) {
                  return (a.q - *seed).squaredNorm() < (b.q - *seed).squaredNorm();
                });
    }
    return any_singular ? Status::kSingular : Status::kOk;
  }

 private:
  // FK error of q within tolerance, refining by Newton steps on the DH model when the closed form is off
  // (it is off only near singular or boundary configurations, where it loses digits).
  bool accurate(const Eigen::Isometry3d& target, ur::Joints& q, double& position, double& orientation) const {
    Eigen::Isometry3d fk = ur::forward(dh_, q);
    Eigen::Matrix<double, 6, 6> jacobian;
    for (int iteration = 0;; ++iteration) {
      ur::pose_error(fk, target, position, orientation);
      if (position <= tolerance_ && orientation <= tolerance_) return true;
      if (iteration >= refine_iterations_) return false;
      ur::forward_jacobian(dh_, q, fk, jacobian);
      Eigen::Matrix<double, 6, 1> error;
      error.head<3>() = target.translation() - fk.translation();
      error.tail<3>() = so3::log(target.linear() * fk.linear().transpose());
      const Eigen::Matrix<double, 6, 1> step = jacobian.fullPivLu().solve(error);
      if (!step.allFinite()) return false;
      for (int i = 0; i < 6; ++i) q[i] += step[i];
      fk = ur::forward(dh_, q);
    }
  }

  // Chooses for each joint the 2 pi multiple nearest the seed (or the principal value) inside the limits.
  // Not the elbow: q3 and q3 + 2 pi are the same pose, but the arm cannot move from one to the other without
  // folding the forearm through the upper arm (q3 = pi); the closed form's q3 in [-pi, pi] is the one a
  // motion can reach. (A seed-shifted elbow made Algorithm 2's elbow flips impossible.)
  bool place_in_limits(ur::Joints& q, const JointVector* seed) const {
    constexpr int kElbow = 2;
    for (int i = 0; i < 6; ++i) {
      double value = q[i];
      if (shift_to_seed_ && seed != nullptr && i != kElbow)
        value += 2.0 * M_PI * std::round(((*seed)[i] - value) / (2.0 * M_PI));
      if (value < lower_[i] || value > upper_[i]) {
        // The nearest representative is outside: try the neighbours on the side of the limits.
        const double up = value + 2.0 * M_PI, down = value - 2.0 * M_PI;
        if (up >= lower_[i] && up <= upper_[i]) {
          value = up;
        } else if (down >= lower_[i] && down <= upper_[i]) {
          value = down;
        } else {
          return false;
        }
      }
      q[i] = value;
    }
    return true;
  }

  ur::DhParameters dh_;
  double tolerance_;
  double singular_tolerance_;
  int refine_iterations_;
  bool shift_to_seed_;
  ur::Joints lower_{}, upper_{};
};

const PluginDescriptor kPlugins[] = {describe<UrIk>(
    "ur_ik",
    "closed-form IK of UR arms (ur3e/ur5e/ur10e/ur16e or calibrated DH): all branches, labelled, "
    "each checked to FK tolerance",
    kParams)};

}  // namespace
}  // namespace emma

EMMA_PLUGIN_LIBRARY("0.1.0", emma::kPlugins)
