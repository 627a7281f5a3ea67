// `--set INSTANCE.PARAM=VALUE` (emma run, emma eval): a plugin parameter of the robot's manifest overridden
// from the command line, on top of the manifest's and the scenario's values (a parameter study without
// editing files). VALUE is YAML ("0.1", "[1, 2]", "gain"); it is checked against the plugin's schema like a
// manifest value. `--plant INSTANCE`: the plant the runs take.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "emma/kernel/robot.hpp"
#include "emma/kernel/scenario.hpp"

namespace emma::cli {

// Adds the repeatable option to `cmd`, storing its raw values in `sets`.
CLI::Option* add_set_option(CLI::App& cmd, std::vector<std::string>& sets);

// `--plant INSTANCE`: the plant instance of the manifest the runs take, in place of the scenario's
// execution.plant (a plant the manifest lists with `enabled: false`, such as `mujoco`, is created for it).
void add_plant_option(CLI::App& cmd, std::string& plant);
// Sets the scenario's execution.plant to `plant` (nothing when empty).
void apply_plant_option(const std::string& plant, Scenario& scenario);

// Appends the overrides to `options` (after the scenario's, so they win). Throws Error naming the option
// for a value that is not INSTANCE.PARAM=VALUE.
void apply_set_options(const std::vector<std::string>& sets, RobotLoadOptions& options);

}  // namespace emma::cli
