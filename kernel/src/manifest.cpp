#include "emma/kernel/manifest.hpp"

#include <filesystem>

#include "yaml_reader.hpp"

namespace emma {
namespace {

constexpr double kMaxCostWeight = 1e12;

constexpr PluginKind kAllKinds[] = {PluginKind::kCost,          PluginKind::kConstraint,
                                    PluginKind::kIkSolver,      PluginKind::kCollisionEnvelope,
                                    PluginKind::kDistanceField, PluginKind::kController,
                                    PluginKind::kSolver,        PluginKind::kPlant,
                                    PluginKind::kInterpolator};

PluginKind parse_kind(const yaml::Field& field) {
  const std::string text = field.as_string();
  std::vector<std::string> names;
  for (PluginKind k : kAllKinds) {
    if (text == kind_name(k)) return k;
    names.emplace_back(kind_name(k));
  }
  std::string message = "unknown plugin kind '" + text + "'";
  const std::string hint = yaml::closest_match(text, names);
  message += hint.empty() ? " (kinds: cost, constraint, ik_solver, collision_envelope, distance_field, "
                            "controller, solver, plant, interpolator)"
                          : " (did you mean '" + hint + "'?)";
  field.fail(message);
}

std::string non_empty_string(const yaml::Field& field) {
  std::string s = field.as_string();
  if (s.empty()) field.fail("must not be empty");
  return s;
}

PluginEntry parse_entry(const yaml::Field& f) {
  f.expect_map();
  f.check_keys({"name", "plugin", "library", "kind", "enabled", "weight", "params"});
  PluginEntry e;
  e.where = f.where();
  e.plugin = non_empty_string(f.child("plugin"));
  e.instance = f.has("name") ? non_empty_string(f.child("name")) : e.plugin;
  e.library = f.has("library") ? non_empty_string(f.child("library")) : e.plugin;
  e.library_where = f.has("library") ? f.child("library").where() : e.where;
  const yaml::Field kind = f.child("kind");
  e.kind = parse_kind(kind);
  e.kind_where = kind.where();
  if (f.has("enabled")) e.enabled = f.child("enabled").as_bool();
  if (f.has("weight")) {
    const yaml::Field w = f.child("weight");
    if (e.kind != PluginKind::kCost) w.fail("only cost plugins take a weight (Omega of Eq. 1)");
    e.weight = w.as_double();
    // Eq. 1 weighs residuals by sqrt(weight) in doubles: beyond 1e12 the other terms fall to round-off and
    // the solver diverges; 0 or less is no cost at all (enabled: false switches a term off).
    if (!(*e.weight > 0.0 && *e.weight <= kMaxCostWeight))
      w.fail("a weight must be > 0 and <= 1e12, found " + w.node.Scalar() +
             " (enabled: false switches a cost off)");
  }
  if (f.has("params")) {
    const yaml::Field params = f.child("params");
    if (!params.node.IsNull()) {
      params.expect_map();
      for (const auto& kv : params.node) {
        const std::string key = params.key(kv.first);
        const yaml::Field value{kv.second, f.file, params.path + "." + key};
        e.params.push_back(RawParameter{key, YAML::Dump(kv.second), value.path, value.where()});
      }
    }
  }
  return e;
}

}  // namespace

Manifest load_manifest(const std::string& path) {
  const yaml::Field root = yaml::load_file(path);
  root.expect_map();
  root.check_keys({"robot", "description", "plugin_paths", "plugins"});

  Manifest m;
  m.file = path;
  if (root.has("description")) m.description = root.child("description").as_string();
  m.directory = std::filesystem::path(path).parent_path().string();
  if (m.directory.empty()) m.directory = ".";

  const yaml::Field robot = root.child("robot");
  robot.check_keys({"name", "urdf", "chassis_link", "arm_base_link", "ee_link", "clearances"});
  m.robot_name = non_empty_string(robot.child("name"));
  const yaml::Field urdf = robot.child("urdf");
  m.urdf = yaml::resolve_path(m.directory, non_empty_string(urdf));
  m.urdf_where = urdf.where();
  if (!yaml::is_file(m.urdf)) urdf.fail("URDF file '" + m.urdf + "' does not exist");
  const auto link = [&](const char* key, std::string& value, SourceLocation& where) {
    const yaml::Field f = robot.child(key);
    value = non_empty_string(f);
    where = f.where();
  };
  link("chassis_link", m.chassis_link, m.chassis_where);
  link("arm_base_link", m.arm_base_link, m.arm_base_where);
  link("ee_link", m.ee_link, m.ee_where);
  if (robot.has("clearances")) {
    const yaml::Field c = robot.child("clearances");
    c.check_keys({"end_effector", "base", "arm"});
    const auto clearance = [&](const char* key, double& value) {
      if (!c.has(key)) return;
      const yaml::Field f = c.child(key);
      value = f.as_double();
      if (value < 0.0) f.fail("a clearance must be >= 0 m");
    };
    clearance("end_effector", m.clearances.end_effector);
    clearance("base", m.clearances.base);
    clearance("arm", m.clearances.arm);
  }

  if (root.has("plugin_paths")) {
    const yaml::Field paths = root.child("plugin_paths");
    paths.expect_sequence();
    for (std::size_t i = 0; i < paths.node.size(); ++i) {
      m.plugin_paths.push_back(yaml::resolve_path(m.directory, non_empty_string(paths.element(i))));
    }
  }

  if (root.has("plugins")) {
    const yaml::Field plugins = root.child("plugins");
    if (!plugins.node.IsNull()) {
      plugins.expect_sequence();
      for (std::size_t i = 0; i < plugins.node.size(); ++i) {
        const yaml::Field f = plugins.element(i);
        PluginEntry e = parse_entry(f);
        for (const PluginEntry& other : m.plugins) {
          if (other.instance == e.instance) {
            throw ConfigError(f.has("name") ? f.child("name").where() : e.where, f.path + ".name",
                              "instance name '" + e.instance + "' is already used at line " +
                                  std::to_string(other.where.line) + " (give one of them a distinct name:)");
          }
        }
        m.plugins.push_back(std::move(e));
      }
    }
  }
  return m;
}

}  // namespace emma
