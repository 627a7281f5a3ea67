// Closed-form kinematics of the Universal Robots arm family in standard DH form:
//   T = prod_i Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i), alpha = (pi/2, 0, 0, pi/2, -pi/2, 0),
//   a = (0, a2, a3, 0, 0, 0), d = (d1, 0, 0, d4, d5, d6)   (a2, a3 < 0 in UR's published tables).
// Kept apart from the plugin glue so it can be tested and benchmarked on its own.
#pragma once

#include <array>
#include <cstdint>

#include "emma/ik_solver.hpp"
#include "emma/types.hpp"

namespace emma::ur {

struct DhParameters {
  double d1, a2, a3, d4, d5, d6;
};

// Published nominal values (Universal Robots, "DH parameters for calculations of kinematics and dynamics").
bool preset(const char* name, DhParameters& out);

using Joints = std::array<double, 6>;

// Forward kinematics base_T_tool of the DH model; optionally the geometric Jacobian (rows linear; angular).
Eigen::Isometry3d forward(const DhParameters& dh, const Joints& q);
void forward_jacobian(const DhParameters& dh, const Joints& q, Eigen::Isometry3d& pose,
                      Eigen::Matrix<double, 6, 6>& jacobian);

// One analytic branch: joint values in (-pi, pi], its label bits (emma::IkBranch) and whether it lies at a
// singularity (wrist: sin q5 ~ 0, where q6 is free and taken from the hint).
struct Branch {
  Joints q;
  std::uint32_t label;
  bool singular;
};

struct BranchSet {
  std::array<Branch, 8> items;
  int count = 0;
};

// All branches for base_T_tool (up to 8). Returns kOk, kUnreachable (no branch exists), or kSingular (the
// wrist centre is on the base axis: infinitely many q1; no branch is returned). Wrist-singular branches are
// returned with singular = true and q6 = q6_hint. `singular_tolerance` bounds |sin q5| and the wrist
// centre's distance from the base axis (m).
Status analytic_branches(const DhParameters& dh, const Eigen::Isometry3d& target, double q6_hint,
                         double singular_tolerance, BranchSet& out);

// Pose error of q against a target: |dp| (m) and the rotation angle of R_fk^T R_target (rad).
void pose_error(const Eigen::Isometry3d& fk, const Eigen::Isometry3d& target, double& position,
                double& orientation);

}  // namespace emma::ur
