// emma view RUN_DIR [-o FILE]: one self-contained HTML file (three.js inside, nothing fetched) that replays
// a run folder of `emma run` or `emma eval` in 3D. The robot and the world come from the run's manifest and
// scenario as metrics.json names them (--manifest, --scenario to point elsewhere).
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "commands.hpp"
#include "emma/sdk/errors.hpp"
#include "emma/kernel/manifest.hpp"
#include "emma/kernel/scenario.hpp"
#include "json_output.hpp"
#include "view_data.hpp"
#include "view_page.hpp"

namespace emma::cli {
namespace {

struct ViewOptions {
  std::string run_dir;
  std::string output;  // default RUN_DIR/view.html
  std::string manifest, scenario;
};

// The manifest and scenario metrics.json names, unless given: the scenario's file, and the manifest the run
// used (or, for a run folder without it, the scenario's robot).
void find_sources(const std::string& run_dir, std::string& manifest, std::string& scenario) {
  const std::string file = run_folder_file(run_dir, "metrics.json");
  const Json metrics = read_json(file);
  if (scenario.empty()) {
    scenario = metrics.value("/scenario/file"_json_pointer, std::string());
    if (scenario.empty()) throw ConfigError({file, 0, 0}, "scenario.file", "missing (give --scenario)");
  }
  if (!std::filesystem::is_regular_file(scenario))
    throw ConfigError({file, 0, 0}, "scenario.file", "'" + scenario + "' is not a file (give --scenario)");
  if (manifest.empty()) manifest = metrics.value("/robot/manifest"_json_pointer, std::string());
  if (!manifest.empty() && !std::filesystem::is_regular_file(manifest))
    throw ConfigError({file, 0, 0}, "robot.manifest", "'" + manifest + "' is not a file (give --manifest)");
}

void run_view(const ViewOptions& o) {
  if (!view_page_available()) {
    std::cerr << "emma view: this emma was built without the viewer (web/node_modules was missing when CMake "
                 "configured): run ./setup.sh, or `npm ci` in web/, then configure and build again\n";
    throw CLI::RuntimeError(kExitNoViewer);
  }
  if (!std::filesystem::is_directory(o.run_dir)) throw Error("RUN_DIR '" + o.run_dir + "' is not a folder");
  std::string manifest_file = o.manifest, scenario_file = o.scenario;
  find_sources(o.run_dir, manifest_file, scenario_file);
  const Scenario scenario = load_scenario(scenario_file);
  if (manifest_file.empty()) manifest_file = scenario.robot_manifest;
  const Manifest manifest = load_manifest(manifest_file);
  const RobotModel model = RobotModel::from_urdf_file(manifest.urdf, manifest.chassis_link,
                                                      manifest.arm_base_link, manifest.ee_link);
  const std::string output = o.output.empty() ? o.run_dir + "/view.html" : o.output;
  const std::filesystem::path parent = std::filesystem::path(output).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw Error("-o '" + output + "': the folder '" + parent.string() + "' does not exist");
  write_view(o.run_dir, output, {&model, scenario.world.get(), manifest.clearances});
  fmt::print("written      {} ({:.1f} MB)\n", output,
             static_cast<double>(std::filesystem::file_size(output)) / 1e6);
}

}  // namespace

void add_view_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "view",
      "Write one self-contained HTML file replaying a run folder in 3D (robot, world, paths, time slider); "
      "exit 1 missing or bad files, 8 built without the viewer");
  auto o = std::make_shared<ViewOptions>();
  cmd->add_option("RUN_DIR", o->run_dir,
                  "a run folder of `emma run` or `emma eval` (trajectory.csv, path.csv, metrics.json)")
      ->required();
  cmd->add_option("-o,--output", o->output, "the HTML file to write (default RUN_DIR/view.html)");
  cmd->add_option("--manifest", o->manifest,
                  "robot manifest, in place of the one metrics.json names (for a moved run folder)");
  cmd->add_option("--scenario", o->scenario, "scenario, in place of the one metrics.json names");
  cmd->callback([o] { run_view(*o); });
}

}  // namespace emma::cli
