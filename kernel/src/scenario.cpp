#include "emma/kernel/scenario.hpp"

#include <filesystem>

#include "emma/kernel/log.hpp"
#include "world_parser.hpp"
#include "yaml_reader.hpp"

namespace emma {

Scenario load_scenario(const std::string& path) {
  const yaml::Field root = yaml::load_file(path);
  root.expect_map();
  root.check_keys({"name", "description", "robot", "seed", "plugins", "world", "task", "execution"});
  Scenario s;
  s.file = path;
  s.directory = std::filesystem::path(path).parent_path().string();
  s.name = root.child("name").as_string();
  if (root.has("description")) s.description = root.child("description").as_string();
  const yaml::Field robot = root.child("robot");
  s.robot_manifest = yaml::resolve_path(s.directory, robot.as_string());
  s.robot_where = robot.where();
  if (!std::filesystem::is_regular_file(s.robot_manifest)) {
    robot.fail("robot manifest '" + s.robot_manifest + "' does not exist");
  }
  if (root.has("seed")) s.seed = root.child("seed").as_uint64();
  if (root.has("plugins")) {
    const yaml::Field plugins = root.child("plugins");
    plugins.expect_map();
    s.robot_options.overrides_where = plugins.where();
    for (const auto& instance : plugins.node) {
      const std::string name = instance.first.as<std::string>();
      const yaml::Field params{instance.second, path, "plugins." + name};
      params.expect_map();
      for (const auto& kv : params.node) {
        const std::string key = kv.first.as<std::string>();
        const yaml::Field value{kv.second, path, params.path + "." + key};
        s.robot_options.overrides.emplace_back(
            name, RawParameter{key, YAML::Dump(kv.second), value.path, value.where()});
      }
    }
  }
  if (root.has("world")) s.world = parse_world(root.child("world"), s.directory);
  for (const char* section : {"task", "execution"}) {
    if (root.has(section)) {
      root.child(section).expect_map();
      s.sections_present.emplace_back(section);
    }
  }
  return s;
}

std::unique_ptr<Robot> load_robot(const Scenario& scenario) {
  try {
    RobotLoadOptions options = scenario.robot_options;
    options.world = scenario.world.get();
    return Robot::load(scenario.robot_manifest, options);
  } catch (const ConfigError& e) {
    // Errors inside the manifest already name it; say which scenario led there.
    if (e.where().file == scenario.file) throw;
    throw ConfigError(e.where(), e.field(), e.message() + " (robot of scenario " + scenario.file + ")");
  }
}

}  // namespace emma
