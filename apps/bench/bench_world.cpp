// The map: 20 x 20 x 3 m at 5 cm (9.6 M cells) with 40 seeded boxes on flat ground. Times the signed
// field build through the esdf plugin, DynamicEDT3D's full update on the same occupancy, and queries.
#include <benchmark/benchmark.h>
#include <dynamicEDT3D/dynamicEDTOctomap.h>
#include <octomap/OcTree.h>

#include <random>

#include "emma/distance_field.hpp"
#include "emma/kernel/collision_validator.hpp"
#include "emma/kernel/robot.hpp"
#include "emma/kernel/world.hpp"

namespace {

std::shared_ptr<emma::World> benchmark_world() {
  auto w = std::make_shared<emma::World>();
  w->resolution = 0.05;
  w->bounds.min = Eigen::Vector3d(-10, -10, 0);
  w->bounds.max = Eigen::Vector3d(10, 10, 3);
  std::mt19937_64 rng(40);
  std::uniform_real_distribution<double> xy(-9, 9), size(0.3, 2.0), yaw(-M_PI, M_PI);
  for (int k = 0; k < 40; ++k) {
    emma::WorldShape box;
    box.type = emma::WorldShape::Type::kBox;
    box.size = Eigen::Vector3d(size(rng), size(rng), size(rng));
    box.pose = emma::make_pose({xy(rng), xy(rng), box.size.z() / 2}, {0, 0, yaw(rng)});
    w->shapes.push_back(box);
  }
  emma::WorldShape ground;  // a floor slab across the map
  ground.type = emma::WorldShape::Type::kPlane;
  ground.size = Eigen::Vector3d(20, 20, 0.1);
  ground.pose = emma::make_pose({0, 0, 0.1}, {0, 0, 0});
  w->shapes.push_back(ground);
  return w;
}

const emma::World& world() {
  static const std::shared_ptr<emma::World> w = benchmark_world();
  return *w;
}

std::unique_ptr<emma::Robot> robot_with_field(const std::string& band) {
  emma::RobotLoadOptions o;
  o.world = &world();
  o.overrides.push_back({"field", emma::RawParameter{"exact_band", band, "exact_band", {}}});
  return emma::Robot::load(EMMA_SOURCE_DIR "/robots/raigor_ur5e/manifest.yaml", o);
}

void BM_EsdfBuild(benchmark::State& state) {
  const std::string band = state.range(0) == 0 ? "0" : "0.5";
  for (auto _ : state) {
    auto robot = robot_with_field(band);  // URDF + plugins: ~2 ms of this
    benchmark::DoNotOptimize(robot.get());
  }
  state.SetLabel("exact_band " + band + " m, 9.6 M cells");
}
BENCHMARK(BM_EsdfBuild)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_DynamicEdt3dFullUpdate(benchmark::State& state) {
  const emma::OccupancyGrid grid = emma::rasterize(world());
  octomap::OcTree tree(grid.resolution);
  for (int iz = 0; iz < grid.nz; ++iz)
    for (int iy = 0; iy < grid.ny; ++iy)
      for (int ix = 0; ix < grid.nx; ++ix) {
        const Eigen::Vector3d c = grid.centre(ix, iy, iz);
        tree.updateNode(octomap::point3d(c.x(), c.y(), c.z()),
                        grid.cells[grid.index(ix, iy, iz)] == emma::OccupancyGrid::kOccupied, true);
      }
  tree.updateInnerOccupancy();
  const octomap::point3d lo(-10, -10, 0), hi(10, 10, 3);
  for (auto _ : state) {
    DynamicEDTOctomap edt(10.0f, &tree, lo, hi, false);
    edt.update();
    benchmark::DoNotOptimize(edt.getDistance(octomap::point3d(0, 0, 1)));
  }
}
BENCHMARK(BM_DynamicEdt3dFullUpdate)->Unit(benchmark::kMillisecond)->Iterations(2);

const emma::DistanceField& field() {
  static const std::unique_ptr<emma::Robot> robot = robot_with_field("0.5");
  return *robot->find<emma::DistanceField>("field");
}

// Distance and gradient at each point of a ring of 65,536, as the planner asks for them.
void query_points(benchmark::State& state, const std::vector<Eigen::Vector3d>& points) {
  const auto& f = field();
  std::size_t k = 0;
  Eigen::Vector3d g;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.distance_and_gradient(points[k++ & 0xFFFF], g));
    benchmark::DoNotOptimize(g);
  }
}

void BM_EsdfQueryGradientRandom(benchmark::State& state) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> xy(-10, 10), z(0, 3);
  std::vector<Eigen::Vector3d> points(1 << 16);
  for (auto& p : points) p = Eigen::Vector3d(xy(rng), xy(rng), z(rng));
  query_points(state, points);
}
BENCHMARK(BM_EsdfQueryGradientRandom);

void BM_EsdfQueryGradientAlongPath(benchmark::State& state) {
  std::vector<Eigen::Vector3d> points(1 << 16);  // a straight path in 0.3 mm steps
  for (std::size_t i = 0; i < points.size(); ++i) points[i] = Eigen::Vector3d(-9.5 + 0.0003 * i, -2.0, 0.8);
  query_points(state, points);
}
BENCHMARK(BM_EsdfQueryGradientAlongPath);

void BM_FclWholeBodyCheck(benchmark::State& state) {
  const emma::RobotModel model = emma::RobotModel::from_urdf_file(
      EMMA_SOURCE_DIR "/robots/raigor_ur5e/raigor_ur5e.urdf", "base_link", "arm_base_link", "tool0");
  const emma::CollisionValidator validator(model, world(), emma::Clearances{});
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> xy(-9, 9), angle(-M_PI, M_PI);
  std::vector<std::pair<Eigen::Isometry3d, emma::JointVector>> samples(64);
  for (auto& [base, q] : samples) {
    base = emma::to_isometry(emma::Pose2{xy(rng), xy(rng), angle(rng)});
    q.resize(6);
    for (int i = 0; i < 6; ++i) q[i] = angle(rng);
  }
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& [base, q] = samples[k++ & 63];
    benchmark::DoNotOptimize(validator.check(base, q));
  }
  state.SetLabel("13 links vs 41 primitives, distances per link");
}
BENCHMARK(BM_FclWholeBodyCheck)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
