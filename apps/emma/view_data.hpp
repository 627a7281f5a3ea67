// The data of a run's view (`emma view`, and `emma eval` per first trial): read back from the run folder
// (trajectory.csv, path.csv, replans.csv, metrics.json), the robot's collision primitives posed by the
// kernel's FK at each shown frame, and the world, as the JSON web/src/view.js draws.
//
// Link poses are computed here, not in the page: the page needs no URDF kinematics of its own, and what
// it shows is what the kernel's RobotModel and CollisionValidator computed for the same states.
#pragma once

#include <string>

#include "emma/kernel/manifest.hpp"
#include "emma/sdk/robot_model.hpp"
#include "emma/sdk/world.hpp"
#include "json_output.hpp"

namespace emma::cli {

// What a run folder does not hold: the robot and the world it ran in.
struct ViewSources {
  const RobotModel* model = nullptr;
  const World* world = nullptr;  // null: the scenario has no world
  Clearances clearances;
};

// At most this many frames, at least this far apart (s): a 60 s run at 100 Hz shows 1500.
inline constexpr int kViewMaxFrames = 2000;
inline constexpr double kViewFrameSpacing = 0.04;

// `run_dir`/`name`, a file every run folder holds; throws ConfigError when it is missing, naming the run
// folders below `run_dir` when it holds some (an ablation's variants, a method's trials).
std::string run_folder_file(const std::string& run_dir, const std::string& name);

// The JSON in `file`; throws ConfigError when it cannot be read or parsed.
Json read_json(const std::string& file);

// The view's HTML for the run in `run_dir`; throws ConfigError naming a file that is missing or malformed.
// The same files give the same bytes.
std::string view_html(const std::string& run_dir, const ViewSources& sources);

// view_html written to `file`, complete or not at all.
void write_view(const std::string& run_dir, const std::string& file, const ViewSources& sources);

}  // namespace emma::cli
