#include "mjcf_writer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "fused_body.hpp"

namespace emma::mujoco_plant {
namespace {

struct Writer {
  std::ostringstream out;
  // Contacts are the listed pairs only (MuJoCo's collision="predefined": no broad phase, whose sort was a
  // sixth of a step): the arm's URDF shapes with the obstacles and the ground. The hull has none: its
  // planar motion is prescribed, so an obstacle could not stop it, and the ground carries it through
  // track_support.hpp (the FCL validator judges the hull's clearance on both plants).
  std::vector<std::string> shapes, grounds, obstacles;
  bool in_hull = true;  // the links being written belong to the chassis body
  Writer() {
    out.precision(std::numeric_limits<double>::max_digits10);  // the text round-trips every double
  }
  Writer& vec(const Eigen::Vector3d& v) {
    out << v.x() << ' ' << v.y() << ' ' << v.z();
    return *this;
  }
  // pos="..." quat="w x y z" of a pose.
  Writer& pose(const Eigen::Isometry3d& t) {
    const Eigen::Quaterniond q(t.linear());
    out << " pos=\"";
    vec(t.translation());
    out << "\" quat=\"" << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << '"';
    return *this;
  }
};

// A URDF collision shape as a geom (sizes in MuJoCo's half-lengths); meshes are left out (no mesh loading).
void write_shape(Writer& w, const CollisionShape& s, const Eigen::Isometry3d& body_T_link) {
  if (w.in_hull) return;
  const std::string name = "emma_shape_" + std::to_string(w.shapes.size());
  switch (s.type) {
    case CollisionShape::Type::kBox:
      w.out << "<geom name=\"" << name << "\" type=\"box\" size=\"";
      w.vec(s.size / 2);
      break;
    case CollisionShape::Type::kCylinder:
      w.out << "<geom name=\"" << name << "\" type=\"cylinder\" size=\"" << s.size[0] << ' ' << s.size[1] / 2;
      break;
    case CollisionShape::Type::kSphere:
      w.out << "<geom name=\"" << name << "\" type=\"sphere\" size=\"" << s.size[0];
      break;
    case CollisionShape::Type::kMesh:
      return;
  }
  w.out << '"';
  w.pose(body_T_link * s.origin);
  w.out << "/>\n";
  w.shapes.push_back(name);
}

void write_inertial(Writer& w, const FusedBody& b) {
  if (!(b.mass > 0.0)) return;
  Eigen::Matrix3d i = b.inertia;
  if (i.isZero(0.0)) i = Eigen::Matrix3d::Identity() * 1e-9;  // a point mass: MuJoCo wants some inertia
  w.out << "<inertial pos=\"";
  w.vec(b.com);
  w.out << "\" mass=\"" << b.mass << "\" fullinertia=\"" << i(0, 0) << ' ' << i(1, 1) << ' ' << i(2, 2) << ' '
        << i(0, 1) << ' ' << i(0, 2) << ' ' << i(1, 2) << "\"/>\n";
}

void write_servo_joint(Writer& w, const JointInfo& j, int chain, const MjcfSettings& s) {
  w.out << "<joint name=\"" << j.name << "\" type=\"" << (j.type == JointType::kPrismatic ? "slide" : "hinge")
        << "\" axis=\"";
  w.vec(j.axis);
  w.out << "\" armature=\"" << s.armature[chain] << '"';
  if (std::isfinite(j.lower) && std::isfinite(j.upper))
    w.out << " limited=\"true\" range=\"" << j.lower << ' ' << j.upper << '"';
  w.out << "/>\n";
}

// The payload bodies at the EE link (its frame in the body's: body_T_ee): a rigid mass (a 4 cm ball's
// inertia) and the slosh pendulum, whose two hinges let the bob (slosh_length below the pivot) swing any
// way; reset() hangs it along gravity.
void write_payload(Writer& w, const MjcfSettings& s, const Eigen::Isometry3d& body_T_ee) {
  const Eigen::Isometry3d pivot = body_T_ee * Eigen::Translation3d(s.payload_com);
  if (s.payload_mass > 0.0) {
    const double i = 0.4 * s.payload_mass * 0.04 * 0.04;
    w.out << "<body name=\"emma_payload\"";
    w.pose(pivot);
    w.out << "><inertial pos=\"0 0 0\" mass=\"" << s.payload_mass << "\" diaginertia=\"" << i << ' ' << i
          << ' ' << i << "\"/></body>\n";
  }
  if (s.slosh_mass > 0.0) {
    w.out << "<body name=\"emma_slosh\"";
    w.pose(pivot);
    w.out << ">\n";
    for (int k = 0; k < 2; ++k)
      w.out << "<joint name=\"" << kSloshJoints[k] << "\" type=\"hinge\" axis=\""
            << (k == 0 ? "1 0 0" : "0 1 0") << "\"/>\n";
    w.out << "<inertial pos=\"0 0 " << -s.slosh_length << "\" mass=\"" << s.slosh_mass
          << "\" diaginertia=\"1e-9 1e-9 1e-9\"/>\n</body>\n";
  }
}

// The contents of the body rooted at `root`: its fused links' inertia, shapes and payload, then a body for
// each moving child.
void write_body_contents(Writer& w, const RobotModel& model, int root, const MjcfSettings& s) {
  const FusedBody b = fuse(model, root);
  write_inertial(w, b);
  for (const FusedLink& f : b.links) {
    for (const CollisionShape& shape : model.links()[f.link].collisions) write_shape(w, shape, f.body_T_link);
    if (f.link == model.ee_link()) write_payload(w, s, f.body_T_link);
  }
  w.in_hull = false;  // everything below moves on the arm's joints
  for (const int child : b.moving_children) {
    const LinkInfo& c = model.links()[child];
    const auto parent = std::find_if(b.links.begin(), b.links.end(),
                                     [&](const FusedLink& f) { return f.link == c.parent_link; });
    w.out << "<body name=\"" << c.name << '"';
    w.pose(parent->body_T_link * model.tree_joints()[c.parent_joint].origin);
    w.out << ">\n";
    write_servo_joint(w, model.tree_joints()[c.parent_joint], c.chain_joint, s);
    write_body_contents(w, model, child, s);
    w.out << "</body>\n";
  }
}

void write_chassis(Writer& w, const RobotModel& model, const MjcfSettings& s) {
  const LinkInfo& chassis = model.links()[model.chassis_link()];
  w.out << "<body name=\"" << chassis.name << "\" pos=\"0 0 0\">\n";
  const char* axes[6] = {"1 0 0", "0 1 0", "0 0 1", "0 0 1", "0 1 0", "1 0 0"};
  for (int k = 0; k < 6; ++k) {
    w.out << "<joint name=\"" << kBaseJoints[k] << "\" type=\"" << (k == 2 || k > 3 ? "hinge" : "slide")
          << "\" axis=\"" << axes[k] << "\" pos=\"0 0 0\" limited=\"false\"";
    if (k < 3) w.out << " armature=\"" << s.base_armature << '"';
    w.out << "/>\n";
  }
  write_body_contents(w, model, model.chassis_link(), s);
  w.out << "</body>\n";
}

// Named by index: the world's names may be empty or repeat, MJCF's may not.
void write_obstacle(Writer& w, const WorldShape& shape) {
  const std::string name = "emma_obstacle_" + std::to_string(w.obstacles.size());
  Eigen::Isometry3d pose = shape.pose;
  w.out << "<geom name=\"" << name << "\" ";
  switch (shape.type) {
    case WorldShape::Type::kBox:
      w.out << "type=\"box\" size=\"";
      w.vec(shape.size / 2);
      break;
    case WorldShape::Type::kCylinder:
      w.out << "type=\"cylinder\" size=\"" << shape.size[0] << ' ' << shape.size[1] / 2;
      break;
    case WorldShape::Type::kSphere:
      w.out << "type=\"sphere\" size=\"" << shape.size[0];
      break;
    case WorldShape::Type::kPlane:
      if (shape.size[0] == 0.0) {  // a half-space: MuJoCo's infinite plane
        w.out << "type=\"plane\" size=\"0 0 1";
      } else {  // a slab whose top face is the plane
        pose = pose * Eigen::Translation3d(0.0, 0.0, -shape.size[2] / 2);
        w.out << "type=\"box\" size=\"";
        w.vec(shape.size / 2);
      }
      break;
  }
  w.out << '"';
  w.pose(pose);
  w.out << "/>\n";
  w.obstacles.push_back(name);
}

// The ground: flat at z = 0, or the terrain's height field with a floor at its lowest point beyond it.
void write_ground(Writer& w, const World* world) {
  const bool terrain = world != nullptr && !world->terrain.empty();
  const double floor = terrain ? height_field(world->terrain).z0 : 0.0;
  w.out << "<geom name=\"emma_floor\" type=\"plane\" size=\"0 0 1\" pos=\"0 0 " << floor << "\"/>\n";
  w.grounds.push_back("emma_floor");
  if (!terrain) return;
  const Terrain& t = world->terrain;
  w.out << "<geom name=\"emma_terrain\" type=\"hfield\" hfield=\"" << kTerrainField << "\" pos=\""
        << t.origin.x() + 0.5 * (t.nx - 1) * t.resolution << ' '
        << t.origin.y() + 0.5 * (t.ny - 1) * t.resolution << ' ' << floor << "\"/>\n";
  w.grounds.push_back("emma_terrain");
}

void write_pairs(Writer& w) {
  w.out << "<contact>\n";
  const auto pairs = [&](const std::vector<std::string>& a, const std::vector<std::string>& b) {
    for (const std::string& x : a)
      for (const std::string& y : b) w.out << "<pair geom1=\"" << x << "\" geom2=\"" << y << "\"/>\n";
  };
  pairs(w.shapes, w.obstacles);
  pairs(w.shapes, w.grounds);
  w.out << "</contact>\n";
}

}  // namespace

HeightFieldData height_field(const Terrain& t) {
  HeightFieldData f;
  const auto [lo, hi] = std::minmax_element(t.heights.begin(), t.heights.end());
  f.z0 = *lo;
  f.range = std::max(*hi - *lo, 1e-6);  // MuJoCo needs a positive elevation range, even on flat ground
  f.samples.reserve(t.heights.size());
  for (const double h : t.heights) f.samples.push_back(static_cast<float>((h - f.z0) / f.range));
  return f;
}

std::string write_mjcf(const RobotModel& model, const World* world, const MjcfSettings& s) {
  if (model.links()[model.chassis_link()].parent_link != -1)
    throw std::runtime_error("mujoco_plant: the chassis link '" + model.links()[model.chassis_link()].name +
                             "' must be the URDF's root link");
  Writer w;
  w.out << "<mujoco model=\"" << model.name() << "\">\n"
        << "<compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
        // Semi-implicit Euler with no joint damping (the plant applies every damping force itself, see
        // mujoco_plant.cpp: a joint damping would cost a second factorisation of the mass matrix per step).
        << "<option timestep=\"" << s.time_step
        << "\" integrator=\"Euler\" gravity=\"0 0 -9.81\" collision=\"predefined\"/>\n"
        << "<size nconmax=\"100\" njmax=\"400\"/>\n";
  if (world != nullptr && !world->terrain.empty()) {
    const Terrain& t = world->terrain;
    w.out << "<asset><hfield name=\"" << kTerrainField << "\" nrow=\"" << t.ny << "\" ncol=\"" << t.nx
          << "\" size=\"" << 0.5 * (t.nx - 1) * t.resolution << ' ' << 0.5 * (t.ny - 1) * t.resolution << ' '
          << height_field(t).range << " 0.1\"/></asset>\n";
  }
  w.out << "<worldbody>\n";
  write_ground(w, world);
  if (world != nullptr)
    for (const WorldShape& shape : world->shapes) write_obstacle(w, shape);
  write_chassis(w, model, s);
  w.out << "</worldbody>\n";
  write_pairs(w);
  // No actuators: the plant applies the servos' torques (limits included) as joint forces.
  w.out << "</mujoco>\n";
  return w.out.str();
}

}  // namespace emma::mujoco_plant
