// IK per call, through the plugin interface as a planner calls it: ur_ik (all branches, checks included),
// dls_ik from a nearby seed, and KDL's LMA and NR_JL solvers on the same chain for the ratio; and the
// collision envelope's sampling per configuration.
#include <benchmark/benchmark.h>

#include <random>

#include "emma/collision_envelope.hpp"
#include "emma/ik_solver.hpp"
#include "emma/kernel/robot.hpp"

#ifdef EMMA_WITH_KDL
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#endif

namespace {

struct Case {
  emma::JointVector q;     // the configuration the target comes from
  emma::JointVector seed;  // within 0.1 rad of q
  Eigen::Isometry3d target;
};

const emma::Robot& robot() {
  static const std::unique_ptr<emma::Robot> r =
      emma::Robot::load(EMMA_SOURCE_DIR "/robots/raigor_ur5e/manifest.yaml");
  return *r;
}

const std::vector<Case>& cases() {
  static const std::vector<Case> c = [] {
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> u(-M_PI, M_PI), near(-0.1, 0.1);
    std::vector<Case> out(256);
    for (Case& k : out) {
      k.q.resize(6);
      k.seed.resize(6);
      for (int i = 0; i < 6; ++i) {
        k.q[i] = u(rng);
        k.seed[i] = k.q[i] + near(rng);
      }
      k.target = robot().model().fk(k.q);
    }
    return out;
  }();
  return c;
}

// One IK instance of the manifest, solving the case ring; `seeded` passes each case's nearby seed (ur_ik then
// also sorts by it and shifts to the nearest 2 pi representative; dls_ik needs it).
void solve_cases(benchmark::State& state, const char* instance, bool seeded) {
  const auto* ik = robot().find<emma::IkSolver>(instance);
  auto ws = ik->make_workspace();
  emma::IkSolutions out;
  std::size_t k = 0;
  int solutions = 0, ok = 0, calls = 0;
  for (auto _ : state) {
    const Case& c = cases()[k++ & 255];
    emma::IkRequest request;
    request.target = c.target;
    request.seed = seeded ? &c.seed : nullptr;
    ok += ik->solve(request, out, *ws) == emma::Status::kOk ? 1 : 0;
    solutions += out.count;
    ++calls;
    benchmark::DoNotOptimize(out.items[0].q.data());
  }
  state.counters["solutions_per_call"] = static_cast<double>(solutions) / calls;
  state.counters["success_rate"] = static_cast<double>(ok) / calls;
}

void BM_UrIkAllSolutions(benchmark::State& state) {
  solve_cases(state, "ik", false);
}
BENCHMARK(BM_UrIkAllSolutions);
void BM_UrIkSeeded(benchmark::State& state) {
  solve_cases(state, "ik", true);
}
BENCHMARK(BM_UrIkSeeded);
void BM_DlsIkNearSeed(benchmark::State& state) {
  solve_cases(state, "iterative_ik", true);
}
BENCHMARK(BM_DlsIkNearSeed);

void BM_TubeEnvelopeSample(benchmark::State& state) {
  const auto* envelope = robot().find<emma::CollisionEnvelope>("envelope");
  auto ws = envelope->make_workspace();
  std::vector<emma::EnvelopePoint> points(envelope->point_capacity());
  emma::EnvelopeSample sample{points.data(), 0, {}, {}};
  const Eigen::Isometry3d base = emma::to_isometry(emma::Pose2{1.0, 2.0, 0.3});
  std::size_t k = 0;
  for (auto _ : state) {
    envelope->sample(base, cases()[k++ & 255].q, sample, *ws);
    benchmark::DoNotOptimize(points.data());
  }
  state.counters["points"] = sample.count;
}
BENCHMARK(BM_TubeEnvelopeSample);

#ifdef EMMA_WITH_KDL
KDL::Chain kdl_chain() {
  const emma::RobotModel& m = robot().model();
  KDL::Chain chain;
  const auto& joints = m.chain_joints();
  const Eigen::Isometry3d tip = m.tree_joints()[m.links()[m.ee_link()].parent_joint].origin;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const Eigen::Isometry3d& f = j + 1 < joints.size() ? joints[j + 1].origin : tip;
    const Eigen::Matrix3d& r = f.linear();
    chain.addSegment(KDL::Segment(
        KDL::Joint(KDL::Joint::RotZ),
        KDL::Frame(
            KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)),
            KDL::Vector(f.translation().x(), f.translation().y(), f.translation().z()))));
  }
  return chain;
}

KDL::Frame to_kdl(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d& r = t.linear();
  return KDL::Frame(
      KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)),
      KDL::Vector(t.translation().x(), t.translation().y(), t.translation().z()));
}

template <class Solver>
void run_kdl(benchmark::State& state, Solver& solver) {
  KDL::JntArray seed(6), result(6);
  std::size_t k = 0;
  int ok = 0, calls = 0;
  for (auto _ : state) {
    const Case& c = cases()[k++ & 255];
    for (int i = 0; i < 6; ++i) seed(i) = c.seed[i];
    ok += solver.CartToJnt(seed, to_kdl(c.target), result) >= 0 ? 1 : 0;
    ++calls;
    benchmark::DoNotOptimize(result.data.data());
  }
  state.counters["success_rate"] = static_cast<double>(ok) / calls;
}

void BM_KdlLma(benchmark::State& state) {
  const KDL::Chain chain = kdl_chain();
  KDL::ChainIkSolverPos_LMA solver(chain, 1e-9, 500, 1e-15);
  run_kdl(state, solver);
}
BENCHMARK(BM_KdlLma);

void BM_KdlNrJl(benchmark::State& state) {
  const KDL::Chain chain = kdl_chain();
  KDL::JntArray lower(6), upper(6);
  for (int i = 0; i < 6; ++i) {
    lower(i) = -2 * M_PI;
    upper(i) = 2 * M_PI;
  }
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainIkSolverVel_pinv vel(chain);
  KDL::ChainIkSolverPos_NR_JL solver(chain, lower, upper, fk, vel, 100, 1e-9);
  run_kdl(state, solver);
}
BENCHMARK(BM_KdlNrJl);
#endif

}  // namespace

BENCHMARK_MAIN();
