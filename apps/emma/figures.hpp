// The figures of a closed-loop run, as the paper draws them: EE and base paths from above with the world's
// obstacles (Fig. 8, 12), the same in 3D, and the EE's speed and acceleration over time with the fixed-pose
// windows shaded (Fig. 16).
#pragma once

#include <string>

#include "emma/kernel/execution.hpp"
#include "emma/kernel/metrics.hpp"
#include "emma/kernel/world.hpp"
#include "emma/path.hpp"

namespace emma::cli {

// Writes DIR/top.png, DIR/3d.png and DIR/motion.png (each complete or not at all). `world` may be null;
// `reference` is the timed path the run tracked.
void write_run_figures(const std::string& dir, const std::string& title, const World* world,
                       const Path& reference, const RunResult& run, const RunMetrics& metrics);

}  // namespace emma::cli
