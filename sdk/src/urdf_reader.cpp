// RobotModel from a URDF: urdfdom parses it (its diagnostics collected into our error), the links in
// depth-first order with their inertias and collision shapes, the tree's joints, the serial arm chain from
// the arm base to the EE as segments for the kinematics (robot_model.cpp), and the fixed mount on the
// chassis.
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>

#include "emma/sdk/errors.hpp"
#include "emma/sdk/robot_model.hpp"
#include "urdf_joint_tree.hpp"

namespace emma {
namespace {

// urdfdom reports its errors through console_bridge's global output handler; collect them while parsing so
// the message reaches the user inside our exception instead of being printed.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& xml, std::string& diagnostics) {
  static std::mutex mutex;  // the handler is process-global
  std::lock_guard<std::mutex> lock(mutex);
  CollectingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    handler.messages += (handler.messages.empty() ? "" : "; ") + std::string(e.what());
  }
  console_bridge::restorePreviousOutputHandler();
  diagnostics = handler.messages;
  return model;
}

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return t;
}

// Which coordinate axis a joint axis is, for the kinematics' two-column rotations: 0-2 along +x, +y, +z,
// 3-5 along -x, -y, -z, 6 any other direction.
int classify_axis(const Eigen::Vector3d& a) {
  constexpr double kTol = 1e-12;
  for (int k = 0; k < 3; ++k) {
    if ((a - Eigen::Vector3d::Unit(k)).norm() < kTol) return k;
    if ((a + Eigen::Vector3d::Unit(k)).norm() < kTol) return 3 + k;
  }
  return 6;
}

}  // namespace

RobotModel RobotModel::from_urdf_file(const std::string& path, const std::string& chassis_link,
                                      const std::string& arm_base_link, const std::string& ee_link) {
  std::ifstream in(path);
  if (!in) throw ModelError("urdf", "cannot open URDF file '" + path + "'");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return from_urdf_string(buffer.str(), chassis_link, arm_base_link, ee_link);
}

RobotModel RobotModel::from_urdf_string(const std::string& xml, const std::string& chassis_link,
                                        const std::string& arm_base_link, const std::string& ee_link) {
  check_joint_tree(xml);
  std::string diagnostics;
  const urdf::ModelInterfaceSharedPtr urdf = parse_urdf(xml, diagnostics);
  if (!urdf) {
    throw ModelError("urdf", "the URDF does not parse" + (diagnostics.empty() ? "" : ": " + diagnostics));
  }
  RobotModel m;
  m.name_ = urdf->getName();

  // Links in depth-first order from the root, so parents precede children.
  std::map<std::string, int> index;
  std::vector<urdf::LinkConstSharedPtr> stack{urdf->getRoot()};
  while (!stack.empty()) {
    const urdf::LinkConstSharedPtr link = stack.back();
    stack.pop_back();
    LinkInfo info;
    info.name = link->name;
    if (const urdf::InertialSharedPtr& in = link->inertial) {
      info.mass = in->mass;
      info.inertial_origin = to_isometry(in->origin);
      info.inertia << in->ixx, in->ixy, in->ixz, in->ixy, in->iyy, in->iyz, in->ixz, in->iyz, in->izz;
    }
    for (const auto& c : link->collision_array) {
      if (!c || !c->geometry) continue;
      CollisionShape s;
      s.origin = to_isometry(c->origin);
      switch (c->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(*c->geometry);
          s.type = CollisionShape::Type::kBox;
          s.size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& cy = static_cast<const urdf::Cylinder&>(*c->geometry);
          s.type = CollisionShape::Type::kCylinder;
          s.size = Eigen::Vector3d(cy.radius, cy.length, 0.0);
          break;
        }
        case urdf::Geometry::SPHERE: {
          s.type = CollisionShape::Type::kSphere;
          s.size = Eigen::Vector3d(static_cast<const urdf::Sphere&>(*c->geometry).radius, 0.0, 0.0);
          break;
        }
        case urdf::Geometry::MESH: {
          s.type = CollisionShape::Type::kMesh;
          s.mesh = static_cast<const urdf::Mesh&>(*c->geometry).filename;
          break;
        }
      }
      info.collisions.push_back(s);
    }
    if (const urdf::JointConstSharedPtr pj = link->parent_joint) {
      JointInfo j;
      j.name = pj->name;
      j.parent_link = pj->parent_link_name;
      j.child_link = pj->child_link_name;
      j.origin = to_isometry(pj->parent_to_joint_origin_transform);
      j.axis = Eigen::Vector3d(pj->axis.x, pj->axis.y, pj->axis.z);
      switch (pj->type) {
        case urdf::Joint::REVOLUTE:
          j.type = JointType::kRevolute;
          break;
        case urdf::Joint::CONTINUOUS:
          j.type = JointType::kContinuous;
          break;
        case urdf::Joint::PRISMATIC:
          j.type = JointType::kPrismatic;
          break;
        default:
          j.type = JointType::kFixed;
          break;  // fixed; floating/planar are held at identity
      }
      if (j.type != JointType::kFixed) {
        if (j.axis.norm() < 1e-12) throw ModelError("urdf", "joint '" + j.name + "' has a zero axis");
        j.axis.normalize();
      }
      if (j.type == JointType::kContinuous) {
        j.lower = -std::numeric_limits<double>::infinity();
        j.upper = std::numeric_limits<double>::infinity();
      }
      if (pj->limits) {
        if (j.type != JointType::kContinuous) {
          j.lower = pj->limits->lower;
          j.upper = pj->limits->upper;
        }
        j.velocity = pj->limits->velocity;
        j.effort = pj->limits->effort;
      }
      // urdfdom takes any pair; inverted limits leave no value a moving joint may take.
      if (j.type != JointType::kFixed && !(j.lower <= j.upper))
        throw ModelError("urdf", "joint '" + j.name + "' has its lower limit " + std::to_string(j.lower) +
                                     " above its upper limit " + std::to_string(j.upper));
      info.parent_joint = static_cast<int>(m.tree_joints_.size());
      info.parent_link = index.at(j.parent_link);
      m.tree_joints_.push_back(j);
    }
    index[info.name] = static_cast<int>(m.links_.size());
    m.links_.push_back(std::move(info));
    for (auto it = link->child_links.rbegin(); it != link->child_links.rend(); ++it) stack.push_back(*it);
  }

  const auto find_link = [&](const std::string& name, const char* field) {
    const auto it = index.find(name);
    if (it == index.end()) {
      std::string known;
      for (const auto& l : m.links_) known += (known.empty() ? "" : ", ") + l.name;
      throw ModelError(field, "link '" + name + "' is not in the URDF (links: " + known + ")");
    }
    return it->second;
  };
  m.chassis_link_ = find_link(chassis_link, "chassis_link");
  m.arm_base_link_ = find_link(arm_base_link, "arm_base_link");
  m.ee_link_ = find_link(ee_link, "ee_link");

  // Links from `from` up to (not including) ancestor `to`, tip first; empty optional if `to` is not above.
  const auto path_up = [&](int from, int to, std::vector<int>& out) {
    out.clear();
    for (int l = from; l != to; l = m.links_[l].parent_link) {
      if (l < 0) return false;
      out.push_back(l);
    }
    return true;
  };

  std::vector<int> path;
  if (m.arm_base_link_ == m.ee_link_ || !path_up(m.ee_link_, m.arm_base_link_, path)) {
    throw ModelError("ee_link", "no serial chain from '" + arm_base_link + "' to '" + ee_link + "': '" +
                                    ee_link + "' is not a descendant of '" + arm_base_link +
                                    "' in the URDF tree");
  }
  Eigen::Isometry3d accumulated = Eigen::Isometry3d::Identity();
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    LinkInfo& link = m.links_[*it];
    const JointInfo& j = m.tree_joints_[link.parent_joint];
    const urdf::JointConstSharedPtr uj = urdf->getJoint(j.name);
    if (uj->type == urdf::Joint::FLOATING || uj->type == urdf::Joint::PLANAR) {
      throw ModelError("ee_link", "joint '" + j.name +
                                      "' in the arm chain is floating/planar; the chain must be "
                                      "made of revolute, continuous, prismatic and fixed joints");
    }
    if (uj->mimic)
      throw ModelError("ee_link", "joint '" + j.name + "' in the arm chain mimics another joint");
    accumulated = accumulated * j.origin;
    if (j.type == JointType::kFixed) continue;
    Segment s;
    s.pre_rotation = accumulated.linear();
    s.pre_translation = accumulated.translation();
    s.axis = j.axis;
    s.axis_kind = classify_axis(j.axis);
    s.prismatic = j.type == JointType::kPrismatic;
    link.chain_joint = static_cast<int>(m.chain_.size());
    m.segments_.push_back(s);
    m.chain_.push_back(j);
    accumulated.setIdentity();
  }
  if (m.chain_.empty())
    throw ModelError("ee_link", "the chain from '" + arm_base_link + "' has no movable joint");
  if (m.dof() > kMaxDof) {
    throw ModelError("ee_link", "the chain has " + std::to_string(m.dof()) + " joints; at most " +
                                    std::to_string(kMaxDof) + " are supported");
  }
  m.tip_rotation_ = accumulated.linear();
  m.tip_translation_ = accumulated.translation();

  // The arm must sit rigidly on the chassis: only fixed joints between them.
  if (m.arm_base_link_ != m.chassis_link_) {
    if (!path_up(m.arm_base_link_, m.chassis_link_, path)) {
      throw ModelError("arm_base_link", "'" + arm_base_link + "' is not mounted below the chassis link '" +
                                            chassis_link + "'");
    }
    for (auto it = path.rbegin(); it != path.rend(); ++it) {
      const JointInfo& j = m.tree_joints_[m.links_[*it].parent_joint];
      if (j.type != JointType::kFixed) {
        throw ModelError("arm_base_link", "joint '" + j.name +
                                              "' between the chassis and the arm base moves; "
                                              "the mount must be fixed");
      }
      m.chassis_T_arm_base_ = m.chassis_T_arm_base_ * j.origin;
    }
  }
  // root_T_chassis (joints on the way held at zero), so poses can be re-expressed relative to the chassis.
  if (path_up(m.chassis_link_, -1, path)) {
    for (auto it = path.rbegin(); it != path.rend(); ++it) {
      const LinkInfo& link = m.links_[*it];
      if (link.parent_joint >= 0)
        m.root_T_chassis_ = m.root_T_chassis_ * m.tree_joints_[link.parent_joint].origin;
    }
  }

  const int n = m.dof();
  m.lower_.resize(n);
  m.upper_.resize(n);
  m.velocity_.resize(n);
  for (int i = 0; i < n; ++i) {
    m.lower_[i] = m.chain_[i].lower;
    m.upper_[i] = m.chain_[i].upper;
    m.velocity_[i] =
        m.chain_[i].velocity > 0.0 ? m.chain_[i].velocity : std::numeric_limits<double>::infinity();
  }
  return m;
}

}  // namespace emma
