#include "view_data.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>

#include "emma/kernel/collision_validator.hpp"
#include "emma/sdk/errors.hpp"
#include "emma/sdk/files.hpp"
#include "json_output.hpp"
#include "run_csv.hpp"
#include "view_page.hpp"

namespace emma::cli {
namespace {

// 0.1 mm and 1e-4 of a quaternion's unit: finer than a pixel, and short in the JSON.
double rounded(double v) {
  return std::round(v * 1e4) / 1e4;
}

void push_point(Json& flat, const Eigen::Vector3d& p) {
  for (int k = 0; k < 3; ++k) flat.push_back(rounded(p[k]));
}

Json pose7(const Eigen::Isometry3d& x) {
  const Eigen::Quaterniond q(x.linear());
  const Eigen::Vector3d p = x.translation();
  return Json::array({rounded(p.x()), rounded(p.y()), rounded(p.z()), rounded(q.x()), rounded(q.y()),
                      rounded(q.z()), rounded(q.w())});
}

Json shape_json(const char* type, const Eigen::Vector3d& size, const Eigen::Isometry3d& pose) {
  return {{"type", type},
          {"size", {rounded(size.x()), rounded(size.y()), rounded(size.z())}},
          {"pose", pose7(pose)}};
}

}  // namespace

Json read_json(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError({file, 0, 0}, "", "cannot read the file");
  try {
    return Json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError({file, 0, 0}, "", std::string("not JSON: ") + e.what());
  }
}

std::string run_folder_file(const std::string& run_dir, const std::string& name) {
  const std::string file = run_dir + "/" + name;
  if (std::filesystem::is_regular_file(file)) return file;
  std::vector<std::string> runs;  // the run folders below, as `emma eval` and variants lay them out
  std::error_code ignored;
  for (auto it = std::filesystem::recursive_directory_iterator(run_dir, ignored);
       it != std::filesystem::recursive_directory_iterator() && it.depth() < 4; it.increment(ignored))
    if (it->is_directory(ignored) && std::filesystem::is_regular_file(it->path() / name))
      runs.push_back(std::filesystem::relative(it->path(), run_dir).string());
  std::sort(runs.begin(), runs.end());
  std::string message = "missing: not a run folder written by `emma run` or `emma eval`";
  if (!runs.empty()) {
    message += "; it holds " + std::to_string(runs.size()) + " run folder(s), view one, e.g. `emma view " +
               (std::filesystem::path(run_dir) / runs.front()).string() + "`:";
    for (std::size_t i = 0; i < runs.size() && i < 8; ++i) message += " " + runs[i];
    if (runs.size() > 8) message += " ...";
  }
  throw ConfigError({file, 0, 0}, "", message);
}

namespace {

// Each link with collision geometry, its part (base, arm, EE) and its primitives in the link frame.
Json robot_json(const RobotModel& model, const CollisionValidator* validator, std::vector<int>& shown) {
  static const char* const kParts[] = {"base", "arm", "ee"};
  static const char* const kTypes[] = {"box", "cylinder", "sphere", "mesh"};
  Json links = Json::array();
  for (int l = 0; l < model.link_count(); ++l) {
    const LinkInfo& link = model.links()[static_cast<std::size_t>(l)];
    if (link.collisions.empty()) continue;
    Json shapes = Json::array();
    for (const CollisionShape& c : link.collisions)
      shapes.push_back(shape_json(kTypes[static_cast<int>(c.type)], c.size, c.origin));
    const int part = validator != nullptr    ? static_cast<int>(validator->part_of(l))
                     : l == model.ee_link()  ? 2
                     : link.chain_joint >= 0 ? 1
                                             : 0;
    links.push_back({{"name", link.name}, {"part", kParts[part]}, {"shapes", shapes}});
    shown.push_back(l);
  }
  return {{"name", model.name()}, {"links", links}};
}

// At most this many samples per terrain axis, and OctoMap voxels.
constexpr int kTerrainSamples = 200;
constexpr std::size_t kMaxVoxels = 40000;

Json world_json(const World* world) {
  Json j = {{"shapes", Json::array()}, {"terrain", nullptr}, {"voxels", nullptr}};
  if (world == nullptr) return j;
  static const char* const kTypes[] = {"box", "cylinder", "sphere", "plane"};
  for (const WorldShape& s : world->shapes) {
    Json shape = shape_json(kTypes[static_cast<int>(s.type)], s.size, s.pose);
    shape["name"] = s.name;
    j["shapes"].push_back(shape);
  }
  const Terrain& t = world->terrain;
  if (!t.empty()) {
    const int sx = (t.nx + kTerrainSamples - 1) / kTerrainSamples,
              sy = (t.ny + kTerrainSamples - 1) / kTerrainSamples;
    Json heights = Json::array();
    int nx = 0, ny = 0;
    for (int iy = 0; iy < t.ny; iy += sy, ++ny) {
      nx = 0;
      for (int ix = 0; ix < t.nx; ix += sx, ++nx)
        heights.push_back(rounded(t.heights[static_cast<std::size_t>(iy) * t.nx + ix]));
    }
    j["terrain"] = {{"origin", {rounded(t.origin.x()), rounded(t.origin.y())}},
                    {"step", {rounded(sx * t.resolution), rounded(sy * t.resolution)}},
                    {"nx", nx},
                    {"ny", ny},
                    {"heights", heights}};
  }
  if (world->octomap) {  // the map's occupied cells, as the grid the planner sees them
    World only_map = *world;
    only_map.shapes.clear();
    only_map.terrain = Terrain{};
    const OccupancyGrid g = rasterize(only_map);
    Json centres = Json::array();
    std::size_t count = 0;
    for (int iz = 0; iz < g.nz; ++iz)
      for (int iy = 0; iy < g.ny; ++iy)
        for (int ix = 0; ix < g.nx && count < kMaxVoxels; ++ix)
          if (g.cells[g.index(ix, iy, iz)] == OccupancyGrid::kOccupied) {
            push_point(centres, g.centre(ix, iy, iz));
            ++count;
          }
    j["voxels"] = {{"size", g.resolution}, {"centres", centres}};
  }
  return j;
}

// A path.csv-shaped table's EE and base points and fixed flags, rows [begin, end); the base on the ground.
void path_points(const CsvTable& t, std::size_t begin, std::size_t end, const World* world, Json& ee,
                 Json& base, Json* fixed) {
  const int ex = t.column("ee_x"), bx = t.column("base_x"), fx = t.column("fixed");
  for (std::size_t i = begin; i < end; ++i) {
    const std::vector<double>& r = t.rows[i];
    push_point(ee, {r[ex], r[ex + 1], r[ex + 2]});
    const double ground =
        world != nullptr && !world->terrain.empty() ? world->terrain.height(r[bx], r[bx + 1]) : 0.0;
    push_point(base, {r[bx], r[bx + 1], ground + 0.01});
    if (fixed != nullptr) fixed->push_back(r[fx] != 0.0 ? 1 : 0);
  }
}

Json paths_json(const std::string& run_dir, const World* world) {
  const CsvTable planned = read_csv(run_folder_file(run_dir, "path.csv"));
  Json j = {{"planned_ee", Json::array()},    {"planned_base", Json::array()},
            {"planned_fixed", Json::array()}, {"executed_ee", Json::array()},
            {"executed_base", Json::array()}, {"replans", Json::array()}};
  path_points(planned, 0, planned.rows.size(), world, j["planned_ee"], j["planned_base"],
              &j["planned_fixed"]);
  const std::string replans_file = run_dir + "/replans.csv";
  if (std::filesystem::is_regular_file(replans_file)) {
    const CsvTable replans = read_csv(replans_file);
    const int k = replans.column("replan"), t = replans.column("t");
    for (std::size_t begin = 0, end = 0; begin < replans.rows.size(); begin = end) {
      while (end < replans.rows.size() && replans.rows[end][k] == replans.rows[begin][k]) ++end;
      Json r = {{"t", rounded(replans.rows[begin][t])}, {"ee", Json::array()}, {"base", Json::array()}};
      path_points(replans, begin, end, world, r["ee"], r["base"], nullptr);
      j["replans"].push_back(r);
    }
  }
  return j;
}

std::string html_escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

}  // namespace

std::string view_html(const std::string& run_dir, const ViewSources& sources) {
  const Json metrics = read_json(run_folder_file(run_dir, "metrics.json"));
  const CsvTable trajectory = read_csv(run_folder_file(run_dir, "trajectory.csv"));
  if (trajectory.rows.empty()) throw ConfigError({trajectory.file, 2, 0}, "", "no samples");
  const RobotModel& model = *sources.model;
  std::unique_ptr<CollisionValidator> validator;
  if (sources.world != nullptr)
    validator = std::make_unique<CollisionValidator>(model, *sources.world, sources.clearances);

  Json data;
  const std::string name = metrics.value("/scenario/name"_json_pointer, std::string("run"));
  std::string subtitle = metrics.value("/suite/method"_json_pointer, std::string());
  const std::string variant = metrics.value("variant", std::string());
  if (!variant.empty()) subtitle += (subtitle.empty() ? "" : ", ") + variant;
  subtitle +=
      std::string(subtitle.empty() ? "" : ": ") + (metrics.value("success", false) ? "success" : "failed");
  data["title"] = name;
  data["subtitle"] = subtitle;
  data["samples"] = trajectory.rows.size();
  std::vector<int> shown;
  data["robot"] = robot_json(model, validator.get(), shown);
  data["world"] = world_json(sources.world);
  data["paths"] = paths_json(run_dir, sources.world);

  // The frames: every stride-th sample and the last.
  const int t = trajectory.column("t"), ee = trajectory.column("ee_x"), ref = trajectory.column("ref_x"),
            base = trajectory.column("base_x"), q1 = trajectory.column("q1"),
            fixed = trajectory.column("fixed");
  const std::size_t n = trajectory.rows.size();
  const double dt = n > 1 ? trajectory.rows[1][t] - trajectory.rows[0][t] : 1.0;
  const std::size_t stride =
      std::max<std::size_t>({1, (n + kViewMaxFrames - 2) / (kViewMaxFrames - 1),
                             static_cast<std::size_t>(std::lround(kViewFrameSpacing / std::max(dt, 1e-6)))});
  std::vector<std::size_t> picked;
  for (std::size_t i = 0; i < n; i += stride) picked.push_back(i);
  if (picked.back() != n - 1) picked.push_back(n - 1);

  Json times = Json::array(), poses = Json::array(), errors = Json::array(), clearance = Json::array(),
       in_window = Json::array();
  RobotData robot_data = model.make_data();
  JointVector q = JointVector::Zero(model.dof());
  for (const std::size_t i : picked) {
    const std::vector<double>& r = trajectory.rows[i];
    Eigen::Isometry3d chassis = Eigen::Isometry3d::Identity();
    chassis.translation() = Eigen::Vector3d(r[base], r[base + 1], r[base + 2]);
    chassis.linear() = rpy_to_rotation(r[base + 3], r[base + 4], r[base + 5]);
    for (int k = 0; k < model.dof(); ++k) q[k] = r[static_cast<std::size_t>(q1 + k)];
    model.link_poses(chassis, q, robot_data);
    for (const int l : shown)
      for (const auto& v : pose7(robot_data.link_poses[static_cast<std::size_t>(l)])) poses.push_back(v);
    times.push_back(rounded(r[t]));
    errors.push_back(rounded(
        (Eigen::Vector3d(r[ee], r[ee + 1], r[ee + 2]) - Eigen::Vector3d(r[ref], r[ref + 1], r[ref + 2]))
            .norm()));
    if (validator) {
      const CollisionReport report = validator->check(chassis, q);
      for (const double c : report.part_clearance) clearance.push_back(rounded(c));
    }
    in_window.push_back(r[fixed] != 0.0 ? 1 : 0);
    push_point(data["paths"]["executed_ee"], {r[ee], r[ee + 1], r[ee + 2]});
    push_point(data["paths"]["executed_base"], {r[base], r[base + 1], r[base + 2] + 0.01});
  }
  data["frames"] = {{"t", times},
                    {"links", poses},
                    {"ee_error", errors},
                    {"clearance", validator ? clearance : Json(nullptr)},
                    {"fixed", in_window}};

  std::string json = data.dump();
  for (std::size_t at = json.find("</"); at != std::string::npos; at = json.find("</", at + 3))
    json.replace(at, 2, "<\\/");  // a string's "</script>" would end the page's script early
  const ViewPageParts page = view_page_parts();
  return page.head + html_escaped(name + (subtitle.empty() ? "" : " (" + subtitle + ")")) + page.middle +
         json + page.tail;
}

void write_view(const std::string& run_dir, const std::string& file, const ViewSources& sources) {
  const std::string html = view_html(run_dir, sources);
  write_file_atomically(file, [&](std::ostream& out) { out << html; });
}

}  // namespace emma::cli
