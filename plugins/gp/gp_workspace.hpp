// gp's per-run scratch: the QP, the reference cursors, the inputs and their bounds, the nominal roll-out and
// its sensitivities, one step's residual rows. Fixed capacities, sized in make_workspace(), so tick()
// allocates nothing.
#pragma once

#include "emma/plugin.hpp"
#include "emma/plugin_common/whole_body.hpp"
#include "emma/sdk/math/dense_qp.hpp"
#include "emma/sdk/reference.hpp"
#include "gp_params.hpp"

namespace emma::gp {

inline constexpr int kMaxStepRows = 6 + 3 + kMaxDof + 1 + kMaxBasePoints;  // residual rows of one step

using Qp = DenseQp<kMaxInputs, kMaxLimitRows>;
using InputVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxInputs, 1>;
using Sensitivity = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, kMaxInputs>;
using StepRows =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxStepRows, kMaxInputs>;
using StepResidual = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxStepRows, 1>;

class GpWorkspace final : public Workspace {
 public:
  Qp qp;
  PathView path;
  ReferenceCursor cursor_now, cursor;
  ReferenceSample reference;
  InputVector u, nominal, u_ref, lb, ub;
  Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxDof + 2, 1> last;  // the command played
  Sensitivity sensitivity[kMaxHorizon + 1];                                        // d [x, y, yaw]_k / d u
  Pose2 base[kMaxHorizon + 1];                                                     // the nominal roll-out
  JointVector q[kMaxHorizon + 1];
  StepRows rows;
  StepResidual residual;
  double solve_time = 0.0;
  bool has_solution = false;
};

}  // namespace emma::gp
