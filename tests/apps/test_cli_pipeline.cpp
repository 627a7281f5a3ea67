// The `emma` command line end to end, the pipeline's commands: plan (feasible, infeasible, without a world),
// run (sensor faults, replans, the ablation's variants, bad controllers), --set, and eval (the suite's
// criteria, baselines that never read the plan, the reproduction table, a bad scenario stopping it all).
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "cli_helpers.hpp"
#include "emma/kernel/scenario.hpp"

namespace {

using namespace cli_test;  // run, read_file, read_lines, Result, ScratchDir, kSource

const std::string kUr5e = kSource + "/robots/raigor_ur5e/manifest.yaml";

// path.csv's header, as the issue states it (replans.csv puts "replan," before it).
const std::string kPathCsvHeader =
    "i,t,ee_x,ee_y,ee_z,ee_roll,ee_pitch,ee_yaw,base_x,base_y,base_yaw,q1,q2,q3,q4,q5,q6,fixed,marked,"
    "inserted";

}  // namespace

TEST(Cli, PlanWritesThePathTheJsonAndSaysFeasibleOrNot) {
  const ScratchDir scratch("emma_cli_plan");
  const std::string& dir = scratch.path;
  const Result r =
      run("plan " + kUr5e + " " + kSource + "/scenarios/grasping_during_locomotion.yaml -o " + dir);
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 5) << r.err;
  EXPECT_EQ(r.exit_code == 0, r.out.find("result      feasible") != std::string::npos) << r.out;
  const std::vector<std::string> lines = read_lines(dir + "/path.csv");
  ASSERT_GT(lines.size(), 100u);
  EXPECT_EQ(lines[0], kPathCsvHeader);
  std::ifstream json(dir + "/plan.json");
  const std::string text((std::istreambuf_iterator<char>(json)), std::istreambuf_iterator<char>());
  for (const char* key : {"\"timings_s\"", "\"solver\"", "\"terms\"", "\"validation\"", "\"constraints\"",
                          "\"plugins\"", "\"min_clearance_m\"", "\"stop_reason\""})
    EXPECT_NE(text.find(key), std::string::npos) << key;
}

TEST(Cli, PlanThroughAWallIsInfeasibleWithExitFiveAndStillWritesThePath) {
  const ScratchDir scratch("emma_cli_wall");
  const std::string& dir = scratch.path;
  const Result r = run("plan " + kUr5e + " " + kSource + "/tests/data/good/plan_wall.yaml -o " + dir);
  EXPECT_EQ(r.exit_code, 5) << r.out << r.err;
  EXPECT_NE(r.err.find("infeasible"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("base clearance"), std::string::npos) << r.err;
  EXPECT_GT(read_lines(dir + "/path.csv").size(), 10u);
}

TEST(Cli, PlanWithoutAWorldAvoidsNothingAndSaysItDidNotValidate) {
  const ScratchDir scratch("emma_cli_noworld");
  const std::string& dir = scratch.path;
  const Result r = run("plan " + kUr5e + " " + kSource + "/tests/data/good/plan_no_world.yaml -o " + dir);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("not validated"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0 unsafe"), std::string::npos) << r.out;
  std::ifstream json(dir + "/plan.json");
  const nlohmann::json plan = nlohmann::json::parse(json);
  EXPECT_TRUE(plan["validation"].is_null());
  EXPECT_EQ(plan["algorithm1"]["marked"], 0);
}

TEST(Cli, RunStopsTheArmOnASensorFaultAndLeavesCompleteFiles) {
  const ScratchDir scratch("emma_cli_fault");
  const std::string& dir = scratch.path;
  const Result r = run("run " + kUr5e + " " + kSource + "/tests/data/good/run_sensor_fault.yaml -o " + dir);
  EXPECT_EQ(r.exit_code, 6) << r.out << r.err;
  EXPECT_NE(r.out.find("base pose measurement is NaN"), std::string::npos) << r.out;
  const std::vector<std::string> lines = read_lines(dir + "/trajectory.csv");
  ASSERT_EQ(lines.size(), 1u + 1001u);  // header, then every tick from 0 to the fault at 1.000 s
  EXPECT_EQ(lines[0].rfind("t,ee_x,ee_y,ee_z,ee_roll,ee_pitch,ee_yaw,ref_x", 0), 0u) << lines[0];
  EXPECT_EQ(lines.back().rfind("1.0000,", 0), 0u) << lines.back();
  std::ifstream json(dir + "/metrics.json");
  const nlohmann::json m = nlohmann::json::parse(json);
  EXPECT_FALSE(m["success"].get<bool>());
  EXPECT_EQ(m["run"]["status"], "diverged");
  EXPECT_NEAR(m["run"]["stop_time_s"].get<double>(), 1.0, 1e-9);
  EXPECT_TRUE(m["collisions"]["collision_free"].get<bool>());
}

// A run that replans writes each accepted replan's path, on the run's clock, in path.csv's columns; a run
// into the same folder that does not replan leaves no replans.csv behind from the earlier one.
TEST(Cli, RunWritesTheReplannedPathsAndNoStaleOnes) {
  const ScratchDir scratch("emma_cli_replans");
  const std::string& dir = scratch.path;
  const std::string scenario = kSource + "/tests/data/good/run_stall_replan.yaml";
  const Result r = run("run " + kUr5e + " " + scenario + " -o " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find(dir + "/replans.csv"), std::string::npos) << r.out;
  const nlohmann::json m = nlohmann::json::parse(std::ifstream(dir + "/metrics.json"));
  const nlohmann::json& replans = m["replans"];
  ASSERT_FALSE(replans.empty());
  const std::vector<std::string> lines = read_lines(dir + "/replans.csv");
  ASSERT_GT(lines.size(), 1u);
  EXPECT_EQ(lines[0], "replan," + kPathCsvHeader);
  std::map<int, double> first_t;  // replan -> t of its waypoint 0
  for (std::size_t i = 1; i < lines.size(); ++i) {
    int replan = 0, index = 0;
    double t = 0.0;
    ASSERT_EQ(std::sscanf(lines[i].c_str(), "%d,%d,%lf", &replan, &index, &t), 3) << lines[i];
    if (index == 0) first_t[replan] = t;
  }
  for (std::size_t k = 0; k < replans.size(); ++k) {
    const int id = static_cast<int>(k) + 1;
    if (!replans[k]["accepted"].get<bool>()) {
      EXPECT_EQ(first_t.count(id), 0u) << "replan " << id << " was not accepted";
      continue;
    }
    ASSERT_EQ(first_t.count(id), 1u) << "replan " << id;
    EXPECT_NEAR(first_t[id], replans[k]["t_s"].get<double>(), 1e-6) << "replan " << id;
  }
  const Result again = run("run " + kUr5e + " " + scenario + " --replan-drift 0 -o " + dir);
  ASSERT_TRUE(again.exit_code == 0 || again.exit_code == 6) << again.out << again.err;
  EXPECT_TRUE(nlohmann::json::parse(std::ifstream(dir + "/metrics.json"))["replans"].empty());
  EXPECT_FALSE(std::ifstream(dir + "/replans.csv").good()) << "a stale replans.csv is left";
}

TEST(Cli, RunWritesTheAblationTableWithEveryVariant) {
  const ScratchDir scratch("emma_cli_ablation");
  const std::string& dir = scratch.path;
  const Result r = run("run " + kUr5e + " " + kSource + "/scenarios/ablation_glass_holding.yaml -o " + dir);
  EXPECT_EQ(r.exit_code == 0 || r.exit_code == 6, true) << r.err;
  const std::vector<std::string> table = read_lines(dir + "/table.md");
  for (const char* variant : {"| F3B-P3 |", "| F3B-P1 |", "| FB-P3 |", "| FB-P1 |"}) {
    bool found = false;
    for (const std::string& line : table) found = found || line.rfind(variant, 0) == 0;
    EXPECT_TRUE(found) << variant;
    const std::string name = std::string(variant).substr(2, std::string(variant).size() - 4);
    std::ifstream json(dir + "/" + name + "/metrics.json");
    ASSERT_TRUE(json.good()) << name;
    const nlohmann::json m = nlohmann::json::parse(json);
    EXPECT_GT(m["ee_motion"]["p_max_m"].get<double>(), 0.0) << name;
  }
}

TEST(Cli, RunWithAnUnknownControllerSaysWhichAndWhere) {
  const ScratchDir scratch("emma_cli_badrun");
  const std::string& dir = scratch.path;
  const Result r =
      run("run " + kUr5e + " " + kSource + "/tests/data/bad/scenario_run_unknown_controller.yaml -o " + dir);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(
      r.err.find("scenario_run_unknown_controller.yaml:15:19: field 'execution.arm_controller': 'f3bb'"),
      std::string::npos)
      << r.err;
}

std::string fixed3(const nlohmann::json& v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", v.get<double>());
  return text;
}

// A markdown row of reproduction.md: the name, then each cell.
std::string fmt_row(const std::string& name, const std::vector<std::string>& cells) {
  std::string row = "| " + name + " |";
  for (const std::string& c : cells) row += " " + c + " |";
  return row;
}

// A short scenario through `emma eval`, its metrics against the
// scenario's success criteria, twice with identical tables.
TEST(Cli, EvalRunsASuiteAndItsMetricsMeetTheScenariosCriteria) {
  const ScratchDir scratch("emma_cli_eval");
  const std::string& dir = scratch.path;
  const std::string suite = kSource + "/tests/data/good/suite_short.yaml";
  const Result r = run("eval --suite " + suite + " -o " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const emma::Scenario scenario = emma::load_scenario(kSource + "/tests/data/good/short_inspection.yaml");
  for (const std::string run_dir :
       {"/runs/short_inspection/emma/trial_0", "/runs/short_inspection/emma/trial_1",
        "/runs/short_inspection__simulation_/emma"}) {
    std::ifstream json(dir + run_dir + "/metrics.json");
    ASSERT_TRUE(json.good()) << run_dir;
    const nlohmann::json m = nlohmann::json::parse(json);
    // Success is what the scenario asks: the whole run, no collision, the window held within tolerance.
    EXPECT_TRUE(m["success"].get<bool>()) << run_dir << m["failures"];
    EXPECT_EQ(m["run"]["status"], "ok");
    EXPECT_TRUE(m["collisions"]["collision_free"].get<bool>());
    EXPECT_LE(m["tracking"]["fixed_window_position_error_max_m"].get<double>(),
              scenario.execution->position_tolerance);
    EXPECT_LE(m["tracking"]["fixed_window_orientation_error_max_rad"].get<double>(),
              scenario.execution->orientation_tolerance);
  }
  EXPECT_EQ(nlohmann::json::parse(
                std::ifstream(dir + "/runs/short_inspection/emma/trial_1/metrics.json"))["scenario"]["seed"],
            8);
  const std::string tables = read_file(dir + "/tables.md");
  // Each cell and row links its first trial's 3D view, written beside its figures.
  EXPECT_NE(tables.find("| short inspection | 0.3 | [2/2](runs/short_inspection/emma/trial_0/view.html) |"),
            std::string::npos)
      << tables;
  EXPECT_NE(
      tables.find(
          "| short inspection (simulation) | [EMMa](runs/short_inspection__simulation_/emma/view.html) |"),
      std::string::npos)
      << tables;
  for (const char* view : {"/runs/short_inspection/emma/trial_0/view.html",
                           "/runs/short_inspection__simulation_/emma/view.html"})
    EXPECT_NE(read_file(dir + view).find("\"title\":\"short inspection\""), std::string::npos) << view;
  EXPECT_FALSE(std::filesystem::exists(dir + "/runs/short_inspection/emma/trial_1/view.html"));
  EXPECT_NE(tables.find("Every run succeeded."), std::string::npos) << tables;
  EXPECT_EQ(read_lines(dir + "/runs.csv").size(), 1u + 3u);
  // The figures of the first trial, and the Sec. IV-D bar chart, are PNGs.
  for (const std::string png :
       {"/sigma_la.png", "/runs/short_inspection/emma/trial_0/top.png",
        "/runs/short_inspection/emma/trial_0/3d.png", "/runs/short_inspection/emma/trial_0/motion.png"})
    EXPECT_EQ(read_file(dir + png).substr(1, 3), "PNG") << png;
  // Seeded: a second evaluation writes the same tables, byte for byte.
  const std::string again = dir + "/again";
  ASSERT_EQ(run("eval --suite " + suite + " -o " + again).exit_code, 0);
  EXPECT_EQ(read_file(again + "/tables.md"), tables);
  EXPECT_EQ(read_file(again + "/runs.csv"), read_file(dir + "/runs.csv"));
}

// The baselines are given the task, never EMMa's plan: their runs are the same bytes whatever the planner
// makes of the task (here a solver cut to one step), while EMMa's run changes with it.
TEST(Cli, EvalBaselinesFromTheTaskNeverReadThePlan) {
  const ScratchDir scratch("emma_cli_eval_task");
  const std::string& dir = scratch.path;
  const std::string suite = kSource + "/tests/data/good/suite_from_the_task.yaml";
  ASSERT_EQ(run("eval --suite " + suite + " -o " + dir + "/normal").exit_code, 0);
  const Result cut = run("eval --suite " + suite + " --set solver.max_iterations=1 -o " + dir + "/cut");
  ASSERT_EQ(cut.exit_code, 0) << cut.out << cut.err;
  const std::string runs = "/runs/short_inspection/";
  for (const std::string method : {"redyn", "gp"}) {
    const std::string trajectory = read_file(dir + "/normal" + runs + method + "/trajectory.csv");
    EXPECT_GT(trajectory.size(), 1000u) << method;
    EXPECT_EQ(read_file(dir + "/cut" + runs + method + "/trajectory.csv"), trajectory) << method;
    const nlohmann::json m =
        nlohmann::json::parse(std::ifstream(dir + "/normal" + runs + method + "/metrics.json"));
    EXPECT_EQ(m["settings"]["reference"], "task") << method;
    EXPECT_TRUE(m["replans"].empty()) << method;
  }
  EXPECT_NE(read_file(dir + "/cut" + runs + "emma/trajectory.csv"),
            read_file(dir + "/normal" + runs + "emma/trajectory.csv"));
  EXPECT_EQ(nlohmann::json::parse(
                std::ifstream(dir + "/normal" + runs + "emma/metrics.json"))["settings"]["reference"],
            "plan");
}

TEST(Cli, SetOverridesAreCheckedLikeManifestValues) {
  const ScratchDir scratch("emma_cli_set");
  const std::string scenario = kSource + "/tests/data/good/short_inspection.yaml";
  Result r = run("run " + kUr5e + " " + scenario + " --set f3b.n0 -o " + scratch.path);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("expected INSTANCE.PARAM=VALUE"), std::string::npos) << r.err;
  r = run("run " + kUr5e + " " + scenario + " --set f3x.n0=0 -o " + scratch.path);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no plugin instance 'f3x' (did you mean 'f3b'?)"), std::string::npos) << r.err;
  r = run("run " + kUr5e + " " + scenario + " --set f3b.n0_reading=sideways -o " + scratch.path);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("sideways"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(scratch.path + "/metrics.json"));
}

// reproduction.md: the paper's values from the suite's data file beside ours, the same twice; none for a
// suite without one.
TEST(Cli, EvalWritesTheReproductionTableFromThePapersValues) {
  const ScratchDir scratch("emma_cli_reproduction");
  const std::string& dir = scratch.path;
  const std::string suite = kSource + "/tests/data/good/suite_reproduction.yaml";
  ASSERT_EQ(run("eval --suite " + suite + " -o " + dir).exit_code, 0);
  const std::string md = read_file(dir + "/reproduction.md");
  const nlohmann::json m =
      nlohmann::json::parse(std::ifstream(dir + "/runs/iv_c_inspection_during_locomotion/emma/metrics.json"));
  // Table II's inspection row for EMMa (sigma_la 1.726, sigma_aa 1.500, kappa_max 44.8), ours beside it.
  EXPECT_NE(md.find(fmt_row("EMMa", {"1.726", fixed3(m["ee_motion"]["sigma_la_m_per_s2"]), "1.500",
                                     fixed3(m["ee_motion"]["sigma_aa_rad_per_s2"]), "44.8"})),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| ReDyn | 1.555 | - | 1.642 | - | 133.2 | - |"), std::string::npos) << md;
  // Every figure group is there, with the paper's numbers and a verdict; those the suite did not run say so.
  for (const char* text :
       {"## Table II, grasp during locomotion", "| ReDyn | 1.358 | - | 2.837 | - | 349.4 | - |",
        "| GP | 3.772 | - |", "| EMMa | 100% (5/5) | - | 60% (3/5) | - | 40% (2/5) | - |",
        "| FB-P1 | 0.2052 | - | 0.0424 | - |", "| F3B-P3 / FB-P3 | 0.32 / - |",
        "**Verdict: not run in this suite.**", "given only as plots"})
    EXPECT_NE(md.find(text), std::string::npos) << text << "\n" << md;
  const std::string again = dir + "/again";
  ASSERT_EQ(run("eval --suite " + suite + " -o " + again).exit_code, 0);
  EXPECT_EQ(read_file(again + "/reproduction.md"), md);
  // A suite without paper values writes none (and removes an earlier one in the same folder).
  ASSERT_EQ(run("eval --suite " + kSource + "/tests/data/good/suite_short.yaml -o " + again).exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(again + "/reproduction.md"));
}

// A suite whose scenario drives through a wall stops before any run, saying where.
TEST(Cli, EvalStopsBeforeAnyRunOnABadScenario) {
  const ScratchDir scratch("emma_cli_eval_bad");
  const std::string& dir = scratch.path;
  const Result r = run("eval --suite " + kSource + "/tests/data/suite_with_a_bad_scenario.yaml -o " + dir);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("nothing was run"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("scenario_task_path_through_wall.yaml:10:3: field 'task.base_path': waypoint 30"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::ifstream(dir + "/tables.md").good());
}
