// base_mpc: the time of a tick that solves (issue target: <= 0.5 ms at horizon 20), in closed loop with a
// simulated chassis (unicycle behind the hull's first-order velocity lags, 1 kHz) so that warm starts and
// active sets are those of a real run. Only the solving tick is timed (manual time); the counters give the
// controller's own solve_seconds: median, 99th percentile and maximum in microseconds.
//   steady: tracking a circle of radius 5.5 m at 0.3 m/s (the active set is empty or settled)
//   recovering: restarted 0.5 m and 0.4 rad off the circle every 3 s (commands saturate, the active set
//   moves)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "emma/controller.hpp"
#include "emma/kernel/parameters.hpp"
#include "emma/kernel/plugin_loader.hpp"

namespace {

// The plugin made as the kernel makes it, without a robot (base_mpc needs none).
class Context final : public emma::PluginContext {
 public:
  explicit Context(emma::ParameterSet p) : params_(std::move(p)) {}
  const std::string& instance_name() const noexcept override { return name_; }
  const emma::ParameterSet& parameters() const noexcept override { return params_; }
  const emma::RobotModel* robot() const noexcept override { return nullptr; }
  const emma::World* world() const noexcept override { return nullptr; }
  emma::Plugin* find_instance(emma::PluginKind, std::string_view) const noexcept override { return nullptr; }
  std::string resolve_path(std::string_view p) const override { return std::string(p); }

 private:
  std::string name_ = "base_mpc";
  emma::ParameterSet params_;
};

constexpr double kRadius = 5.5, kSpeed = 0.3, kTick = 1e-3, kTauV = 0.25, kTauOmega = 0.3;

emma::Pose2 circle(double t) {
  const double phi = kSpeed * t / kRadius;
  return {kRadius * std::sin(phi), kRadius - kRadius * std::cos(phi), phi};
}

struct Chassis {
  emma::Pose2 pose;
  double v = 0.0, omega = 0.0;
  void step(double vc, double wc) {
    v += (vc - v) * (1.0 - std::exp(-kTick / kTauV));
    omega += (wc - omega) * (1.0 - std::exp(-kTick / kTauOmega));
    const double heading = pose.yaw + 0.5 * kTick * omega;
    pose.x += kTick * v * std::cos(heading);
    pose.y += kTick * v * std::sin(heading);
    pose.yaw += kTick * omega;
  }
  emma::ControllerInput measure(double t) const {
    emma::ControllerInput in;
    in.t = t;
    in.world_T_chassis = emma::to_isometry(pose);
    in.chassis_twist << v * std::cos(pose.yaw), v * std::sin(pose.yaw), 0.0, 0.0, 0.0, omega;
    return in;
  }
};

void solve_ticks(benchmark::State& state, bool recovering) {
  emma::PluginLoader loader;
  const auto library = loader.load("base_mpc");
  const std::vector<emma::RawParameter> raw = {
      {"horizon", std::to_string(state.range(0)), "params.horizon", {"bench", 1, 1}}};
  Context context(emma::validate_parameters(*library->find("base_mpc"), raw, {"bench", 1, 1}, "params"));
  const auto instance = loader.create(library, "base_mpc", emma::PluginKind::kController, context);
  const auto& mpc = static_cast<const emma::Controller&>(instance->get());
  auto ws = mpc.make_workspace();

  constexpr double kDuration = 3.0;  // s of reference per run; the run restarts at its end
  emma::Path path;
  for (int i = 0; i * 0.1 <= kDuration + 5.0; ++i) {
    emma::Waypoint w;
    w.t = i * 0.1;
    w.base = circle(w.t);
    path.push_back(w);
  }
  Chassis chassis;
  double t = 0.0;
  auto restart = [&] {
    mpc.reset(emma::view(path), *ws);
    chassis = Chassis{};
    chassis.pose = circle(0.0);
    if (recovering) {
      chassis.pose.y += 0.5;
      chassis.pose.yaw -= 0.4;
    } else {
      chassis.v = kSpeed;
      chassis.omega = kSpeed / kRadius;
    }
    t = 0.0;
  };
  restart();
  emma::ControllerOutput out;
  std::vector<double> solve_us;
  solve_us.reserve(1 << 20);
  int not_converged = 0;
  for (auto _ : state) {
    // The ticks in between solves hold the command; only the solving tick is timed.
    for (;;) {
      const auto start = std::chrono::steady_clock::now();
      const emma::Status status = mpc.tick(chassis.measure(t), out, *ws);
      const auto stop = std::chrono::steady_clock::now();
      chassis.step(out.v, out.omega);
      t += kTick;
      if (out.solve_seconds > 0.0) {
        state.SetIterationTime(std::chrono::duration<double>(stop - start).count());
        solve_us.push_back(1e6 * out.solve_seconds);
        if (status == emma::Status::kNotConverged) ++not_converged;
        break;
      }
    }
    if (t >= kDuration) restart();
  }
  std::sort(solve_us.begin(), solve_us.end());
  const auto at = [&](double q) { return solve_us[static_cast<std::size_t>(q * (solve_us.size() - 1))]; };
  state.counters["median_us"] = at(0.5);
  state.counters["p99_us"] = at(0.99);
  state.counters["max_us"] = solve_us.back();
  state.counters["not_converged"] = not_converged;
}

void BM_BaseMpcSolveSteady(benchmark::State& state) {
  solve_ticks(state, false);
}
BENCHMARK(BM_BaseMpcSolveSteady)->Arg(20)->Arg(10)->Arg(40)->UseManualTime()->Unit(benchmark::kMicrosecond);

void BM_BaseMpcSolveRecovering(benchmark::State& state) {
  solve_ticks(state, true);
}
BENCHMARK(BM_BaseMpcSolveRecovering)->Arg(20)->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
