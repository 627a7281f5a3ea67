// emma info MANIFEST: the robot (links, chain, limits, mount) and every plugin with the parameters it runs
// with.
#include <cmath>
#include <iostream>

#include <fmt/format.h>

#include "commands.hpp"
#include "emma/kernel/parameters.hpp"
#include "emma/kernel/robot.hpp"
#include "json_output.hpp"

namespace emma::cli {
namespace {

const char* joint_type_name(JointType t) {
  switch (t) {
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
    case JointType::kFixed:
      return "fixed";
  }
  return "?";
}

Json info_json(const Robot& robot) {
  const RobotModel& m = robot.model();
  Json links = Json::array();
  for (const LinkInfo& l : m.links()) {
    links.push_back({{"name", l.name},
                     {"parent", l.parent_link >= 0 ? m.links()[l.parent_link].name : ""},
                     {"mass_kg", l.mass},
                     {"collision_shapes", l.collisions.size()}});
  }
  Json joints = Json::array();
  for (const JointInfo& j : m.chain_joints()) {
    const auto finite_or_null = [](double v) { return std::isfinite(v) ? Json(v) : Json(); };
    joints.push_back({{"name", j.name},
                      {"type", joint_type_name(j.type)},
                      {"axis", {j.axis.x(), j.axis.y(), j.axis.z()}},
                      {"lower", finite_or_null(j.lower)},
                      {"upper", finite_or_null(j.upper)},
                      {"velocity_limit", j.velocity},
                      {"effort_limit", j.effort}});
  }
  Json plugins = Json::array();
  for (const LoadedPlugin& p : robot.plugins()) {
    Json entry = {{"instance", p.entry->instance},
                  {"plugin", p.entry->plugin},
                  {"kind", kind_name(p.entry->kind)},
                  {"enabled", p.entry->enabled}};
    if (p.entry->weight) entry["weight"] = *p.entry->weight;
    if (p.instance) {
      const PluginDescriptor& d = p.instance->descriptor();
      entry["library"] = p.instance->library().path();
      entry["library_version"] = p.instance->library().descriptor().version;
      entry["description"] = d.description;
      Json params = Json::array();
      for (std::size_t i = 0; i < d.param_count; ++i) {
        const ParamSpec& s = d.params[i];
        params.push_back({{"name", s.name},
                          {"type", param_type_name(s.type)},
                          {"value", format_value(p.parameters.values().at(s.name))},
                          {"default", s.default_value ? s.default_value : ""},
                          {"unit", s.unit ? s.unit : ""},
                          {"doc", s.doc}});
      }
      entry["parameters"] = params;
    } else {
      entry["library"] = p.entry->library;
    }
    plugins.push_back(entry);
  }
  return {{"robot", robot.manifest().robot_name},
          {"description", robot.manifest().description},
          {"manifest", robot.manifest().file},
          {"urdf", robot.manifest().urdf},
          {"urdf_name", m.name()},
          {"total_mass_kg", m.total_mass()},
          {"chassis_link", robot.manifest().chassis_link},
          {"arm_base_link", robot.manifest().arm_base_link},
          {"ee_link", robot.manifest().ee_link},
          {"dof", m.dof()},
          {"links", links},
          {"chain", joints},
          {"chassis_T_arm_base", pose_json(m.chassis_T_arm_base())},
          {"plugin_search_path", robot.loader().search_path()},
          {"plugins", plugins}};
}

std::string limit_text(double v) {
  return std::isfinite(v) ? fmt::format("{:9.4f}", v) : fmt::format("{:>9}", "none");
}

void print_text(const Robot& robot) {
  const RobotModel& m = robot.model();
  const Manifest& man = robot.manifest();
  fmt::print("robot      {}  ({} links, {:.1f} kg)\n", man.robot_name, m.link_count(), m.total_mass());
  if (!man.description.empty()) fmt::print("about      {}\n", man.description);
  fmt::print("manifest   {}\nurdf       {}\n", man.file, man.urdf);
  std::string links;
  for (const LinkInfo& l : m.links()) links += (links.empty() ? "" : ", ") + l.name;
  fmt::print("links      {}\n", links);
  fmt::print("chain      {} -> {}, {} joints (chassis link {})\n", man.arm_base_link, man.ee_link, m.dof(),
             man.chassis_link);
  fmt::print("  {:<3}{:<22}{:<11}{:<16}{:>9} {:>9} {:>10}\n", "#", "joint", "type", "axis", "lower", "upper",
             "vel limit");
  for (int i = 0; i < m.dof(); ++i) {
    const JointInfo& j = m.chain_joints()[i];
    fmt::print("  {:<3}{:<22}{:<11}[{:4.1f} {:4.1f} {:4.1f}] {} {} {:>10.4f}\n", i + 1, j.name,
               joint_type_name(j.type), j.axis.x(), j.axis.y(), j.axis.z(), limit_text(j.lower),
               limit_text(j.upper), j.velocity);
  }
  fmt::print("  (limits in rad or m, velocity in rad/s or m/s)\n");
  const Eigen::Vector3d t = m.chassis_T_arm_base().translation();
  const Eigen::Vector3d rpy = rotation_to_rpy(m.chassis_T_arm_base().linear());
  fmt::print("mount      chassis_T_arm_base xyz [{:.4f} {:.4f} {:.4f}] m, rpy [{:.4f} {:.4f} {:.4f}] rad\n",
             t.x(), t.y(), t.z(), rpy.x(), rpy.y(), rpy.z());
  std::string path;
  for (const auto& f : robot.loader().search_path()) path += "\n  " + f;
  fmt::print("plugin search path:{}\n", path);
  fmt::print("plugins    {}\n", robot.plugins().size());
  for (const LoadedPlugin& p : robot.plugins()) {
    const PluginEntry& e = *p.entry;
    fmt::print("  {} [{}] plugin '{}'", e.instance, kind_name(e.kind), e.plugin);
    if (e.weight) fmt::print(" weight {}", *e.weight);
    if (!p.instance) {
      fmt::print(" from library '{}': disabled, not loaded\n", e.library);
      continue;
    }
    const PluginDescriptor& d = p.instance->descriptor();
    fmt::print(" from {} (version {})\n    {}\n", p.instance->library().path(),
               p.instance->library().descriptor().version, d.description);
    for (std::size_t i = 0; i < d.param_count; ++i) {
      const ParamSpec& s = d.params[i];
      const std::string value = format_value(p.parameters.values().at(s.name));
      fmt::print("    {:<20} = {:<14} {:<6} {} (default {})\n", s.name, value, s.unit ? s.unit : "", s.doc,
                 s.default_value ? s.default_value : "required");
    }
  }
}

}  // namespace

void add_info_command(CLI::App& app) {
  CLI::App* cmd =
      app.add_subcommand("info", "Print the robot of a manifest and every plugin loaded with its parameters");
  auto manifest = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("MANIFEST", *manifest, "robot manifest (YAML), e.g. robots/raigor_ur5e/manifest.yaml")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", *json, "print JSON instead of text");
  cmd->callback([manifest, json] {
    const std::unique_ptr<Robot> robot = Robot::load(*manifest);
    if (*json) {
      print_json(info_json(*robot));
    } else {
      print_text(*robot);
    }
  });
}

}  // namespace emma::cli
