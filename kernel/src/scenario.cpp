#include "emma/kernel/scenario.hpp"

#include <cmath>
#include <filesystem>
#include <limits>

#include <fmt/format.h>

#include "emma/sdk/log.hpp"
#include "run_limits.hpp"
#include "scenario_faults.hpp"
#include "world_parser.hpp"
#include "yaml_reader.hpp"

namespace emma {
namespace {

// The planner's paths have hundreds of waypoints; a step this fine for the length is a typo, and would
// otherwise fill memory before any check.
constexpr double kMaxWaypoints = 1e5;

// The segment count of a path of `length` at about `step`, failing at `step` beyond kMaxWaypoints.
int segment_count(const yaml::Field& step, double length, double step_m) {
  const double segments = std::round(length / step_m);
  if (!(segments < kMaxWaypoints))
    step.fail("the path would have " + yaml::count_text(segments + 1) +
              " waypoints, over 100000: use a larger step");
  return std::max(1, static_cast<int>(segments));
}

// A waypoint index: an integer that fits an int (the path check then bounds it).
int waypoint_index(const yaml::Field& f) {
  const long long v = f.as_int();
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    f.fail("waypoint index " + std::to_string(v) + " is out of range");
  return static_cast<int>(v);
}

// task.base_path: exactly one of `line` or `circle`, sampled at `step` metres, heading along the travel.
void parse_base_path(const yaml::Field& f, PlanTask& task) {
  f.expect_map();
  f.check_keys({"line", "circle"});
  if (f.has("line") == f.has("circle")) f.fail("give exactly one of line or circle");
  if (f.has("line")) {
    const yaml::Field line = f.child("line");
    line.check_keys({"from", "to", "step"});
    const Eigen::Vector2d a = yaml::read_vector2(line.child("from")),
                          b = yaml::read_vector2(line.child("to"));
    task.step = yaml::read_positive(line.child("step"), "step");
    const double length = (b - a).norm();
    if (!(length > 0.0)) line.child("to").fail("the line has zero length");
    const int segments = segment_count(line.child("step"), length, task.step);
    const double yaw = std::atan2(b.y() - a.y(), b.x() - a.x());
    for (int k = 0; k <= segments; ++k) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / segments);
      task.base_path.push_back(Pose2{p.x(), p.y(), yaw});
    }
    task.step = length / segments;
    return;
  }
  const yaml::Field circle = f.child("circle");
  circle.check_keys({"centre", "radius", "step", "start_deg", "sweep_deg"});
  const Eigen::Vector2d c = yaml::read_vector2(circle.child("centre"));
  const double radius = yaml::read_positive(circle.child("radius"), "radius");
  const double step = yaml::read_positive(circle.child("step"), "step");
  const double start = circle.has("start_deg") ? circle.child("start_deg").as_double() * M_PI / 180.0 : 0.0;
  const double sweep =
      circle.has("sweep_deg") ? circle.child("sweep_deg").as_double() * M_PI / 180.0 : 2 * M_PI;
  if (!(std::abs(sweep) > 0.0)) circle.child("sweep_deg").fail("sweep_deg must not be 0");
  const int segments = segment_count(circle.child("step"), std::abs(sweep) * radius, step);
  const double direction = sweep > 0 ? 1.0 : -1.0;
  for (int k = 0; k <= segments; ++k) {
    const double a = start + sweep * k / segments;  // counter-clockwise for sweep > 0
    task.base_path.push_back(Pose2{c.x() + radius * std::cos(a), c.y() + radius * std::sin(a),
                                   wrap_angle(a + direction * M_PI / 2)});
  }
  task.step = std::abs(sweep) * radius / segments;
}

std::shared_ptr<const PlanTask> parse_task(const yaml::Field& f) {
  f.expect_map();
  f.check_keys({"base_path", "arm_posture", "v_max", "omega_max", "ee_v_max", "ee_omega_max", "ee_a_max",
                "base_a_max", "hold_last", "fixed_poses", "solver"});
  auto task = std::make_shared<PlanTask>();
  task->where = f.where();
  parse_base_path(f.child("base_path"), *task);
  const yaml::Field posture = f.child("arm_posture");
  posture.expect_sequence();
  for (std::size_t j = 0; j < posture.node.size(); ++j)
    task->arm_posture.push_back(posture.element(j).as_double());
  task->posture_where = posture.where();
  if (f.has("v_max")) task->v_max = yaml::read_positive(f.child("v_max"), "v_max");
  if (f.has("omega_max")) task->omega_max = yaml::read_positive(f.child("omega_max"), "omega_max");
  for (auto [key, value] :
       {std::pair{"ee_v_max", &task->ee_v_max}, std::pair{"ee_omega_max", &task->ee_omega_max},
        std::pair{"ee_a_max", &task->ee_a_max}, std::pair{"base_a_max", &task->base_a_max}})
    if (f.has(key)) *value = yaml::read_positive(f.child(key), key);
  if (f.has("hold_last")) task->hold_last = f.child("hold_last").as_bool();
  if (f.has("solver")) task->solver = f.child("solver").as_string();
  if (f.has("fixed_poses")) {
    const yaml::Field windows = f.child("fixed_poses");
    windows.expect_sequence();
    const int n = static_cast<int>(task->base_path.size());
    for (std::size_t k = 0; k < windows.node.size(); ++k) {
      const yaml::Field w = windows.element(k);
      w.expect_map();
      w.check_keys({"position", "rpy", "first", "last"});
      FixedPoseWindow window;
      window.where = w.where();
      window.pose = make_pose(yaml::read_vector3(w.child("position")), yaml::read_vector3(w.child("rpy")));
      window.first = waypoint_index(w.child("first"));
      window.last = waypoint_index(w.child("last"));
      if (window.first < 0 || window.first >= n)
        w.child("first").fail("waypoint index out of the initial path (0.." + std::to_string(n - 1) + ")");
      if (window.last < window.first || window.last >= n)
        w.child("last").fail("must be in first.." + std::to_string(n - 1));
      // A waypoint holds one pose: of two windows sharing one, the planner would silently keep the later.
      for (const FixedPoseWindow& other : task->fixed_poses)
        if (window.first <= other.last && other.first <= window.last)
          w.fail("waypoints " + std::to_string(window.first) + ".." + std::to_string(window.last) +
                 " overlap the window at line " + std::to_string(other.where.line) + " (waypoints " +
                 std::to_string(other.first) + ".." + std::to_string(other.last) +
                 "); windows must not share a waypoint (one pose over both: write one window)");
      task->fixed_poses.push_back(window);
    }
  }
  return task;
}

// execution: the closed-loop run (docs/closed_loop.md).
std::shared_ptr<const ExecutionSettings> parse_execution(const yaml::Field& f) {
  f.expect_map();
  f.check_keys({"plant",
                "base_controller",
                "arm_controller",
                "control_rate_hz",
                "settle_s",
                "twist_window_s",
                "twist_from",
                "metrics_rate_hz",
                "speed_floor",
                "curvature_spacing_m",
                "collision_check_rate_hz",
                "position_tolerance",
                "orientation_tolerance",
                "reference",
                "swing",
                "variants",
                "sensor_fault",
                "chassis_stall",
                "faults",
                "measurement_timeout_s",
                "servo_window_s",
                "servo_command_rad",
                "servo_still_rad",
                "servo_still_time_s",
                "replan_drift_m",
                "replan_interval_s",
                "max_overrun"});
  auto e = std::make_shared<ExecutionSettings>();
  e->where = f.where();
  if (f.has("plant")) {
    e->plant = f.child("plant").as_string();
    e->plant_where = f.child("plant").where();
  }
  if (f.has("base_controller")) {
    e->base_controller = f.child("base_controller").as_string();
    e->base_where = f.child("base_controller").where();
  }
  if (f.has("arm_controller")) {
    e->arm_controller = f.child("arm_controller").as_string();
    e->arm_where = f.child("arm_controller").where();
  }
  const auto positive = [&f](const char* key, double& value) {
    if (f.has(key)) value = yaml::read_positive(f.child(key), key);
  };
  positive("control_rate_hz", e->control_rate);
  positive("twist_window_s", e->twist_window);
  positive("metrics_rate_hz", e->metrics_rate);
  positive("speed_floor", e->speed_floor);
  positive("curvature_spacing_m", e->curvature_spacing);
  positive("collision_check_rate_hz", e->collision_check_rate);
  positive("position_tolerance", e->position_tolerance);
  positive("orientation_tolerance", e->orientation_tolerance);
  if (f.has("twist_from")) {
    const std::string from = f.child("twist_from").as_string();
    if (from != "measurement" && from != "poses")
      f.child("twist_from").fail("twist_from must be measurement or poses");
    e->twist_from_poses = from == "poses";
  }
  if (f.has("settle_s")) {
    e->settle = f.child("settle_s").as_double();
    if (!(e->settle >= 0.0)) f.child("settle_s").fail("settle_s must be >= 0");
  }
  if (f.has("reference")) {
    const std::string kind = f.child("reference").as_string();
    if (kind != "plan" && kind != "swing") f.child("reference").fail("reference must be plan or swing");
    e->swing = kind == "swing";
  }
  if (e->swing != f.has("swing")) f.fail("a `swing:` section goes with, and only with, reference: swing");
  if (e->swing) {
    const yaml::Field s = f.child("swing");
    s.expect_map();
    s.check_keys({"base", "arm_posture", "omega_max", "period_s", "duration_s", "step_s"});
    SwingReference& r = e->swing_reference;
    const Eigen::Vector3d base = yaml::read_vector3(s.child("base"));
    r.base = Pose2{base.x(), base.y(), base.z()};
    const yaml::Field posture = s.child("arm_posture");
    posture.expect_sequence();
    for (std::size_t j = 0; j < posture.node.size(); ++j)
      r.arm_posture.push_back(posture.element(j).as_double());
    if (s.has("omega_max")) r.omega_max = yaml::read_positive(s.child("omega_max"), "omega_max");
    if (s.has("period_s")) r.period = yaml::read_positive(s.child("period_s"), "period_s");
    if (s.has("duration_s")) r.duration = yaml::read_positive(s.child("duration_s"), "duration_s");
    if (s.has("step_s")) r.step = yaml::read_positive(s.child("step_s"), "step_s");
  }
  if (f.has("variants")) {
    const yaml::Field list = f.child("variants");
    list.expect_sequence();
    for (std::size_t k = 0; k < list.node.size(); ++k) {
      const yaml::Field v = list.element(k);
      v.expect_map();
      v.check_keys({"name", "arm_controller", "base_controller", "params", "faults"});
      ExecutionVariant variant;
      variant.where = v.has("arm_controller") ? v.child("arm_controller").where() : v.where();
      variant.name = v.child("name").as_string();
      variant.arm_controller =
          v.has("arm_controller") ? v.child("arm_controller").as_string() : e->arm_controller;
      variant.base_controller =
          v.has("base_controller") ? v.child("base_controller").as_string() : e->base_controller;
      if (v.has("params")) {
        const yaml::Field params = v.child("params");
        params.expect_map();
        for (const auto& kv : params.node) {
          const std::string key = params.key(kv.first);
          const yaml::Field value{kv.second, f.file, params.path + "." + key};
          variant.overrides.push_back(RawParameter{key, YAML::Dump(kv.second), value.path, value.where()});
        }
      }
      if (v.has("faults")) variant.faults = parse_fault_list(v.child("faults"));
      for (const ExecutionVariant& other : e->variants)
        if (other.name == variant.name) v.child("name").fail("variant name '" + variant.name + "' repeats");
      e->variants.push_back(std::move(variant));
    }
  }
  parse_faults(f, *e);
  if (f.has("replan_drift_m")) {
    e->replan_drift = f.child("replan_drift_m").as_double();
    if (!(e->replan_drift >= 0.0)) f.child("replan_drift_m").fail("replan_drift_m must be >= 0 (0: never)");
  }
  positive("replan_interval_s", e->replan_interval);
  if (f.has("max_overrun")) {
    e->max_overrun = f.child("max_overrun").as_double();
    if (!(e->max_overrun >= 0.0 && e->max_overrun <= 100.0))
      f.child("max_overrun").fail("max_overrun must be in [0, 100] (a fraction of the planned duration)");
  }
  return e;
}

}  // namespace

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
  if (!yaml::is_file(s.robot_manifest)) {
    robot.fail("robot manifest '" + s.robot_manifest + "' does not exist");
  }
  if (root.has("seed")) s.seed = root.child("seed").as_uint64();
  if (root.has("plugins")) {
    const yaml::Field plugins = root.child("plugins");
    plugins.expect_map();
    s.robot_options.overrides_where = plugins.where();
    for (const auto& instance : plugins.node) {
      const std::string name = plugins.key(instance.first);
      const yaml::Field params{instance.second, path, "plugins." + name};
      params.expect_map();
      for (const auto& kv : params.node) {
        const std::string key = params.key(kv.first);
        const yaml::Field value{kv.second, path, params.path + "." + key};
        s.robot_options.overrides.emplace_back(
            name, RawParameter{key, YAML::Dump(kv.second), value.path, value.where()});
      }
    }
  }
  WorldMemory memory;
  if (root.has("world")) {
    s.world = parse_world(root.child("world"), s.directory, &memory);
    s.world_where = root.child("world").where();
    s.world_mb = memory.world_mb;
  }
  if (root.has("task")) s.task = parse_task(root.child("task"));
  if (root.has("execution")) s.execution = parse_execution(root.child("execution"));
  check_run_limits(root, s, memory);
  return s;
}

std::unique_ptr<Robot> load_robot(const Scenario& scenario) {
  try {
    RobotLoadOptions options = scenario.robot_options;
    options.world = scenario.world.get();
    // The plant the run takes is created even when the manifest lists it disabled (a second plant, e.g.
    // mujoco_plant, kept off for every other use of the manifest).
    if (scenario.execution) options.enable.push_back(scenario.execution->plant);
    return Robot::load(scenario.robot_manifest, options);
  } catch (const ConfigError& e) {
    // A plugin that could not allocate what the world asks for (the esdf plugin's grid): the world's fault.
    if (scenario.world && e.message().find("bad_alloc") != std::string::npos)
      throw ConfigError(
          scenario.world_where, "world",
          fmt::format("the world could not be allocated (about {:.0f} MB at its peak, within its "
                      "memory_budget_mb): {}; coarsen the resolution, shrink the bounds, or set "
                      "memory_budget_mb to what this machine has",
                      scenario.world_mb, e.message()));
    // Errors inside the manifest already name it; say which scenario led there.
    if (e.where().file == scenario.file) throw;
    throw ConfigError(e.where(), e.field(), e.message() + " (robot of scenario " + scenario.file + ")");
  }
}

}  // namespace emma
