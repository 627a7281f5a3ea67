// Subcommands of the `emma` command line. Each registers itself on the app and runs when selected.
#pragma once

#include <CLI/CLI.hpp>

namespace emma::cli {

void add_info_command(CLI::App& app);
void add_fk_command(CLI::App& app);
void add_ik_command(CLI::App& app);
void add_world_command(CLI::App& app);
void add_plan_command(CLI::App& app);
void add_run_command(CLI::App& app);

}  // namespace emma::cli
