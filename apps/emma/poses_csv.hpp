// The `emma ik --poses` CSV: "x,y,z,roll,pitch,yaw[,base_x,base_y,base_yaw]" rows, an optional header line.
// Its own file so the fuzz targets (tests/fuzz) can call it without the CLI.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace emma::cli {

// Throws ConfigError naming the file, row, column and field of the first cell that is not a finite number
// or of a row with neither 6 nor 9 columns.
std::vector<std::array<double, 9>> read_poses(const std::string& path);

}  // namespace emma::cli
