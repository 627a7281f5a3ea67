// gp's parameters (the shared whole-body ones from emma/plugin_common/whole_body.hpp) and the capacities they
// are checked against. README.md beside this file explains each choice.
#pragma once

#include "emma/param_spec.hpp"
#include "emma/plugin_common/whole_body.hpp"

namespace emma::gp {

// DenseQp's fixed capacity: (n + 2) N inputs at most (Eigen's limit on fixed-capacity storage, 128 KiB,
// caps one 120 x 120 matrix).
inline constexpr int kMaxInputs = 120;
inline constexpr int kMaxHorizon = 30;
inline constexpr int kMaxLimitRows = 64;

inline const ParamSpec kParams[] = {
    int_param("horizon", "10", "steps", "prediction horizon N (at most 120 / (joints + 2) steps)")
        .range(1, kMaxHorizon),
    real_param("dt", "0.1", "s", "prediction step; the horizon spans N dt").range(1e-3, 1.0),
    real_param("rate_hz", "100", "Hz", "re-solve rate; ticks in between play the solved inputs")
        .range(0.1, 1e4),
    int_param("iterations", "2", "", "Gauss-Newton (SQP) iterations per solve").range(1, 20),
    real_param("position_weight", "100.0", "1/m^2", "EE position error, per step").range(0.0, 1e9),
    real_param("orientation_weight", "10.0", "1/rad^2", "EE rotation error (rotation vector), per step")
        .range(0.0, 1e9),
    real_param("fixed_weight_factor", "20.0", "",
               "the EE weights' factor over the reference's fixed-pose windows (the soft constraint)")
        .range(1.0, 1e6),
    real_param("base_position_weight", "0.0", "1/m^2",
               "pull of the chassis to the reference's base path, per step (0 = off)")
        .range(0.0, 1e9),
    real_param("base_yaw_weight", "0.0", "1/rad^2",
               "pull of the chassis' heading to the reference's, per step (0 = off)")
        .range(0.0, 1e9),
    real_param(
        "final_position_weight", "0.0", "1/m^2",
        "EE position error at the horizon's end, on top of its step's weight (OCS2's final cost; 0 = off)")
        .range(0.0, 1e9),
    real_param("final_orientation_weight", "0.0", "1/rad^2",
               "EE rotation error at the horizon's end, on top of its step's weight (0 = off)")
        .range(0.0, 1e9),
    real_param("posture_weight", "0.01", "1/rad^2",
               "pull of each joint to the reference's joint path, per step, at the steps where those joints "
               "reach the reference's EE (0 = off)")
        .range(0.0, 1e9),
    real_param("joint_speed_weight", "0.01", "s^2/rad^2",
               "input effort: each joint speed's distance to the reference's, per step")
        .range(1e-9, 1e9),
    real_param("linear_speed_weight", "0.1", "s^2/m^2",
               "input effort: v's distance to the reference's forward speed, per step")
        .range(1e-9, 1e9),
    real_param("angular_speed_weight", "0.1", "s^2/rad^2",
               "input effort: omega's distance to the reference's yaw rate, per step")
        .range(1e-9, 1e9),
    real_param("joint_rate_weight", "0.1", "s^2/rad^2",
               "input rate: each joint speed's change from one step to the next")
        .range(0.0, 1e9),
    real_param("linear_rate_weight", "1.0", "s^2/m^2", "input rate: v's change from one step to the next")
        .range(0.0, 1e9),
    real_param("angular_rate_weight", "1.0", "s^2/rad^2",
               "input rate: omega's change from one step to the next")
        .range(0.0, 1e9),
    real_param("damping", "1e-4", "", "Levenberg damping of each Gauss-Newton step, per (unit of input)^2")
        .range(0.0, 1e6),
    string_param(
        "field", "field",
        "DistanceField instance (listed earlier in the manifest) for the obstacle cost; empty = none"),
    real_param("obstacle_weight", "1e4", "1/m^2",
               "w of the soft obstacle cost w max(0, clearance - d)^2, per point and step")
        .range(0.0, 1e12),
    real_param("ee_clearance", "0.12", "m",
               "distance below which the EE point (tool frame origin) pays the obstacle cost")
        .range(0.0, 10.0),
    real_param("base_clearance", "0.25", "m", "distance below which a base point pays the obstacle cost")
        .range(0.0, 10.0),
    kBasePointsParam,
    kBaseHeightParam,
    kVMaxParam,
    kOmegaMaxParam,
    real_param("joint_limit_margin", "0.05", "rad",
               "the predicted joints stay this far inside their URDF limits")
        .range(0.0, 1.0),
    real_param("joint_limit_band", "0.5", "rad",
               "a joint limit enters the QP at the steps whose prediction comes this close to it")
        .range(0.0, 10.0),
    int_param("max_qp_iterations", "300", "", "DenseQp's budget per solve").range(1, 100000),
    kMaxPositionErrorParam,
};

}  // namespace emma::gp
