// emma run MANIFEST SCENARIO -o DIR: plans the scenario's task (or builds its swing reference), then runs it
// closed loop (plant <-> base MPC + arm F3B, paper Sec. III-D) and writes per run
// DIR[/VARIANT]/trajectory.csv (every control tick), path.csv (the reference tracked), metrics.json
// (docs/closed_loop.md for the definitions) and the figures top, 3d, motion (.png, or --format svg|pdf);
// with variants also DIR/table.md
// (shaped like the paper's Table IV). Exit 0 when every run met its success criteria, 5 when the plan is
// infeasible (nothing is run unless --run-infeasible), 6 when a run failed (files still written).
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli_checks.hpp"
#include "commands.hpp"
#include "emma/sdk/errors.hpp"
#include "emma/sdk/files.hpp"
#include "emma/kernel/metrics.hpp"
#include "emma/kernel/planner.hpp"
#include "emma/kernel/scenario.hpp"
#include "figures.hpp"
#include "json_output.hpp"
#include "run_outputs.hpp"
#include "set_option.hpp"

namespace emma::cli {
namespace {

struct RunOptions {
  std::string manifest;
  std::string scenario;
  std::string output;
  std::string variant;
  bool run_infeasible = false;
  std::optional<double> replan_drift;  // m, in place of the scenario's execution.replan_drift_m
  std::string reference = "plan";      // plan: EMMa's planned path; task: the task alone (a baseline's input)
  std::vector<std::string> sets;       // --set INSTANCE.PARAM=VALUE
  FigureFormat format = FigureFormat::kPng;
  std::string plant;                   // --plant INSTANCE, in place of the scenario's execution.plant
};

void run_run(const RunOptions& o) {
  Scenario scenario = load_scenario(o.scenario);
  scenario.robot_manifest = o.manifest;  // the command line's manifest runs the scenario
  apply_set_options(o.sets, scenario.robot_options);
  apply_plant_option(o.plant, scenario);
  ExecutionSettings settings = scenario.execution ? *scenario.execution : ExecutionSettings{};
  if (o.replan_drift) settings.replan_drift = *o.replan_drift;
  if (!settings.swing && !scenario.task)
    throw Error(o.scenario + " has neither a task to plan nor a swing reference: nothing to run");
  std::vector<ExecutionVariant> variants = settings.variants;
  if (variants.empty()) {
    ExecutionVariant only;
    only.arm_controller = settings.arm_controller;
    only.base_controller = settings.base_controller;
    only.where = settings.where;
    variants.push_back(only);
  }
  if (!o.variant.empty()) {
    const auto it = std::find_if(variants.begin(), variants.end(),
                                 [&](const ExecutionVariant& v) { return v.name == o.variant; });
    if (it == variants.end()) throw Error("--variant '" + o.variant + "' is not a variant of " + o.scenario);
    variants = {*it};
  }
  std::unique_ptr<Robot> robot = load_robot(scenario);
  check_execution(settings, *robot);  // before any planning or running
  create_output_folder("-o", o.output);

  Path reference;
  std::optional<Planner> planner;  // plans the task, and replans during the runs
  Json plan_json = nullptr;        // the plan's feasibility in metrics.json; null for a swing reference
  if (settings.swing) {
    reference = swing_reference_path(*robot, settings.swing_reference);
  } else if (o.reference == "task") {
    reference = Planner(*robot).task_path(*scenario.task);  // no plan, and no replanning with it
  } else {
    std::cerr << fmt::format("emma run: planning {} ({} waypoints)...\n", scenario.name,
                             scenario.task->base_path.size());
    const PlanResult plan = planner.emplace(*robot).plan(*scenario.task);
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
    plan_json = {{"feasible", plan.feasible}, {"violations", plan.violations}};
  }
  std::unique_ptr<CollisionValidator> validator;
  if (robot->world() != nullptr)
    validator =
        std::make_unique<CollisionValidator>(robot->model(), *robot->world(), robot->manifest().clearances);

  std::optional<Replanning> replanning;  // the swing has no task to replan
  if (planner) replanning.emplace(Replanning{*planner, *scenario.task});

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
    ExecutionSettings run_settings = settings;
    run_settings.base_controller = variant.base_controller;
    if (variant.faults) run_settings.faults = *variant.faults;
    const std::string label = variant.name.empty() ? scenario.name : variant.name;
    // Progress on a terminal only (a log file would fill with carriage returns).
    const bool tty = isatty(STDERR_FILENO) != 0;
    const RunResult run = run_closed_loop(
        *runner, reference, run_settings, variant.arm_controller, scenario.seed,
        [&label, tty](double t, double duration) {
          if (tty) std::cerr << fmt::format("\r{}: {:5.1f} / {:.1f} s", label, t, duration) << std::flush;
        },
        replanning ? &*replanning : nullptr);
    if (tty) std::cerr << '\n';
    const RunMetrics m = compute_metrics(run, run_settings, validator.get());
    const std::string dir = variant.name.empty() ? o.output : o.output + "/" + variant.name;
    std::filesystem::create_directories(dir);
    write_trajectory_csv(dir + "/trajectory.csv", run);
    write_path_csv(dir + "/path.csv", reference);  // what the controllers tracked
    write_file_atomically(dir + "/metrics.json", [&](std::ostream& out) {
      Json j = metrics_json(scenario, scenario.seed, run_settings, variant.name, variant.arm_controller, run,
                            m, o.reference);
      j["plan"] = plan_json;
      out << j.dump(2) << '\n';
    });
    const bool replanned = write_replans_csv(dir, run);
    const std::vector<std::string> figures =
        write_run_figures(dir, o.format, label, runner->world(), reference, run, m);
    print_run_summary(label, run, m);
    fmt::print("  written      {0}/trajectory.csv, {0}/path.csv, {0}/metrics.json, {1}{2}\n", dir,
               replanned ? dir + "/replans.csv, " : "", fmt::join(figures, ", "));
    all_succeeded = all_succeeded && m.success;
    rows.push_back({label, m, ""});
  }
  if (settings.variants.size() > 0 && o.variant.empty()) {
    const std::string table = ablation_table_markdown(rows);
    write_file_atomically(o.output + "/table.md", [&](std::ostream& out) {
      out << "# " << scenario.name << "\n\nEE motion over the run (definitions: docs/closed_loop.md).\n\n"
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
  cmd->add_option("--replan-drift", o->replan_drift,
                  "m: replan when the chassis is this far from its reference (0: never); in place of the "
                  "scenario's execution.replan_drift_m")
      ->check(finite_number())
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--reference", o->reference,
                  "what the controllers track: plan (EMMa's planned path) or task (the task alone: initial "
                  "base path and posture, fixed poses over their windows, timed at the task's limits; "
                  "what the paper gives its baselines, never replanned)")
      ->check(CLI::IsMember({"plan", "task"}))
      ->capture_default_str();
  add_set_option(*cmd, o->sets);
  add_figure_format_option(*cmd, o->format);
  add_plant_option(*cmd, o->plant);
  cmd->callback([o] { run_run(*o); });
}

}  // namespace emma::cli
