// base_mpc's per-run state (the controller: base_mpc.cpp): the reference and its cursors, the last solution
// with its active set, the lag states and the slip estimate, and the solve's scratch, all sized at compile
// time so a tick allocates nothing.
#pragma once

#include <cstdint>

#include "base_mpc_params.hpp"
#include "chain_qp.hpp"
#include "emma/path.hpp"
#include "emma/plugin.hpp"
#include "emma/sdk/reference.hpp"
#include "slip_estimator.hpp"

namespace emma::base_mpc {

constexpr int kMaxInputs = 2 * kMaxHorizon;

using Qp = ChainQp<kMaxInputs>;

using Sensitivity = Eigen::Matrix<double, 5, Eigen::Dynamic, Eigen::ColMajor, 5, kMaxInputs>;
using Rows3 = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, kMaxInputs>;

struct MpcWorkspace final : Workspace {
  PathView reference;
  bool has_reference = false;
  ReferenceCursor cursor_now;  // at the tick's time: the horizon's cursor starts from it
  ReferenceCursor cursor;
  ReferenceSample sample;

  bool has_solution = false;
  double solve_time = 0.0;    // s, input.t of the last solve
  double u[kMaxInputs] = {};  // the last solution [v0, omega0, v1, omega1, ...]
  std::int8_t bound_side[kMaxInputs] = {}, rate_side[kMaxInputs] = {};  // its active set
  bool has_command = false;     // false until the first command after reset
  double last_command[2] = {};  // v, omega
  double lag_state[2] = {};     // the model's v_actual, omega_actual at lag_time, driven by the commands sent
  double lag_time = 0.0;
  SlipEstimator slip;  // the hull's actual over commanded speed and yaw rate

  Pose2 reference_pose[kMaxHorizon + 1];          // at the start of step k = 0..N (k = N: the horizon's end)
  Pose2 grid_pose[kMaxHorizon + 5];               // index j + 2: at t + j dt, j = -2..N+2
  double grid_velocity[kMaxHorizon + 4][2] = {};  // index j + 2: over [t + j dt, t + (j + 1) dt]
  double reference_command[kMaxHorizon + 1][2] = {};  // index k + 1: for step k = -1..N-1
  Sensitivity s, s_next;
  Rows3 rows;
  Qp qp;
};

}  // namespace emma::base_mpc
