// Metrics of an executed run (paper Tables II and IV; docs/paper_notes.md, item 12), the same definitions
// for every method. All on the TRUE EE pose the plant produced, resampled to `metrics_rate` by averaging each
// window of control ticks (positions averaged, rotations by the normalised mean quaternion): the average is
// the anti-alias filter that keeps the 1 kHz cleat vibration out of the differences. Then, with h = 1/rate:
//   v_k = (p_{k+1} - p_{k-1}) / 2h,  a_k = (p_{k+1} - 2 p_k + p_{k-1}) / h^2             (world frame)
//   w_k = Log(R_{k+1} R_{k-1}^T) / 2h,  alpha_k = (w_{k+1} - w_{k-1}) / 2h   (from rotation matrices)
//   sigma_la = sqrt(mean |a_k - mean(a)|^2), sigma_aa likewise on alpha (vector standard deviations)
//   kappa_max = max theta_j / s over the positions p_k resampled at equal chords s = curvature_spacing
//     (chord_curvature_max below; docs/metrics.md for the choice of s)
//   kappa_max_speed_floor = max |v_k x a_k| / |v_k|^3 where |v_k| >= speed_floor (0 if never that fast)
//   p_max = the largest distance between any two EE positions of the run (Table IV)
//   v_mean, v_max, a_mean, a_max = mean and max of |v_k| and |a_k| (Table IV)
// Tracking error: |p - p_ref| and the rotation angle of R_ref^T R at every control tick.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "emma/kernel/collision_validator.hpp"
#include "emma/kernel/execution.hpp"
#include "emma/sdk/export.hpp"

namespace emma {

struct RunMetrics {
  double sigma_la = 0.0, sigma_aa = 0.0;  // m/s^2, rad/s^2
  double kappa_max = 0.0;                 // 1/m, of the path resampled at chords of kappa_spacing
  double kappa_spacing = 0.0;             // m
  double kappa_max_speed_floor = 0.0;     // 1/m, |v x a| / |v|^3 where |v| >= speed_floor
  double speed_floor = 0.0;               // m/s
  double p_max = 0.0;                     // m
  double v_mean = 0.0, v_max = 0.0;       // m/s
  double a_mean = 0.0, a_max = 0.0;       // m/s^2
  double sample_rate = 0.0;               // Hz of the signal above
  // Tracking of the reference EE pose, every control tick.
  double position_error_mean = 0.0, position_error_rms = 0.0, position_error_max = 0.0;  // m
  double orientation_error_mean = 0.0, orientation_error_max = 0.0;                      // rad
  // Over the ticks whose reference lies in a fixed-pose window (Eq. 13); -1 when there are none.
  double fixed_position_error_max = -1.0, fixed_orientation_error_max = -1.0;
  // FCL on the executed states, every control tick (collision_check_rate, then where a motion bound cannot
  // clear the ticks between).
  bool validated = false;
  long collision_states_checked = 0;  // FCL checks it took
  bool collision_free = true;
  bool clearances_respected = true;
  double first_collision_t = -1.0;
  std::string first_collision;
  std::array<double, 3> min_clearance{};  // per BodyPart, m
  // Task success: ran to the end, no collision, fixed-pose windows held within the tolerances.
  bool success = false;
  std::vector<std::string> failures;
  // The signal the EE motion metrics above come from, for plotting: at sample_rate, |v_k| and |a_k|.
  std::vector<double> signal_t, signal_speed, signal_acceleration;  // s, m/s, m/s^2
};

// The path through `points` resampled at equal chords: the first point, then each next point on the
// polyline at exactly `spacing` (m) from the last one kept, so a path that stands still (however it jitters
// within `spacing`) adds no points.
EMMA_API std::vector<Eigen::Vector3d> resample_by_chord(const std::vector<Eigen::Vector3d>& points,
                                                        double spacing);

// max_k theta_k / spacing (1/m) over the chord-resampled path, theta_k the turning angle between chords k-1
// and k; at most pi / spacing; 0 with fewer than three resampled points.
EMMA_API double chord_curvature_max(const std::vector<Eigen::Vector3d>& points, double spacing);

// `validator` may be null (no world): then nothing is checked for collisions.
EMMA_API RunMetrics compute_metrics(const RunResult& run, const ExecutionSettings& settings,
                                    const CollisionValidator* validator);

}  // namespace emma
