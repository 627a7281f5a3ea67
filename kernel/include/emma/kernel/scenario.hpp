// A scenario (YAML): which robot, the seed, and per-run overrides of plugin parameters. The world, task and
// execution sections are parsed by the parts that use them (world model, planner, execution loop).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "emma/kernel/export.hpp"
#include "emma/kernel/robot.hpp"
#include "emma/kernel/world.hpp"

namespace emma {

struct Scenario {
  std::string file;
  std::string directory;
  std::string name;
  std::string description;
  std::string robot_manifest;  // resolved path
  SourceLocation robot_where;
  std::uint64_t seed = 0;
  RobotLoadOptions robot_options;             // the plugins: overrides
  std::shared_ptr<const World> world;         // null when the scenario has no world section
  std::vector<std::string> sections_present;  // task / execution, as written (parsed by the parts using them)
};

// Parses and validates the structure; throws ConfigError naming file, line and field.
EMMA_API Scenario load_scenario(const std::string& path);

// Loads the scenario's robot with its overrides. Errors in overrides point at the scenario file.
EMMA_API std::unique_ptr<Robot> load_robot(const Scenario& scenario);

}  // namespace emma
