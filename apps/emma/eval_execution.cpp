#include "eval_execution.hpp"

#include <cmath>
#include <filesystem>
#include <optional>

#include <fmt/format.h>

#include "emma/sdk/files.hpp"
#include "emma/kernel/planner.hpp"
#include "eval_progress.hpp"
#include "figures.hpp"
#include "run_outputs.hpp"
#include "view_data.hpp"
#include "view_page.hpp"
#include "worker_pool.hpp"

namespace emma::cli {
namespace {

// Runs [begin, end) of one plan: the same prepared pair and speed.
struct PlanGroup {
  std::size_t begin = 0, end = 0;
};

std::vector<PlanGroup> plan_groups(const std::vector<SuiteRun>& runs) {
  std::vector<PlanGroup> groups;
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (groups.empty() || runs[i].prepared != runs[i - 1].prepared || runs[i].v_max != runs[i - 1].v_max)
      groups.push_back({i, i + 1});
    else
      groups.back().end = i + 1;
  return groups;
}

// What one closed-loop run needs beyond its pair: the robot it runs on (a variant's own), its settings and
// the reference with the plan's verdict.
struct RunInputs {
  const Robot* robot = nullptr;
  ExecutionSettings settings;
  std::string arm, variant;
  const Path* reference = nullptr;
  const std::vector<std::string>* plan_problems = nullptr;
  const Replanning* replanning = nullptr;
};

// Runs one reference closed loop and writes its files; with `figures` also the trajectory, the reference,
// the plots in that format and the 3D view.
Outcome run_one(const Prepared& p, const SuiteRun& r, const RunInputs& in, const std::string& dir,
                std::optional<FigureFormat> figures, EvalProgress& progress, int worker) {
  Outcome o;
  o.id = r.id;
  o.entry = p.label;
  o.method = p.method->name;
  o.variant = in.variant;
  o.table = p.entry->table;
  o.v_max = r.v_max;
  o.trial = r.trial;
  o.seed = r.seed;
  o.plan_feasible = in.plan_problems->empty();
  const RunResult run = run_closed_loop(
      *in.robot, *in.reference, in.settings, in.arm, o.seed,
      [&progress, worker](double t, double d) { progress.tick(worker, t, d); }, in.replanning);
  o.metrics = compute_metrics(run, in.settings, p.validator.get());
  for (const std::string& v : *in.plan_problems) o.failures.push_back("plan infeasible: " + v);
  for (const std::string& f : o.metrics.failures) o.failures.push_back(f);
  std::filesystem::create_directories(dir);
  write_file_atomically(dir + "/metrics.json", [&](std::ostream& out) {
    Json j = metrics_json(p.scenario, o.seed, in.settings, in.variant, in.arm, run, o.metrics,
                          to_string(p.method->reference));
    j["suite"] = {
        {"entry", p.label}, {"method", p.method->name},         {"v_max_m_per_s", r.v_max},
        {"trial", r.trial}, {"plan_feasible", o.plan_feasible}, {"plan_violations", *in.plan_problems}};
    out << j.dump(2) << '\n';
  });
  if (figures) {
    // At the metrics' rate: the control rate's log of every first trial would be gigabytes.
    write_trajectory_csv(
        dir + "/trajectory.csv", run,
        std::max(1, static_cast<int>(std::lround(in.settings.control_rate / in.settings.metrics_rate))));
    write_replans_csv(dir, run);
    write_path_csv(dir + "/path.csv", *in.reference);
    if (view_page_available())
      write_view(dir, dir + "/view.html",
                 {&in.robot->model(), in.robot->world(), in.robot->manifest().clearances});
    write_run_figures(dir, *figures,
                      p.label + " (" + p.method->name + (in.variant.empty() ? "" : ", " + in.variant) + ")",
                      in.robot->world(), *in.reference, run, o.metrics);
  }
  return o;
}

// Plans the group's reference (or builds the swing), then runs each of its runs into out[run index].
void run_group(const std::vector<Prepared>& prepared, const std::vector<SuiteRun>& runs, const PlanGroup& g,
               const std::string& output, FigureFormat format, EvalProgress& progress, int worker,
               std::vector<Outcome>& out) {
  const Prepared& p = prepared[runs[g.begin].prepared];
  const bool ablation = p.entry->table == SuiteTable::kAblation;
  PlanTask task = p.scenario.task ? *p.scenario.task : PlanTask{};
  if (!ablation) task.v_max = runs[g.begin].v_max;
  const std::string at = p.entry->v_max.empty() ? "" : fmt::format(" at {} m/s", task.v_max);
  std::optional<Planner> planner;  // the run replans with it
  std::vector<std::string> problems;
  Path reference;
  if (p.settings.swing) {
    reference = swing_reference_path(*p.robot, p.settings.swing_reference);
  } else if (p.method->reference == ReferenceSource::kTask) {
    // A method from the task never sees EMMa's plan, and never replans with EMMa's planner.
    reference = Planner(*p.robot).task_path(task);
  } else {
    PlanResult plan = planner.emplace(*p.robot).plan(task);
    problems = plan.violations;  // infeasible plans still run: the table says so
    reference = std::move(plan.path);
  }
  std::optional<Replanning> replanning;  // the swing has no task to replan
  if (planner) replanning.emplace(Replanning{*planner, task});
  RunInputs in{p.robot.get(), p.settings, p.settings.arm_controller,          "",
               &reference,    &problems,  replanning ? &*replanning : nullptr};
  for (std::size_t i = g.begin; i < g.end; ++i) {
    const SuiteRun& r = runs[i];
    const std::string dir = output + "/runs/" + r.id;
    if (ablation) {
      const ExecutionVariant& variant = p.settings.variants[static_cast<std::size_t>(r.variant)];
      progress.start(worker, fmt::format("{} / {}", p.label, variant.name));
      Scenario s = p.scenario;
      for (const RawParameter& override : variant.overrides)
        s.robot_options.overrides.emplace_back(variant.arm_controller, override);
      const std::unique_ptr<Robot> robot = load_robot(s);
      in.robot = robot.get();
      in.settings.base_controller = variant.base_controller;
      in.settings.faults = variant.faults ? *variant.faults : p.settings.faults;
      in.arm = variant.arm_controller;
      in.variant = variant.name;
      out[i] = run_one(p, r, in, dir, format, progress, worker);
    } else {
      progress.start(worker, fmt::format("{} / {}{}: {}trial {}", p.label, p.method->name, at,
                                         i == g.begin ? "plan and " : "", r.trial));
      out[i] = run_one(p, r, in, dir, r.trial == 0 ? std::optional(format) : std::nullopt, progress, worker);
    }
    progress.finish(worker);
  }
}

}  // namespace

std::vector<Outcome> execute_runs(const std::vector<Prepared>& prepared, const std::vector<SuiteRun>& runs,
                                  const std::string& output, int jobs, FigureFormat format) {
  const std::vector<PlanGroup> groups = plan_groups(runs);
  const int workers = static_cast<int>(std::min<std::size_t>(groups.size(), static_cast<std::size_t>(jobs)));
  EvalProgress progress(static_cast<int>(runs.size()), std::max(1, workers));
  std::vector<Outcome> out(runs.size());
  run_on_workers(groups.size(), workers, [&](std::size_t g, int worker) {
    run_group(prepared, runs, groups[g], output, format, progress, worker, out);
  });
  progress.close();
  return out;
}

}  // namespace emma::cli
