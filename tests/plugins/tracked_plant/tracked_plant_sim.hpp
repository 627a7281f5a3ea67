// What the tracked_plant tests share: the plant loaded alone with the parameters of the robot manifest's
// `plant` entry (on a manifest holding the robot and the plant only, so the tests need no other plugin),
// parameter sets that switch slip, vibration and noise off, byte comparisons and a terrain ramp.
#pragma once

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "emma/kernel/manifest.hpp"
#include "emma/kernel/robot.hpp"
#include "emma/plant.hpp"
#include "emma/sdk/world.hpp"
#include "plant_sim.hpp"

namespace emma::tracked_plant_test {

inline const std::string kManifest = std::string(EMMA_SOURCE_DIR) + "/robots/raigor_ur5e/manifest.yaml";
inline const std::string kUr10eManifest = std::string(EMMA_SOURCE_DIR) + "/robots/raigor_ur10e/manifest.yaml";

using Params = std::vector<std::pair<std::string, std::string>>;

inline Params operator+(Params a, const Params& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// No slip: the tracks' ICRs on their centre lines, no longitudinal slip.
inline const Params kNoSlip = {
    {"y_icr_left", "1.0"}, {"y_icr_right", "1.0"}, {"x_icr", "0.0"}, {"longitudinal_slip", "0.0"}};
inline const Params kNoVibration = {
    {"vibration_z", "0.0"}, {"vibration_roll", "0.0"}, {"vibration_pitch", "0.0"}};
inline const Params kNoNoise = {
    {"mocap_position_noise", "0.0"}, {"mocap_angle_noise", "0.0"}, {"encoder_resolution", "0.0"}};

// The robot of kManifest with only its plant entry (the plant's parameters come from that entry below).
inline std::string plant_only_manifest() {
  static const std::string path = [] {
    const Manifest m = load_manifest(kManifest);
    const std::string file = std::string(EMMA_TEST_OUTPUT_DIR) + "/tracked_plant_test_manifest.yaml";
    // ctest runs the cases as parallel processes: each writes its own copy and renames it into place
    // (atomic), so none reads a half-written file.
    const std::string temporary = file + "." + std::to_string(::getpid());
    std::ofstream out(temporary);
    out << "description: the robot of " << kManifest << " with its plant only\n"
        << "robot:\n  name: " << m.robot_name << "\n  urdf: " << m.urdf
        << "\n  chassis_link: " << m.chassis_link << "\n  arm_base_link: " << m.arm_base_link
        << "\n  ee_link: " << m.ee_link
        << "\nplugins:\n  - name: plant\n    plugin: tracked_plant\n    kind: plant\n";
    out.close();
    if (std::rename(temporary.c_str(), file.c_str()) != 0) ADD_FAILURE() << "cannot write " << file;
    return file;
  }();
  return path;
}

inline const PluginEntry* plant_entry(const Manifest& m) {
  for (const PluginEntry& e : m.plugins)
    if (e.instance == "plant") return &e;
  return nullptr;
}

using Sim = test_support::PlantSim;

// The manifest's plant parameters, then `params` on top (as a scenario's plugins: {plant: ...} would).
inline Sim load(const Params& params = {}, const World* world = nullptr, std::uint64_t seed = 1) {
  RobotLoadOptions options;
  options.world = world;
  const Manifest manifest = load_manifest(kManifest);
  const PluginEntry* entry = plant_entry(manifest);
  if (entry != nullptr)
    for (const RawParameter& p : entry->params) options.overrides.push_back({"plant", p});
  for (const auto& [key, yaml] : params)
    options.overrides.push_back({"plant", RawParameter{key, yaml, "plugins.plant." + key, {}}});
  Sim s;
  s.robot = Robot::load(plant_only_manifest(), options);
  s.plant = s.robot->find<Plant>("plant");
  if (s.plant == nullptr) return s;
  s.ws = s.plant->make_workspace(seed);
  s.command.qdot = JointVector::Zero(s.dof());
  s.reset({});
  return s;
}

inline double parameter(const Sim& s, const std::string& name) {
  for (const LoadedPlugin& p : s.robot->plugins())
    if (p.entry->instance == "plant") return p.parameters.get_double(name);
  ADD_FAILURE() << "no plant";
  return 0.0;
}

inline bool same_bytes(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return std::memcmp(a.matrix().data(), b.matrix().data(), sizeof(double) * 16) == 0;
}
inline bool same_bytes(const JointVector& a, const JointVector& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}
inline bool same_bytes(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

// A terrain ramp rising along world x at `angle`, 0.2 m high at x = 0, over [-5, 5]^2.
inline World ramp_world(double angle) {
  World w;
  w.bounds.min = Eigen::Vector3d(-5, -5, -1);
  w.bounds.max = Eigen::Vector3d(5, 5, 2);
  w.resolution = 0.1;
  Terrain& t = w.terrain;
  t.origin = Eigen::Vector2d(-5, -5);
  t.resolution = 0.1;
  t.nx = t.ny = 101;
  t.heights.resize(static_cast<std::size_t>(t.nx) * t.ny);
  for (int j = 0; j < t.ny; ++j)
    for (int i = 0; i < t.nx; ++i)
      t.heights[static_cast<std::size_t>(j) * t.nx + i] =
          0.2 + std::tan(angle) * (t.origin.x() + i * t.resolution);
  return w;
}

}  // namespace emma::tracked_plant_test
