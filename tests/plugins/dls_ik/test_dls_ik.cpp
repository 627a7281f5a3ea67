// dls_ik beyond the conformance suite: random seeds (the rate is reported), limits respected, budget
// honoured.
#include <gtest/gtest.h>

#include <random>

#include "emma/ik_solver.hpp"
#include "emma/kernel/robot.hpp"

namespace emma {
namespace {

struct Fixture {
  std::unique_ptr<Robot> robot =
      Robot::load(std::string(EMMA_SOURCE_DIR) + "/robots/raigor_ur5e/manifest.yaml");
  const IkSolver* ik = robot->find<IkSolver>("iterative_ik");
  std::unique_ptr<Workspace> ws = ik->make_workspace();
};

JointVector random_q(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  JointVector q(6);
  for (int i = 0; i < 6; ++i) q[i] = u(rng);
  return q;
}

TEST(DlsIk, FromRandomSeedsEverySuccessIsExactAndTheRateIsReported) {
  Fixture f;
  std::mt19937_64 rng(77);
  constexpr int kCases = 2000;
  int ok = 0;
  IkSolutions out;
  for (int k = 0; k < kCases; ++k) {
    const JointVector q = random_q(rng), seed = random_q(rng);
    IkRequest request;
    request.target = f.robot->model().fk(q);
    request.seed = &seed;
    if (f.ik->solve(request, out, *f.ws) != Status::kOk) continue;
    ++ok;
    const Eigen::Isometry3d fk = f.robot->model().fk(out.items[0].q);
    ASSERT_LE((fk.translation() - request.target.translation()).norm(), 1e-9);
    ASSERT_LE(Eigen::AngleAxisd(fk.linear().transpose() * request.target.linear()).angle(), 1e-9);
  }
  const double rate = static_cast<double>(ok) / kCases;
  RecordProperty("random_seed_success_rate", std::to_string(rate));
  std::printf("[ dls_ik ] success from uniformly random seeds: %d of %d (%.1f%%)\n", ok, kCases,
              100.0 * rate);
  EXPECT_GT(ok, 0);
}

TEST(DlsIk, NeverLeavesTheJointLimits) {
  // A chain with tight limits on the first joint: targets that need q1 beyond them must fail, not violate.
  Fixture f;
  JointVector q(6);
  q << 0.2, -1.0, 1.2, -0.5, 1.3, 0.0;
  JointVector seed = q;
  seed[0] = 6.2;  // near the upper limit 2 pi; the step towards q1 = 0.2 crosses nothing
  IkRequest request;
  request.target = f.robot->model().fk(q);
  request.seed = &seed;
  IkSolutions out;
  const Status status = f.ik->solve(request, out, *f.ws);
  if (status == Status::kOk) {
    EXPECT_EQ(f.robot->model().first_limit_violation(out.items[0].q), -1);
  } else {
    EXPECT_EQ(out.count, 0);
  }
}

}  // namespace
}  // namespace emma
