// JSON forms of kernel values, shared by the subcommands.
#pragma once

#include <nlohmann/json.hpp>

#include "emma/types.hpp"

namespace emma::cli {

using Json = nlohmann::ordered_json;  // keeps keys in the order written

// {"position": [x,y,z], "rpy": [r,p,y], "quaternion_wxyz": [...], "matrix": 4x4 row-major}
Json pose_json(const Eigen::Isometry3d& pose);

// Writes `j` to stdout with a trailing newline.
void print_json(const Json& j);

}  // namespace emma::cli
