// The `emma` command line end to end: outputs checked against the kernel, errors against their messages.
// Here help, usage, info, fk, ik and world; plan, run and eval: test_cli_pipeline.cpp.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "cli_helpers.hpp"

#include "emma/distance_field.hpp"
#include "emma/kernel/robot.hpp"
#include "emma/kernel/scenario.hpp"

namespace {

using cli_test::read_file;
using cli_test::read_lines;
using cli_test::Result;
using cli_test::run;
using cli_test::ScratchDir;

const std::string& kSource = cli_test::kSource;
const std::string kUr5e = kSource + "/robots/raigor_ur5e/manifest.yaml";
const std::string kUr10e = kSource + "/robots/raigor_ur10e/manifest.yaml";

TEST(Cli, HelpOnEverySubcommand) {
  for (const char* args :
       {"--help", "info --help", "fk --help", "ik --help", "world --help", "plan --help"}) {
    const Result r = run(args);
    EXPECT_EQ(r.exit_code, 0) << args;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << args << ": " << r.out;
  }
}

TEST(Cli, UsageErrorsExitWithTwo) {
  EXPECT_EQ(run("").exit_code, 2);
  EXPECT_EQ(run("frobnicate").exit_code, 2);
  EXPECT_EQ(run("fk " + kUr5e).exit_code, 2);  // --q is required
}

TEST(Cli, InfoPrintsTheChainAndTheMountForBothRobots) {
  for (const std::string& manifest : {kUr5e, kUr10e}) {
    const Result r = run("info " + manifest);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const char* expected : {"shoulder_pan_joint", "wrist_3_joint", "chassis_T_arm_base",
                                 "arm_base_link -> tool0", "plugin search path"}) {
      EXPECT_NE(r.out.find(expected), std::string::npos) << expected << "\n" << r.out;
    }
  }
}

TEST(Cli, InfoJsonDescribesTheSwappedArm) {
  const Result r = run("info --json " + kUr10e);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["robot"], "raigor_ur10e");
  EXPECT_EQ(j["dof"], 6);
  EXPECT_EQ(j["chain"].size(), 6u);
  EXPECT_NEAR(j["chain"][0]["velocity_limit"].get<double>(), 2.0944, 1e-4);  // UR10e base joints: 120 deg/s
  EXPECT_EQ(j["plugins"].size(),
            emma::load_manifest(kUr10e).plugins.size());          // every entry, disabled ones too
  EXPECT_EQ(j["plugins"][0]["parameters"][0]["value"], "ur10e");  // the UR10e DH preset
}

TEST(Cli, FkJsonEqualsTheKernelModel) {
  const auto robot = emma::Robot::load(kUr5e);
  emma::JointVector q(6);
  q << 0.3, -1.2, 1.4, -0.5, 1.1, 0.2;
  const emma::Pose2 base{1.0, -2.0, 0.7};
  const Eigen::Isometry3d expected = robot->model().ee_pose_world(emma::to_isometry(base), q);
  const Result r = run("fk " + kUr5e + " --q 0.3 -1.2 1.4 -0.5 1.1 0.2 --base 1 -2 0.7");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(j["position"][k].get<double>(), expected.translation()[k], 1e-12);
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      EXPECT_NEAR(j["matrix"][row][col].get<double>(), expected.linear()(row, col), 1e-12);
    }
  }
  const Eigen::Vector3d rpy = emma::rotation_to_rpy(expected.linear());
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(j["rpy"][k].get<double>(), rpy[k], 1e-12);
  EXPECT_EQ(j["link"], "tool0");
}

TEST(Cli, FkOfAnotherLinkAndErrors) {
  const Result sensor = run("fk " + kUr5e + " --q 0 0 0 0 0 0 --link sensor_marker");
  ASSERT_EQ(sensor.exit_code, 0) << sensor.err;
  const auto j = nlohmann::json::parse(sensor.out);
  EXPECT_NEAR(j["position"][0].get<double>(), -0.42, 1e-12);  // rear sensor frame, marker plate on top
  EXPECT_NEAR(j["position"][2].get<double>(), 0.79, 1e-12);

  const Result few = run("fk " + kUr5e + " --q 0 0 0");
  EXPECT_EQ(few.exit_code, 1);
  EXPECT_NE(few.err.find("needs 6 joint values"), std::string::npos) << few.err;
  EXPECT_TRUE(few.out.empty());

  const Result limit = run("fk " + kUr5e + " --q 0 0 0 0 0 7");
  EXPECT_EQ(limit.exit_code, 1);
  EXPECT_NE(limit.err.find("wrist_3_joint"), std::string::npos) << limit.err;

  const Result link = run("fk " + kUr5e + " --q 0 0 0 0 0 0 --link nope");
  EXPECT_EQ(link.exit_code, 1);
  EXPECT_NE(link.err.find("'nope' is not a link"), std::string::npos) << link.err;

  const Result bad = run("info " + kSource + "/tests/data/bad/manifest_unknown_key.yaml");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("manifest_unknown_key.yaml:5:3: field 'robot.chasis_link'"), std::string::npos)
      << bad.err;
}

TEST(Cli, IkSolutionsReachTheWorldPose) {
  const auto robot = emma::Robot::load(kUr5e);
  const Result r = run("ik " + kUr5e + " --pose 1.3 0.4 0.9 0.3 1.2 -0.4 --base 0.5 0.2 0.3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "ok");
  ASSERT_GE(j["solutions"].size(), 1u);
  const Eigen::Isometry3d target = emma::make_pose({1.3, 0.4, 0.9}, {0.3, 1.2, -0.4});
  const Eigen::Isometry3d base = emma::to_isometry(emma::Pose2{0.5, 0.2, 0.3});
  for (const auto& s : j["solutions"]) {
    emma::JointVector q(6);
    for (int i = 0; i < 6; ++i) q[i] = s["q"][i].get<double>();
    const Eigen::Isometry3d fk = robot->model().ee_pose_world(base, q);
    EXPECT_LE((fk.translation() - target.translation()).norm(), 1e-9);
    EXPECT_LE(Eigen::AngleAxisd(fk.linear().transpose() * target.linear()).angle(), 1e-9);
    EXPECT_TRUE(s["elbow"] == "up" || s["elbow"] == "down");
  }
}

TEST(Cli, IkOutOfReachSaysSoWithExitCodeFour) {
  const Result r = run("ik " + kUr5e + " --pose 3 0 0.7 0 0 0");
  EXPECT_EQ(r.exit_code, 4);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "unreachable");
  EXPECT_TRUE(j["solutions"].empty());
}

TEST(Cli, IkBatchWritesOneRowPerSolution) {
  const std::string dir = ::testing::TempDir();
  const std::string in = dir + "emma_poses.csv", out = dir + "emma_solutions.csv";
  {
    std::ofstream f(in);
    f << "x,y,z,roll,pitch,yaw,base_x,base_y,base_yaw\n";
    f << "0.9,0.1,0.9,3.0,0.1,0.2,0,0,0\n";
    f << "5.0,0,0.5,0,0,0,0,0,0\n";  // out of reach
    f << "1.3,0.4,0.9,0.3,1.2,-0.4,0.5,0.2,0.3\n";
  }
  std::remove(out.c_str());
  const Result r = run("ik " + kUr5e + " --poses " + in + " -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream f(out);
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line.rfind("row,status,solution,shoulder,elbow,wrist,q1,", 0), 0u) << line;
  std::map<int, int> rows;
  std::string unreachable_status;
  while (std::getline(f, line)) {
    const int row = std::stoi(line.substr(0, line.find(',')));
    ++rows[row];
    if (row == 1) unreachable_status = line.substr(2, line.find(',', 2) - 2);
  }
  EXPECT_GE(rows[0], 1);
  EXPECT_EQ(rows[1], 1);
  EXPECT_EQ(unreachable_status, "unreachable");
  EXPECT_GE(rows[2], 1);
  EXPECT_FALSE(std::ifstream(out + ".partial").good());
}

TEST(Cli, IkBatchWithABadCellNamesLineAndColumnAndWritesNothing) {
  const std::string dir = ::testing::TempDir();
  const std::string in = dir + "emma_bad_poses.csv", out = dir + "emma_bad_solutions.csv";
  {
    std::ofstream f(in);
    f << "x,y,z,roll,pitch,yaw\n0.9,0.1,0.9,3.0,0.1,0.2\n0.9,0.1,zero,3.0,0.1,0.2\n";
  }
  std::remove(out.c_str());
  const Result r = run("ik " + kUr5e + " --poses " + in + " -o " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("emma_bad_poses.csv:3:3: field 'z': not a finite number: 'zero'"), std::string::npos)
      << r.err;
  EXPECT_FALSE(std::ifstream(out).good());
}

TEST(Cli, WorldWritesAnOctomapAndSlicesThatMatchTheField) {
  const std::string dir = ::testing::TempDir();
  const std::string scenario = kSource + "/tests/data/worlds/primitives.yaml";
  const std::string bt = dir + "emma_cli_map.bt", png = dir + "emma_cli_slice.png",
                    csv = dir + "emma_cli_slice.csv";
  for (const std::string& f : {bt, png, csv}) std::remove(f.c_str());
  const Result r = run("world " + scenario + " --save " + bt + " --slice z=0.8 -o " + png);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("80 x 80 x 40"), std::string::npos) << r.out;
  std::ifstream image(png, std::ios::binary);
  char signature[8] = {};
  image.read(signature, 8);
  EXPECT_EQ(std::string(signature + 1, 3), "PNG");
  char header[16] = {};
  image.read(header, 16);                                  // IHDR length, type, width, height
  EXPECT_EQ(static_cast<unsigned char>(header[11]), 80u);  // width 80 (low byte)
  EXPECT_TRUE(std::ifstream(bt).good());

  const Result c = run("world " + scenario + " --slice z=0.8 -o " + csv);
  ASSERT_EQ(c.exit_code, 0) << c.err;
  emma::Scenario s = emma::load_scenario(scenario);
  const auto robot = emma::load_robot(s);
  const auto* field = robot->find<emma::DistanceField>("field");
  std::ifstream rows(csv);
  std::string line;
  std::getline(rows, line);
  EXPECT_EQ(line, "x,y,distance_m");
  int n = 0;
  while (std::getline(rows, line)) {
    double x = 0, y = 0, d = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf", &x, &y, &d), 3) << line;
    EXPECT_NEAR(d, field->distance({x, y, 0.8}), 1e-4);
    ++n;
  }
  EXPECT_EQ(n, 80 * 80);

  const Result outside = run("world " + scenario + " --slice z=5 -o " + csv);
  EXPECT_EQ(outside.exit_code, 1);
  EXPECT_NE(outside.err.find("outside the world's bounds"), std::string::npos) << outside.err;
}

}  // namespace
