// emma eval [--suite paper] -o DIR: runs every scenario, speed and seeded trial of a suite with every method
// (a manifest and its controllers), then writes DIR/tables.md (shaped like the paper's Tables II, III, IV and
// the Sec. IV-D sigma_la figure), DIR/runs.csv (a row per run), DIR/sigma_la.png, DIR/reproduction.md (the
// paper's values beside ours, when the suite names them in `paper_values`), and per run
// DIR/runs/ENTRY/METHOD[/v_V][/trial_K]/metrics.json, with trajectory.csv and the figures (top.png, 3d.png,
// motion.png) for the first trial. Every scenario, robot, controller and task is checked before the first
// run (a bad one stops the suite with every problem listed). Runs that fail are in the tables with why; the
// exit code is 0 once the suite ran (docs/evaluation.md).
// --robot MANIFEST runs every method on that manifest in place of the suite's: the same suite, another robot.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>

#include <fmt/format.h>

#include "cli_checks.hpp"
#include "commands.hpp"
#include "emma/kernel/errors.hpp"
#include "emma/kernel/files.hpp"
#include "emma/kernel/planner.hpp"
#include "emma/kernel/scenario.hpp"
#include "emma/kernel/suite.hpp"
#include "eval_outcome.hpp"
#include "eval_tables.hpp"
#include "figures.hpp"
#include "run_outputs.hpp"
#include "set_option.hpp"

namespace emma::cli {
namespace {

struct EvalOptions {
  std::string suite = "paper";
  std::string robot;  // a manifest in place of every method's; empty: the suite's
  std::string output;
  std::vector<std::string> sets;  // --set INSTANCE.PARAM=VALUE, for every method's robot
  std::string plant;              // --plant INSTANCE, for every run
};

// A (suite entry, method) pair, loaded and checked before anything runs.
struct Prepared {
  const SuiteEntry* entry = nullptr;
  const SuiteMethod* method = nullptr;
  std::size_t method_index = 0;
  Scenario scenario;
  std::unique_ptr<Robot> robot;
  ExecutionSettings settings;
  std::string label;  // the entry's row name
};

std::string slug(const std::string& s) {
  std::string out;
  for (char c : s)
    out += std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::tolower(c)) : '_';
  return out;
}

std::string find_suite(const std::string& name) {
  for (const std::string& candidate :
       {name, "scenarios/suites/" + name + ".yaml", std::string(EMMA_SUITES_DIR) + "/" + name + ".yaml"})
    if (std::filesystem::is_regular_file(candidate)) return candidate;
  throw Error("--suite '" + name + "': no such file, nor scenarios/suites/" + name + ".yaml here or in " +
              EMMA_SUITES_DIR);
}

// Loads every (entry, method) and checks it: scenario, robot, controllers, task. Collects every problem.
std::vector<Prepared> prepare(const Suite& suite, const std::vector<std::string>& sets,
                              const std::string& plant) {
  std::vector<Prepared> out;
  std::vector<std::string> problems;
  std::map<std::string, int> labels;
  for (const SuiteEntry& entry : suite.entries) {
    const std::size_t methods = entry.table == SuiteTable::kAblation ? 1 : suite.methods.size();
    for (std::size_t k = 0; k < methods; ++k) {
      const SuiteMethod& method = suite.methods[k];
      try {
        Prepared p;
        p.entry = &entry;
        p.method = &method;
        p.method_index = k;
        p.scenario = load_scenario(entry.scenario);
        p.scenario.robot_manifest = method.manifest;
        apply_set_options(sets, p.scenario.robot_options);
        apply_plant_option(plant, p.scenario);
        p.label = entry.label.empty() ? p.scenario.name : entry.label;
        if (k == 0 && labels[p.label]++ > 0)
          throw ConfigError(entry.where, "entries", "the label '" + p.label + "' is used twice in the suite");
        p.settings = p.scenario.execution ? *p.scenario.execution : ExecutionSettings{};
        if (!method.base_controller.empty()) p.settings.base_controller = method.base_controller;
        if (!method.arm_controller.empty()) p.settings.arm_controller = method.arm_controller;
        if (entry.table == SuiteTable::kAblation && p.settings.variants.empty())
          throw ConfigError(entry.where, "table", p.scenario.file + " has no execution.variants to ablate");
        if (!p.settings.swing && !p.scenario.task)
          throw Error(p.scenario.file + " has neither a task to plan nor a swing reference: nothing to run");
        p.robot = load_robot(p.scenario);
        check_execution(p.settings, *p.robot);
        if (p.scenario.task && !p.settings.swing) Planner(*p.robot).check(*p.scenario.task);
        out.push_back(std::move(p));
      } catch (const Error& e) {
        problems.push_back(fmt::format("{} with method '{}': {}", entry.scenario, method.name, e.what()));
      }
    }
  }
  if (!problems.empty()) {
    std::string message =
        fmt::format("the suite {} has {} problem(s); nothing was run:", suite.file, problems.size());
    for (const std::string& p : problems) message += "\n  - " + p;
    throw Error(message);
  }
  return out;
}

int run_count(const std::vector<Prepared>& prepared) {
  int n = 0;
  for (const Prepared& p : prepared)
    n += p.entry->table == SuiteTable::kAblation
             ? static_cast<int>(p.settings.variants.size())
             : static_cast<int>(std::max<std::size_t>(1, p.entry->v_max.size())) * p.entry->trials;
  return n;
}

class Progress {
 public:
  explicit Progress(int total) : total_(total), tty_(isatty(STDERR_FILENO) != 0) {}
  void start(const std::string& what) {
    ++done_;
    what_ = what;
    if (!tty_) std::cerr << fmt::format("emma eval: [{}/{}] {}\n", done_, total_, what);
  }
  void tick(double t, double duration) const {
    if (!tty_) return;
    const int width = 30;
    const int filled = static_cast<int>(width * (done_ - 1 + (duration > 0.0 ? t / duration : 0.0)) / total_);
    std::cerr << fmt::format("\r[{}{}] {:3d}/{} {:<60.60}", std::string(filled, '#'),
                             std::string(width - filled, '.'), done_, total_, what_)
              << std::flush;
  }
  void finish() const {
    if (tty_) std::cerr << '\n';
  }

 private:
  int total_, done_ = 0;
  bool tty_;
  std::string what_;
};

// Runs one reference closed loop and writes its files; `figures` also writes the trajectory and plots.
Outcome run_one(const Prepared& p, const Robot& robot, const Path& reference,
                const ExecutionSettings& settings, const std::string& arm, const std::string& variant,
                double v_max, int trial, const CollisionValidator* validator,
                const std::vector<std::string>& plan_problems, const std::string& dir, bool figures,
                Progress& progress, const Replanning* replanning) {
  Outcome o;
  o.entry = p.label;
  o.method = p.method->name;
  o.variant = variant;
  o.table = p.entry->table;
  o.v_max = v_max;
  o.trial = trial;
  o.seed = p.scenario.seed + static_cast<std::uint64_t>(trial);
  o.plan_feasible = plan_problems.empty();
  const RunResult run = run_closed_loop(
      robot, reference, settings, arm, o.seed, [&progress](double t, double d) { progress.tick(t, d); },
      replanning);
  o.metrics = compute_metrics(run, settings, validator);
  for (const std::string& v : plan_problems) o.failures.push_back("plan infeasible: " + v);
  for (const std::string& f : o.metrics.failures) o.failures.push_back(f);
  std::filesystem::create_directories(dir);
  write_file_atomically(dir + "/metrics.json", [&](std::ostream& out) {
    Json j = metrics_json(p.scenario, o.seed, settings, variant, arm, run, o.metrics,
                          to_string(p.method->reference));
    j["suite"] = {{"entry", p.label}, {"method", p.method->name},         {"v_max_m_per_s", v_max},
                  {"trial", trial},   {"plan_feasible", o.plan_feasible}, {"plan_violations", plan_problems}};
    out << j.dump(2) << '\n';
  });
  if (figures) {
    // At the metrics' rate: the control rate's log of every first trial would be gigabytes.
    write_trajectory_csv(
        dir + "/trajectory.csv", run,
        std::max(1, static_cast<int>(std::lround(settings.control_rate / settings.metrics_rate))));
    write_replans_csv(dir, run);
    write_run_figures(dir, p.label + " (" + p.method->name + (variant.empty() ? "" : ", " + variant) + ")",
                      robot.world(), reference, run, o.metrics);
  }
  return o;
}

void run_prepared(const Prepared& p, const std::string& output, Progress& progress,
                  std::vector<Outcome>& out) {
  const std::string base_dir = output + "/runs/" + slug(p.label) + "/" + slug(p.method->name);
  std::unique_ptr<CollisionValidator> validator;
  if (p.robot->world() != nullptr)
    validator = std::make_unique<CollisionValidator>(p.robot->model(), *p.robot->world(),
                                                     p.robot->manifest().clearances);
  std::optional<Planner> planner;  // a fresh one per plan; the run replans with it
  const auto plan = [&](const PlanTask& task, std::vector<std::string>& problems) {
    if (p.settings.swing) return swing_reference_path(*p.robot, p.settings.swing_reference);
    // A method from the task never sees EMMa's plan, and never replans with EMMa's planner.
    if (p.method->reference == ReferenceSource::kTask) return Planner(*p.robot).task_path(task);
    PlanResult r = planner.emplace(*p.robot).plan(task);
    problems = r.violations;  // infeasible plans still run: the table says so
    return std::move(r.path);
  };
  if (p.entry->table == SuiteTable::kAblation) {
    std::vector<std::string> problems;
    const PlanTask task = p.scenario.task ? *p.scenario.task : PlanTask{};
    const Path reference = plan(task, problems);
    std::optional<Replanning> replanning;  // the swing has no task to replan
    if (planner) replanning.emplace(Replanning{*planner, task});
    for (const ExecutionVariant& variant : p.settings.variants) {
      progress.start(fmt::format("{} / {}", p.label, variant.name));
      Scenario s = p.scenario;
      for (const RawParameter& override : variant.overrides)
        s.robot_options.overrides.emplace_back(variant.arm_controller, override);
      const std::unique_ptr<Robot> robot = load_robot(s);
      ExecutionSettings settings = p.settings;
      settings.base_controller = variant.base_controller;
      out.push_back(run_one(p, *robot, reference, settings, variant.arm_controller, variant.name,
                            p.scenario.task ? p.scenario.task->v_max : 0.0, 0, validator.get(), problems,
                            base_dir + "/" + slug(variant.name), true, progress,
                            replanning ? &*replanning : nullptr));
    }
    return;
  }
  const PlanTask default_task = p.scenario.task ? *p.scenario.task : PlanTask{};
  const std::vector<double> speeds =
      p.entry->v_max.empty() ? std::vector<double>{default_task.v_max} : p.entry->v_max;
  for (double v : speeds) {
    PlanTask task = default_task;
    task.v_max = v;
    std::vector<std::string> problems;
    const std::string at = p.entry->v_max.empty() ? "" : fmt::format(" at {} m/s", v);
    progress.start(fmt::format("{} / {}{}: plan and trial 0", p.label, p.method->name, at));
    const Path reference = plan(task, problems);
    std::optional<Replanning> replanning;
    if (planner) replanning.emplace(Replanning{*planner, task});
    for (int trial = 0; trial < p.entry->trials; ++trial) {
      std::string dir = base_dir;
      if (!p.entry->v_max.empty()) dir += fmt::format("/v_{}", v);
      if (p.entry->trials > 1) dir += fmt::format("/trial_{}", trial);
      if (trial > 0) progress.start(fmt::format("{} / {}{}: trial {}", p.label, p.method->name, at, trial));
      out.push_back(run_one(p, *p.robot, reference, p.settings, p.settings.arm_controller, "", v, trial,
                            validator.get(), problems, dir, trial == 0, progress,
                            replanning ? &*replanning : nullptr));
    }
  }
}

void run_eval(const EvalOptions& o) {
  Suite suite = load_suite(find_suite(o.suite));
  // Each method's controllers then name instances of this manifest; prepare() reports any it lacks.
  if (!o.robot.empty())
    for (SuiteMethod& m : suite.methods) m.manifest = o.robot;
  std::cerr << fmt::format("emma eval: checking the {} entries of suite '{}'...\n", suite.entries.size(),
                           suite.name);
  const std::vector<Prepared> prepared = prepare(suite, o.sets, o.plant);
  // Read before the runs, so a bad file stops the suite before minutes of work.
  std::optional<PaperValues> paper;
  if (!suite.paper_values.empty()) paper = load_paper_values(suite.paper_values);
  create_output_folder("-o", o.output);
  Progress progress(run_count(prepared));
  std::vector<Outcome> runs;
  for (const Prepared& p : prepared) run_prepared(p, o.output, progress, runs);
  progress.finish();

  std::string made_by = o.suite;  // the command's arguments that shape the results
  if (!o.robot.empty()) made_by += " --robot " + o.robot;
  for (const std::string& set : o.sets) made_by += " --set " + set;
  if (!o.plant.empty()) made_by += " --plant " + o.plant;
  const std::string tables = write_eval_reports(o.output, made_by, suite, runs, paper ? &*paper : nullptr);
  int succeeded = 0;
  for (const Outcome& r : runs) succeeded += r.success() ? 1 : 0;
  fmt::print("{}\n{} runs, {} succeeded. Written: {}/tables.md, {}/runs.csv, {}/sigma_la.png, {}{}/runs/\n",
             tables, runs.size(), succeeded, o.output, o.output, o.output,
             paper ? o.output + "/reproduction.md, " : "", o.output);
}

}  // namespace

void add_eval_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "eval", "Run an evaluation suite (the paper's experiments) and write tables.md, runs.csv and figures");
  auto o = std::make_shared<EvalOptions>();
  cmd->add_option("--suite", o->suite, "suite name (scenarios/suites/NAME.yaml) or file")
      ->capture_default_str();
  cmd->add_option("--robot", o->robot,
                  "robot manifest run by every method in place of the suite's (each method's controllers "
                  "must be instances of it)")
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", o->output, "output folder (created)")->required();
  add_set_option(*cmd, o->sets);
  add_plant_option(*cmd, o->plant);
  cmd->callback([o] { run_eval(*o); });
}

}  // namespace emma::cli
