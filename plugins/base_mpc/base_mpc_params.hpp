// base_mpc's parameters and the horizon's capacity they are checked against; README.md beside this file
// explains each choice.
#pragma once

#include "emma/param_spec.hpp"

namespace emma::base_mpc {

inline constexpr int kMaxHorizon = 50;
inline constexpr int kMaxInputs = 2 * kMaxHorizon;

inline const char* const kLagStateChoices[] = {"command", "twist", nullptr};

inline const ParamSpec kParams[] = {
    int_param("horizon", "20", "steps", "prediction horizon N").range(1, kMaxHorizon),
    real_param("dt", "0.1", "s", "prediction step; the horizon spans N dt").range(1e-3, 1.0),
    real_param("rate_hz", "50", "Hz", "re-solve rate; ticks in between step through the last solution")
        .range(0.1, 1e4),
    real_param("v_max", "0.6", "m/s", "hardware limit |v|").range(1e-3, 10.0),
    real_param("omega_max", "0.8", "rad/s", "hardware limit |omega|").range(1e-3, 10.0),
    real_param("linear_acceleration_max", "0.5", "m/s^2", "largest change rate of the commanded v")
        .at_least(1e-3),
    real_param("angular_acceleration_max", "1.0", "rad/s^2", "largest change rate of the commanded omega")
        .at_least(1e-3),
    real_param(
        "velocity_time_constant", "0.25", "s",
        "first-order lag of the chassis forward speed to its command in the prediction model; 0 = none")
        .range(0.0, 10.0),
    real_param("yaw_rate_time_constant", "0.3", "s",
               "first-order lag of the chassis yaw rate to its command in the prediction model; 0 = none")
        .range(0.0, 10.0),
    string_param("lag_state", "command",
                 "where the lag states start each solve: the model's response to the commands sent, or the "
                 "measured twist")
        .choices(kLagStateChoices),
    real_param("slip_adaptation_time", "3.0", "s",
               "forgetting time of the online estimate of the ground's speed and yaw-rate gains (track slip, "
               "ICR skid); 0 = gains fixed at 1")
        .range(0.0, 1000.0),
    real_param("weight_along_track", "20", "1/m^2", "position error along the reference heading, per step")
        .at_least(0.0),
    real_param("weight_cross_track", "200", "1/m^2", "position error across the reference heading, per step")
        .at_least(0.0),
    real_param("weight_heading", "20", "1/rad^2", "heading error, per step").at_least(0.0),
    real_param("terminal_factor", "10", "", "multiplies the tracking weights at the horizon's last step")
        .at_least(0.0),
    real_param(
        "weight_v", "1", "s^2/m^2",
        "command v away from the reference command (the path's forward speed led by the lag), per step")
        .at_least(1e-9),
    real_param("weight_omega", "1", "s^2/rad^2",
               "command omega away from the reference command (the path's yaw rate led by the lag), per step")
        .at_least(1e-9),
    real_param("weight_dv", "10", "s^2/m^2",
               "change of the commanded v between steps, beyond the reference command's")
        .at_least(0.0),
    real_param("weight_domega", "5", "s^2/rad^2",
               "change of the commanded omega between steps, beyond the reference command's")
        .at_least(0.0),
    int_param("max_qp_iterations", "200", "",
              "active-set iteration budget per solve (kNotConverged when reached)")
        .range(1, 100000),
};

}  // namespace emma::base_mpc
