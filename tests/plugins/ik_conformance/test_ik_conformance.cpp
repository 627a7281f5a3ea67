// IkSolver conformance: what any IK plugin must do, checked against the robot's URDF model. Each YAML in
// cases/ names a manifest, an instance and the tolerances; every test below runs for every case.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <random>

#include "emma/ik_solver.hpp"
#include "emma/kernel/robot.hpp"

namespace emma {
namespace {

namespace fs = std::filesystem;

struct CaseSpec {
  std::string name;
  std::string manifest;
  std::string instance;
  bool analytic = false;
  int cases = 0;
  std::uint64_t seed = 0;
  double seed_perturbation = 0.0;
  double position_tolerance = 0.0;
  double orientation_tolerance = 0.0;
  double min_success_rate = 1.0;
};

std::vector<CaseSpec> specs() {
  std::vector<CaseSpec> out;
  for (const auto& e : fs::directory_iterator(EMMA_CASES_DIR)) {
    if (e.path().extension() != ".yaml") continue;
    const YAML::Node y = YAML::LoadFile(e.path().string());
    CaseSpec s;
    s.name = e.path().stem().string();
    s.manifest = std::string(EMMA_SOURCE_DIR) + "/" + y["manifest"].as<std::string>();
    s.instance = y["instance"].as<std::string>();
    s.analytic = y["analytic"].as<bool>();
    s.cases = y["cases"].as<int>();
    s.seed = y["seed"].as<std::uint64_t>();
    s.seed_perturbation = y["seed_perturbation"].as<double>();
    s.position_tolerance = y["position_tolerance"].as<double>();
    s.orientation_tolerance = y["orientation_tolerance"].as<double>();
    s.min_success_rate = y["min_success_rate"].as<double>();
    out.push_back(s);
  }
  std::sort(out.begin(), out.end(), [](const CaseSpec& a, const CaseSpec& b) { return a.name < b.name; });
  return out;
}

class IkConformance : public ::testing::TestWithParam<CaseSpec> {
 protected:
  void SetUp() override {
    robot_ = Robot::load(GetParam().manifest);
    ik_ = robot_->find<IkSolver>(GetParam().instance);
    ASSERT_NE(ik_, nullptr) << "no IkSolver instance '" << GetParam().instance << "' in "
                            << GetParam().manifest;
    workspace_ = ik_->make_workspace();
  }
  void TearDown() override { workspace_.reset(); }  // before the instance and its library

  JointVector random_q(std::mt19937_64& rng) const {
    const RobotModel& m = robot_->model();
    JointVector q(m.dof());
    for (int i = 0; i < m.dof(); ++i) {
      const double lo = std::max(m.lower_limits()[i], -M_PI), hi = std::min(m.upper_limits()[i], M_PI);
      q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    return q;
  }

  bool within_tolerance(const JointVector& q, const Eigen::Isometry3d& target) const {
    const Eigen::Isometry3d fk = robot_->model().fk(q);
    return (fk.translation() - target.translation()).norm() <= GetParam().position_tolerance &&
           Eigen::AngleAxisd(fk.linear().transpose() * target.linear()).angle() <=
               GetParam().orientation_tolerance;
  }

  std::unique_ptr<Robot> robot_;
  const IkSolver* ik_ = nullptr;
  std::unique_ptr<Workspace> workspace_;
};

TEST_P(IkConformance, DofMatchesTheRobot) {
  EXPECT_EQ(ik_->dof(), robot_->model().dof());
}

TEST_P(IkConformance, FkRoundTripOnSeededRandomConfigurations) {
  const CaseSpec& spec = GetParam();
  const RobotModel& m = robot_->model();
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> perturbation(-spec.seed_perturbation, spec.seed_perturbation);
  int successes = 0;
  IkSolutions out;
  for (int k = 0; k < spec.cases; ++k) {
    const JointVector q = random_q(rng);
    JointVector seed = q;
    for (int i = 0; i < m.dof(); ++i) seed[i] += perturbation(rng);
    IkRequest request;
    request.target = m.fk(q);
    request.seed = spec.analytic ? nullptr : &seed;
    const Status status = ik_->solve(request, out, *workspace_);
    if (status != Status::kOk && status != Status::kSingular) {
      EXPECT_EQ(out.count, 0) << "a failed solve must not return solutions";
      continue;
    }
    ASSERT_GE(out.count, 1) << "status ok without a solution";
    bool original = false;
    for (int s = 0; s < out.count; ++s) {
      const JointVector& qs = out.items[s].q;
      ASSERT_EQ(qs.size(), m.dof());
      ASSERT_TRUE(qs.allFinite());
      EXPECT_TRUE(within_tolerance(qs, request.target)) << "case " << k << " solution " << s;
      EXPECT_EQ(m.first_limit_violation(qs), -1)
          << "case " << k << " solution " << s << " outside the limits";
      double worst = 0.0;
      for (int i = 0; i < m.dof(); ++i) worst = std::max(worst, std::abs(wrap_angle(qs[i] - q[i])));
      original = original || worst < 1e-6;
    }
    successes += (spec.analytic ? original : true) ? 1 : 0;
  }
  const double rate = static_cast<double>(successes) / spec.cases;
  std::printf("[ %s ] success %d of %d (%.4f%%)\n", spec.name.c_str(), successes, spec.cases, 100.0 * rate);
  EXPECT_GE(rate, spec.min_success_rate);
}

TEST_P(IkConformance, InvalidInputIsAStatusNotACrash) {
  IkSolutions out;
  IkRequest request;
  request.target = Eigen::Isometry3d::Identity();
  request.target.translation().y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ik_->solve(request, out, *workspace_), Status::kInvalidInput);
  EXPECT_EQ(out.count, 0);
  JointVector wrong_size = JointVector::Zero(robot_->model().dof() - 1);
  request.target = robot_->model().fk(JointVector::Zero(robot_->model().dof()));
  request.seed = &wrong_size;
  EXPECT_EQ(ik_->solve(request, out, *workspace_), Status::kInvalidInput);
  EXPECT_EQ(out.count, 0);
}

TEST_P(IkConformance, UnreachableTargetIsReportedWithoutSolutions) {
  IkSolutions out;
  IkRequest request;
  request.target = make_pose({6.0, -4.0, 3.0}, {0.3, 0.2, 0.1});
  const JointVector seed = JointVector::Zero(robot_->model().dof());
  request.seed = &seed;
  const Status status = ik_->solve(request, out, *workspace_);
  EXPECT_NE(status, Status::kOk);
  EXPECT_EQ(out.count, 0);
}

TEST_P(IkConformance, SameRequestSameAnswer) {
  std::mt19937_64 rng(GetParam().seed + 7);
  const JointVector q = random_q(rng);
  JointVector seed = q;
  seed.array() += 0.05;
  IkRequest request;
  request.target = robot_->model().fk(q);
  request.seed = &seed;
  IkSolutions a, b;
  auto other_workspace = ik_->make_workspace();
  const Status sa = ik_->solve(request, a, *workspace_);
  const Status sb = ik_->solve(request, b, *other_workspace);
  ASSERT_EQ(sa, sb);
  ASSERT_EQ(a.count, b.count);
  for (int s = 0; s < a.count; ++s) EXPECT_EQ(a.items[s].q, b.items[s].q);
}

INSTANTIATE_TEST_SUITE_P(Plugins, IkConformance, ::testing::ValuesIn(specs()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace emma
