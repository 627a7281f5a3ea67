// The closed loop at its 1 kHz control rate (plant, base MPC, F3B; emma::run_closed_loop as `emma run`
// calls it) on the Sec. V-C ablation (F3B-P3) and the Sec. IV-D payload transport, on each plant. Counter
// real_time_factor: simulated seconds per CPU second of the loop (planning excluded), the speed figure
// docs/mujoco.md reports; CPU time, so other load on the machine does not count against it.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>

#include "emma/kernel/execution.hpp"
#include "emma/kernel/planner.hpp"
#include "emma/kernel/scenario.hpp"

namespace {

struct Case {
  emma::Scenario scenario;
  std::unique_ptr<emma::Robot> robot;
  emma::ExecutionSettings settings;
  emma::Path reference;
  std::string arm;
};

// The scenario on `plant`, its reference planned (or its swing built) once.
const Case& prepare(const std::string& file, const std::string& plant) {
  static std::map<std::string, std::unique_ptr<Case>> cases;
  std::unique_ptr<Case>& c = cases[file + "|" + plant];
  if (c) return *c;
  c = std::make_unique<Case>();
  c->scenario = emma::load_scenario(std::string(EMMA_SOURCE_DIR) + "/scenarios/" + file);
  auto execution = std::make_shared<emma::ExecutionSettings>(
      c->scenario.execution ? *c->scenario.execution : emma::ExecutionSettings{});
  execution->plant = plant;
  c->scenario.execution = execution;
  c->robot = emma::load_robot(c->scenario);
  c->settings = *execution;
  c->arm =
      c->settings.variants.empty() ? c->settings.arm_controller : c->settings.variants.front().arm_controller;
  c->reference = c->settings.swing ? emma::swing_reference_path(*c->robot, c->settings.swing_reference)
                                   : emma::Planner(*c->robot).plan(*c->scenario.task).path;
  return *c;
}

void run_loop(benchmark::State& state, const char* scenario, const char* plant) {
  const Case& c = prepare(scenario, plant);
  double simulated = 0.0;
  for (auto _ : state) {
    const emma::RunResult run =
        emma::run_closed_loop(*c.robot, c.reference, c.settings, c.arm, c.scenario.seed);
    simulated += run.samples.back().t;
    benchmark::DoNotOptimize(run.samples.data());
  }
  state.counters["real_time_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

void BM_ClosedLoopAblationTrackedPlant(benchmark::State& s) {
  run_loop(s, "ablation_glass_holding.yaml", "plant");
}
void BM_ClosedLoopPayloadTrackedPlant(benchmark::State& s) {
  run_loop(s, "payload_transport.yaml", "plant");
}
BENCHMARK(BM_ClosedLoopAblationTrackedPlant)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClosedLoopPayloadTrackedPlant)->Unit(benchmark::kMillisecond);
#if EMMA_WITH_MUJOCO
void BM_ClosedLoopAblationMujocoPlant(benchmark::State& s) {
  run_loop(s, "ablation_glass_holding.yaml", "mujoco");
}
void BM_ClosedLoopPayloadMujocoPlant(benchmark::State& s) {
  run_loop(s, "payload_transport.yaml", "mujoco");
}
BENCHMARK(BM_ClosedLoopAblationMujocoPlant)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClosedLoopPayloadMujocoPlant)->Unit(benchmark::kMillisecond);
#endif

}  // namespace
