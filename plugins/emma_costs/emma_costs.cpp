// The emma_costs library: the paper's cost terms (Sec. III-A) as Cost plugins. Weights (Omega, Table I) are
// the manifest entries' `weight`, applied by the kernel.
#include <cmath>

#include "costs.hpp"
#include "emma/plugin_export.hpp"
#include "obstacles.hpp"

namespace emma::costs {
namespace {

const ParamSpec kManipulabilityParams[] = {
    {"l2", ParamType::kDouble, "0.425", 0.01, 5.0, 0, nullptr, "m", "upper arm length (UR5e: |a2|)"},
    {"l3", ParamType::kDouble, "0.3922", 0.01, 5.0, 0, nullptr, "m", "forearm length (UR5e: |a3|)"},
    {"floor", ParamType::kDouble, "1e-2", 1e-9, 1.0, 0, nullptr, "m^3",
     "m_p below which e_m continues linearly in m_p^2 (a barrier through full extension)"},
    {"shoulder", ParamType::kVector, "[]", -10.0, 10.0, 0, nullptr, "m",
     "shoulder point [x, y, z] in the chassis frame; [] takes the URDF's second arm joint"},
};
const ParamSpec kCurvatureParams[] = {
    {"min_segment", ParamType::kDouble, "1e-4", 0.0, 1.0, 0, nullptr, "m",
     "shorter EE steps have no direction"},
};
const ParamSpec kHeadingParams[] = {
    {"min_step", ParamType::kDouble, "1e-4", 0.0, 1.0, 0, nullptr, "m",
     "shorter base steps have no direction"},
};
const ParamSpec kWorkspaceParams[] = {
    {"epsilon_ew", ParamType::kDouble, "0.85", 0.01, 10.0, 0, nullptr, "m", "arm reach bound of Eq. (12)"},
    {"multiplier", ParamType::kDouble, "1e4", 0.0, 1e12, 0, nullptr, "", "lambda where violated, Eq. (15)"},
    {"shoulder", ParamType::kVector, "[]", -10.0, 10.0, 0, nullptr, "m",
     "shoulder point [x, y, z] in the chassis frame; [] takes the URDF's second arm joint"},
};

const ParamSpec kWorkspaceBoundParams[] = {
    {"epsilon_ew", ParamType::kDouble, "0.85", 0.01, 10.0, 0, nullptr, "m", "arm reach bound of Eq. (12)"},
    {"shoulder", ParamType::kVector, "[]", -10.0, 10.0, 0, nullptr, "m",
     "shoulder point [x, y, z] in the chassis frame; [] takes the URDF's second arm joint"},
};

const ParamSpec kObstacleDistanceParams[] = {
    {"floor", ParamType::kDouble, "0.01", 1e-6, 1.0, 0, nullptr, "m",
     "smallest distance (1/SDF is at most 1/floor)"},
    {"base_height", ParamType::kDouble, "0.23", -5.0, 5.0, 0, nullptr, "m",
     "height above the ground of the base point the field is read at (the Raigor hull's centre)"},
    {"ee_margin", ParamType::kDouble, "0.0", 0.0, 2.0, 0, nullptr, "m",
     "subtracted from the field at the EE point: the gripper's radius plus the clearance to keep"},
    {"base_margin", ParamType::kDouble, "0.0", 0.0, 5.0, 0, nullptr, "m",
     "subtracted from the field at the base points: the clearance to keep (they lie on the hull)"},
    {"base_points", ParamType::kVector, "[0.0, 0.0]", -10.0, 10.0, 0, nullptr, "m",
     "x, y pairs in the chassis frame where the base is watched; [0, 0] is the paper's base position"},
};
const ParamSpec kEeChordParams[] = {
    {"samples", ParamType::kInt, "7", 1, 100, 0, nullptr, "",
     "points per segment, at s = k / (samples + 1); Algorithm 2's n puts them where it inserts waypoints"},
    {"floor", ParamType::kDouble, "0.01", 1e-6, 1.0, 0, nullptr, "m",
     "smallest distance (1/SDF is at most 1/floor)"},
    {"ee_margin", ParamType::kDouble, "0.0", 0.0, 2.0, 0, nullptr, "m",
     "subtracted from the field: the gripper's radius plus the clearance to keep"},
    {"reach", ParamType::kDouble, "0.1", 1e-3, 10.0, 0, nullptr, "m",
     "margin beyond which the term is zero ((reach - d)^2 / (d reach^2) below it)"},
};
const ParamSpec kObstacleVelocityParams[] = {
    {"min_segment", ParamType::kDouble, "1e-4", 0.0, 1.0, 0, nullptr, "m", "shorter steps have no direction"},
    {"base_height", ParamType::kDouble, "0.23", -5.0, 5.0, 0, nullptr, "m",
     "height above the ground of the base point the field is read at"},
    {"hessian_step", ParamType::kDouble, "0.025", 1e-6, 1.0, 0, nullptr, "m",
     "central-difference step for the field gradient's derivative in the Jacobian (half a voxel)"},
};

const PluginDescriptor kPlugins[] = {
    describe<Manipulability>(PluginKind::kCost, "manipulability",
                             "Eq. (6)-(8): 1 / positional manipulability from the EE-shoulder distances",
                             kManipulabilityParams),
    describe<EeAcceleration>(PluginKind::kCost, "ee_acceleration",
                             "Eq. (9): EE linear and angular acceleration by second differences"),
    describe<BaseAcceleration>(
        PluginKind::kCost, "base_acceleration",
        "not in the paper: base second differences, keeps base waypoints evenly spaced"),
    describe<EeCurvature>(PluginKind::kCost, "ee_curvature",
                          "Eq. (10): 1 - cos of the EE path's turning angle", kCurvatureParams),
    describe<BaseHeading>(PluginKind::kCost, "base_heading",
                          "Eq. (11): base yaw against the direction of travel", kHeadingParams),
    describe<BaseNonholonomic>(
        PluginKind::kCost, "base_nonholonomic",
        "not in the paper: the base step's sideways component, zero on every drivable skid-steer path"),
    describe<WorkspaceLimit>(PluginKind::kCost, "workspace",
                             "Eq. (12), (14), (15): reach bound as an active-set penalty", kWorkspaceParams),
    describe<WorkspaceBound>(PluginKind::kConstraint, "workspace_bound",
                             "Eq. (12): D^2 - eps_ew^2 <= 0, checked on the planned path",
                             kWorkspaceBoundParams),
    describe<ObstacleDistance>(PluginKind::kCost, "obstacle_distance",
                               "Eq. (16): 1 / SDF at the EE and the base points, on marked waypoints",
                               kObstacleDistanceParams),
    describe<EeChordClearance>(
        PluginKind::kCost, "ee_chord_clearance",
        "not in the paper: Eq. (16)'s EE barrier on the chord between waypoints, where Algorithm 2 inserts",
        kEeChordParams),
    describe<ObstacleVelocity>(
        PluginKind::kCost, "obstacle_velocity",
        "Eq. (17): motion direction against the SDF gradient at the EE and the base, on "
        "marked waypoints",
        kObstacleVelocityParams),
};

}  // namespace
}  // namespace emma::costs

EMMA_PLUGIN_LIBRARY("0.1.0", emma::costs::kPlugins)
