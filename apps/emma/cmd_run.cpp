// emma run MANIFEST SCENARIO -o DIR: plans the scenario's task (or builds its swing reference), then runs it
// closed loop (plant <-> base MPC + arm F3B, paper Sec. III-D) and writes per run
// DIR[/VARIANT]/trajectory.csv (every control tick) and metrics.json (README, "Closed-loop runs" for the
// definitions); with variants also DIR/table.md (shaped like the paper's Table IV). Exit 0 when every run met
// its success criteria, 5 when the plan is infeasible (nothing is run unless --run-infeasible), 6 when a run
// failed (files still written).
#include <unistd.h>

#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "commands.hpp"
#include "emma/kernel/errors.hpp"
#include "emma/kernel/files.hpp"
#include "emma/kernel/metrics.hpp"
#include "emma/kernel/planner.hpp"
#include "emma/kernel/scenario.hpp"
#include "json_output.hpp"

namespace emma::cli {
namespace {

struct RunOptions {
  std::string manifest;
  std::string scenario;
  std::string output;
  std::string variant;
  bool run_infeasible = false;
};

void write_trajectory_csv(const std::string& file, const RunResult& run) {
  write_file_atomically(file, [&](std::ostream& out) {
    out << "t,ee_x,ee_y,ee_z,ee_roll,ee_pitch,ee_yaw,ref_x,ref_y,ref_z,ref_roll,ref_pitch,ref_yaw,base_x,"
           "base_y,"
           "base_z,base_roll,base_pitch,base_yaw";
    const int dof = run.samples.empty() ? 0 : static_cast<int>(run.samples.front().q.size());
    for (int j = 1; j <= dof; ++j) out << ",q" << j;
    for (int j = 1; j <= dof; ++j) out << ",qdot_cmd" << j;
    out << ",v_cmd,omega_cmd,fixed\n";
    const auto pose = [&out](const Eigen::Isometry3d& x) {
      const Eigen::Vector3d p = x.translation();
      const Eigen::Vector3d rpy = rotation_to_rpy(x.linear());  // R = Rz(yaw) Ry(pitch) Rx(roll)
      out << fmt::format(",{:.7f},{:.7f},{:.7f},{:.7f},{:.7f},{:.7f}", p.x(), p.y(), p.z(), rpy.x(), rpy.y(),
                         rpy.z());
    };
    for (const RunSample& s : run.samples) {
      out << fmt::format("{:.4f}", s.t);
      pose(s.ee);
      pose(s.ee_reference);
      pose(s.chassis);
      for (int j = 0; j < dof; ++j) out << fmt::format(",{:.7f}", s.q[j]);
      for (int j = 0; j < dof; ++j) out << fmt::format(",{:.7f}", s.qdot_command[j]);
      out << fmt::format(",{:.6f},{:.6f},{}\n", s.v_command, s.omega_command, s.fixed ? 1 : 0);
    }
  });
}

Json metrics_json(const Scenario& scenario, const ExecutionSettings& e, const std::string& variant,
                  const std::string& arm, const RunResult& run, const RunMetrics& m) {
  Json j;
  j["scenario"] = {{"name", scenario.name}, {"file", scenario.file}, {"seed", scenario.seed}};
  j["variant"] = variant;
  j["controllers"] = {{"plant", e.plant}, {"base", e.base_controller}, {"arm", arm}};
  j["settings"] = {{"control_rate_hz", e.control_rate},
                   {"settle_s", e.settle},
                   {"twist_window_s", e.twist_window},
                   {"twist_from", e.twist_from_poses ? "poses" : "measurement"},
                   {"metrics_rate_hz", e.metrics_rate},
                   {"collision_check_rate_hz", e.collision_check_rate},
                   {"position_tolerance_m", e.position_tolerance},
                   {"orientation_tolerance_rad", e.orientation_tolerance},
                   {"reference", e.swing ? "swing" : "plan"}};
  j["success"] = m.success;
  j["failures"] = m.failures;
  j["run"] = {
      {"status", to_string(run.status)},     {"stop_reason", run.stop_reason},
      {"stop_time_s", run.stop_time},        {"duration_s", run.samples.empty() ? 0.0 : run.samples.back().t},
      {"control_ticks", run.samples.size()}, {"ik_warnings", run.ik_warnings},
      {"wall_seconds", run.wall_seconds}};
  j["timing_s"] = {{"base_solve_mean", run.base_timing.mean},
                   {"base_solve_max", run.base_timing.max},
                   {"base_solves", run.base_timing.ticks},
                   {"arm_tick_mean", run.arm_timing.mean},
                   {"arm_tick_max", run.arm_timing.max}};
  j["ee_motion"] = {{"sigma_la_m_per_s2", m.sigma_la},
                    {"sigma_aa_rad_per_s2", m.sigma_aa},
                    {"kappa_max_per_m", m.kappa_max},
                    {"kappa_speed_floor_m_per_s", m.speed_floor},
                    {"p_max_m", m.p_max},
                    {"v_mean_m_per_s", m.v_mean},
                    {"v_max_m_per_s", m.v_max},
                    {"a_mean_m_per_s2", m.a_mean},
                    {"a_max_m_per_s2", m.a_max},
                    {"sample_rate_hz", m.sample_rate}};
  const auto or_null = [](double v) { return v < 0.0 ? Json(nullptr) : Json(v); };
  j["tracking"] = {{"position_error_mean_m", m.position_error_mean},
                   {"position_error_rms_m", m.position_error_rms},
                   {"position_error_max_m", m.position_error_max},
                   {"orientation_error_mean_rad", m.orientation_error_mean},
                   {"orientation_error_max_rad", m.orientation_error_max},
                   {"fixed_window_position_error_max_m", or_null(m.fixed_position_error_max)},
                   {"fixed_window_orientation_error_max_rad", or_null(m.fixed_orientation_error_max)}};
  if (m.validated) {
    Json parts;
    for (int p = 0; p < 3; ++p) parts[body_part_name(static_cast<BodyPart>(p))] = m.min_clearance[p];
    j["collisions"] = {{"collision_free", m.collision_free},
                       {"clearances_respected", m.clearances_respected},
                       {"first_violation_t_s", or_null(m.first_collision_t)},
                       {"first_violation", m.first_collision},
                       {"min_clearance_m", parts}};
  } else {
    j["collisions"] = nullptr;  // no world: nothing to collide with was checked
  }
  return j;
}

struct VariantRow {
  std::string name;
  RunMetrics metrics;
};

std::string table_markdown(const std::vector<VariantRow>& rows) {
  std::string t =
      "| | p_max (m) | v_mean (m/s) | v_max (m/s) | a_mean (m/s^2) | a_max (m/s^2) | sigma_la (m/s^2) | "
      "sigma_aa (rad/s^2) | success |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const VariantRow& r : rows) {
    const RunMetrics& m = r.metrics;
    t += fmt::format("| {} | {:.4f} | {:.4f} | {:.4f} | {:.4f} | {:.4f} | {:.4f} | {:.4f} | {} |\n", r.name,
                     m.p_max, m.v_mean, m.v_max, m.a_mean, m.a_max, m.sigma_la, m.sigma_aa,
                     m.success ? "yes" : "no");
  }
  return t;
}

void run_run(const RunOptions& o) {
  Scenario scenario = load_scenario(o.scenario);
  scenario.robot_manifest = o.manifest;  // the command line's manifest runs the scenario
  const ExecutionSettings settings = scenario.execution ? *scenario.execution : ExecutionSettings{};
  if (!settings.swing && !scenario.task)
    throw Error(o.scenario + " has neither a task to plan nor a swing reference: nothing to run");
  std::vector<ExecutionVariant> variants = settings.variants;
  if (variants.empty()) variants.push_back(ExecutionVariant{"", settings.arm_controller, {}, settings.where});
  if (!o.variant.empty()) {
    const auto it = std::find_if(variants.begin(), variants.end(),
                                 [&](const ExecutionVariant& v) { return v.name == o.variant; });
    if (it == variants.end()) throw Error("--variant '" + o.variant + "' is not a variant of " + o.scenario);
    variants = {*it};
  }
  std::unique_ptr<Robot> robot = load_robot(scenario);
  check_execution(settings, *robot);  // before any planning or running
  std::filesystem::create_directories(o.output);

  Path reference;
  if (settings.swing) {
    reference = swing_reference_path(*robot, settings.swing_reference);
  } else {
    Planner planner(*robot);
    std::cerr << fmt::format("emma run: planning {} ({} waypoints)...\n", scenario.name,
                             scenario.task->base_path.size());
    const PlanResult plan = planner.plan(*scenario.task);
    if (!plan.feasible) {
      std::cerr << "emma run: the plan is infeasible:";
      for (const std::string& v : plan.violations) std::cerr << "\n  - " << v;
      std::cerr << '\n';
      if (!o.run_infeasible) {
        std::cerr << "(not run; --run-infeasible runs it anyway)\n";
        throw CLI::RuntimeError(kExitInfeasible);
      }
    }
    reference = plan.path;
  }
  std::unique_ptr<CollisionValidator> validator;
  if (robot->world() != nullptr)
    validator =
        std::make_unique<CollisionValidator>(robot->model(), *robot->world(), robot->manifest().clearances);

  std::vector<VariantRow> rows;
  bool all_succeeded = true;
  for (const ExecutionVariant& variant : variants) {
    std::unique_ptr<Robot> variant_robot;
    const Robot* runner = robot.get();
    if (!variant.overrides.empty()) {  // the variant's controller parameters on top of the scenario's
      Scenario s = scenario;
      for (const RawParameter& p : variant.overrides)
        s.robot_options.overrides.emplace_back(variant.arm_controller, p);
      variant_robot = load_robot(s);
      runner = variant_robot.get();
    }
    const std::string label = variant.name.empty() ? scenario.name : variant.name;
    // Progress on a terminal only (a log file would fill with carriage returns).
    const bool tty = isatty(STDERR_FILENO) != 0;
    const RunResult run = run_closed_loop(
        *runner, reference, settings, variant.arm_controller, scenario.seed,
        [&label, tty](double t, double duration) {
          if (tty) std::cerr << fmt::format("\r{}: {:5.1f} / {:.1f} s", label, t, duration) << std::flush;
        });
    if (tty) std::cerr << '\n';
    const RunMetrics m = compute_metrics(run, settings, validator.get());
    const std::string dir = variant.name.empty() ? o.output : o.output + "/" + variant.name;
    std::filesystem::create_directories(dir);
    write_trajectory_csv(dir + "/trajectory.csv", run);
    write_file_atomically(dir + "/metrics.json", [&](std::ostream& out) {
      out << metrics_json(scenario, settings, variant.name, variant.arm_controller, run, m).dump(2) << '\n';
    });
    fmt::print("{}: {} ({:.1f} s simulated in {:.2f} s)\n", label, m.success ? "success" : "FAILED",
               run.samples.empty() ? 0.0 : run.samples.back().t, run.wall_seconds);
    fmt::print("  EE tracking  mean {:.4f} m, max {:.4f} m; {}\n", m.position_error_mean,
               m.position_error_max,
               m.fixed_position_error_max < 0.0
                   ? std::string("no fixed-pose window")
                   : fmt::format("fixed windows max {:.4f} m / {:.4f} rad", m.fixed_position_error_max,
                                 m.fixed_orientation_error_max));
    fmt::print(
        "  EE motion    sigma_la {:.4f} m/s^2, sigma_aa {:.4f} rad/s^2, kappa_max {:.3f} 1/m, p_max {:.4f} "
        "m\n",
        m.sigma_la, m.sigma_aa, m.kappa_max, m.p_max);
    if (m.validated)
      fmt::print("  clearance    EE {:.3f} m, arm {:.3f} m, base {:.3f} m (FCL){}\n",
                 m.min_clearance[static_cast<int>(BodyPart::kEndEffector)],
                 m.min_clearance[static_cast<int>(BodyPart::kArm)],
                 m.min_clearance[static_cast<int>(BodyPart::kBase)], m.collision_free ? "" : ", COLLISION");
    fmt::print(
        "  control      base MPC {:.3f} ms mean / {:.3f} ms max per solve; arm {:.2f} us mean per tick\n",
        1e3 * run.base_timing.mean, 1e3 * run.base_timing.max, 1e6 * run.arm_timing.mean);
    for (const std::string& f : m.failures) fmt::print("  failure      {}\n", f);
    fmt::print("  written      {0}/trajectory.csv, {0}/metrics.json\n", dir);
    all_succeeded = all_succeeded && m.success;
    rows.push_back({label, m});
  }
  if (settings.variants.size() > 0 && o.variant.empty()) {
    const std::string table = table_markdown(rows);
    write_file_atomically(o.output + "/table.md", [&](std::ostream& out) {
      out << "# " << scenario.name
          << "\n\nEE motion over the run (definitions: README, \"Closed-loop runs\").\n\n"
          << table;
    });
    fmt::print("\n{}written      {}/table.md\n", table, o.output);
  }
  if (!all_succeeded) throw CLI::RuntimeError(kExitRunFailed);
}

}  // namespace

void add_run_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Plan and run a scenario closed loop (plant, base MPC, F3B); exit 5 infeasible plan, 6 failed run");
  auto o = std::make_shared<RunOptions>();
  cmd->add_option("MANIFEST", o->manifest,
                  "robot manifest (YAML); it runs the scenario in place of the scenario's robot")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("SCENARIO", o->scenario, "scenario (YAML) with a task or a swing reference, and execution")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", o->output,
                  "output folder (created): trajectory.csv and metrics.json per run, table.md for variants")
      ->required();
  cmd->add_option("--variant", o->variant, "run only this variant of the scenario's execution.variants");
  cmd->add_flag("--run-infeasible", o->run_infeasible, "run the best path even when the plan is infeasible");
  cmd->callback([o] { run_run(*o); });
}

}  // namespace emma::cli
