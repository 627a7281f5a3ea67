#include "emma/kernel/collision_validator.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>

#include <algorithm>
#include <limits>
#include <thread>

#include "collision_world.hpp"
#include "emma/sdk/math/parallel.hpp"

namespace emma {
// Members of CollisionValidator::Impl, in a named namespace: a field of a type from an anonymous namespace
// is an error (-Wsubobject-linkage) where this file is compiled inside a unity batch.
namespace collision_detail {

// What a world object is, reachable from FCL callbacks through the object's user data.
struct Obstacle {
  std::string name;
};

struct RobotShape {
  int link;
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  Eigen::Isometry3d link_T_shape;
};

}  // namespace collision_detail
namespace {

using Object = fcl::CollisionObjectd;
using collision_detail::Obstacle;
using collision_detail::occupancy_octree;
using collision_detail::RobotShape;
using collision_detail::occupancy_octree;
using collision_detail::to_fcl;
using collision_detail::world_geometry;

const std::string& obstacle_name(const Object* o) {
  return static_cast<const Obstacle*>(o->getUserData())->name;
}

}  // namespace

const char* body_part_name(BodyPart part) {
  switch (part) {
    case BodyPart::kBase:
      return "base";
    case BodyPart::kArm:
      return "arm";
    case BodyPart::kEndEffector:
      return "end_effector";
  }
  return "?";
}

struct CollisionValidator::Impl {
  const RobotModel& model;
  Clearances clearances;
  std::vector<Obstacle> obstacles;  // stable addresses: reserved before objects point at them
  std::vector<std::unique_ptr<Object>> world_objects;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  std::vector<RobotShape> robot_shapes;
  std::vector<BodyPart> parts;  // per link

  Impl(const RobotModel& m, const World& world, const Clearances& c) : model(m), clearances(c) {
    obstacles.reserve(world.shapes.size() + 1);
    for (std::size_t i = 0; i < world.shapes.size(); ++i) {
      const WorldShape& s = world.shapes[i];
      obstacles.push_back({s.name.empty() ? "shape " + std::to_string(i) : s.name});
      Eigen::Isometry3d pose;
      auto geometry = world_geometry(s, pose);
      add_world_object(std::make_unique<Object>(geometry, to_fcl(pose)));
    }
    if (const std::shared_ptr<octomap::OcTree> tree = occupancy_octree(world)) {
      obstacles.push_back({"occupancy"});
      add_world_object(
          std::make_unique<Object>(std::make_shared<fcl::OcTreed>(tree), fcl::Transform3d::Identity()));
    }
    manager.setup();

    // Body parts: the EE is the child of the last chain joint and everything below it.
    const int ee_root = [&] {
      int l = m.ee_link();
      while (m.links()[l].chain_joint != m.dof() - 1 && m.links()[l].parent_link >= 0)
        l = m.links()[l].parent_link;
      return l;
    }();
    parts.assign(m.link_count(), BodyPart::kBase);
    for (int l = 0; l < m.link_count(); ++l) {
      for (int a = l; a >= 0; a = m.links()[a].parent_link) {
        if (a == ee_root) {
          parts[l] = BodyPart::kEndEffector;
          break;
        }
        if (a == m.arm_base_link()) {
          parts[l] = BodyPart::kArm;
          break;
        }
      }
    }
    for (int l = 0; l < m.link_count(); ++l) {
      for (const CollisionShape& s : m.links()[l].collisions) {
        std::shared_ptr<fcl::CollisionGeometryd> g;
        switch (s.type) {
          case CollisionShape::Type::kBox:
            g = std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
            break;
          case CollisionShape::Type::kCylinder:
            g = std::make_shared<fcl::Cylinderd>(s.size[0], s.size[1]);
            break;
          case CollisionShape::Type::kSphere:
            g = std::make_shared<fcl::Sphered>(s.size[0]);
            break;
          case CollisionShape::Type::kMesh:
            throw Error("link '" + m.links()[l].name + "' has mesh collision geometry (" + s.mesh +
                        "); the validator takes boxes, cylinders and spheres");
        }
        robot_shapes.push_back({l, g, s.origin});
      }
    }
  }

  // What the checks of one call reuse: link poses and the robot's FCL objects.
  struct Scratch {
    RobotData data;
    std::vector<std::unique_ptr<Object>> objects;  // one per robot shape
    std::vector<int> link_row;                     // per link, its row in CollisionReport::links
  };
  Scratch make_scratch() const;
  // Waypoints [begin, end) of validate_states.
  PathValidation validate_range(const std::vector<Eigen::Isometry3d>& chassis,
                                const std::vector<JointVector>& q, int begin, int end) const;
  // Into `report` (its links only if per_link).
  void check(const Eigen::Isometry3d& world_T_chassis, const JointVector& q,
             const std::array<double, 3>& below, bool per_link, Scratch& scratch,
             CollisionReport& report) const;

  void add_world_object(std::unique_ptr<Object> object) {
    object->setUserData(&obstacles.back());
    object->computeAABB();
    manager.registerObject(object.get());
    world_objects.push_back(std::move(object));
  }
};

CollisionValidator::CollisionValidator(const RobotModel& model, const World& world,
                                       const Clearances& clearances)
    : impl_(std::make_unique<Impl>(model, world, clearances)) {}

CollisionValidator::~CollisionValidator() = default;

BodyPart CollisionValidator::part_of(int link) const {
  return impl_->parts[link];
}

CollisionReport CollisionValidator::check(const Eigen::Isometry3d& world_T_chassis,
                                          const JointVector& q) const {
  constexpr double kAll = std::numeric_limits<double>::infinity();
  Impl::Scratch scratch = impl_->make_scratch();
  CollisionReport report;
  impl_->check(world_T_chassis, q, {kAll, kAll, kAll}, true, scratch, report);
  return report;
}

CollisionValidator::Impl::Scratch CollisionValidator::Impl::make_scratch() const {
  Scratch s{model.make_data(), {}, {}};
  for (const RobotShape& shape : robot_shapes) s.objects.push_back(std::make_unique<Object>(shape.geometry));
  return s;
}

// Distances are exact below `below[part]`; a link with nothing nearer gets that bound (and no nearest
// obstacle). The broadphase and the AABB test in the callback skip the narrowphase (GJK, nearly all of the
// time) for every pair whose AABBs are at least that far apart: their exact distance is no smaller.
void CollisionValidator::Impl::check(const Eigen::Isometry3d& world_T_chassis, const JointVector& q,
                                     const std::array<double, 3>& below, bool per_link, Scratch& scratch,
                                     CollisionReport& report) const {
  report.collision = false;
  report.pairs.clear();
  report.links.clear();
  report.part_clearance.fill(std::numeric_limits<double>::infinity());
  model.link_poses(world_T_chassis, q, scratch.data);
  std::vector<int>& link_row = scratch.link_row;
  link_row.assign(model.link_count(), -1);

  struct DistanceQuery {
    double best;
    const Object* nearest = nullptr;
  };
  struct CollisionQuery {
    const Object* robot = nullptr;
    std::vector<std::pair<const Object*, double>> hits;
  };
  for (std::size_t k = 0; k < robot_shapes.size(); ++k) {
    const RobotShape& shape = robot_shapes[k];
    Object& object = *scratch.objects[k];
    object.setTransform(to_fcl(scratch.data.link_poses[shape.link] * shape.link_T_shape));
    object.computeAABB();
    DistanceQuery dq{below[static_cast<int>(parts[shape.link])]};
    const_cast<fcl::DynamicAABBTreeCollisionManagerd&>(manager).distance(
        &object, &dq, [](Object* a, Object* b, void* user, double& dist) {
          auto* query = static_cast<DistanceQuery*>(user);
          dist = query->best;
          if (a->getAABB().distance(b->getAABB()) >= query->best) return false;
          fcl::DistanceRequestd request;
          // FCL 0.7's libccd GJK returned 0.346 m for two boxes 0.2 m apart (a track and a wall, test
          // BoxLinkSeparatedTouchingPenetrating); its own GJK gets them right.
          request.gjk_solver_type = fcl::GST_INDEP;
          fcl::DistanceResultd result;
          fcl::distance(a, b, request, result);
          const Object* obstacle = a->getUserData() != nullptr ? a : b;
          const double d = std::max(0.0, result.min_distance);
          if (d < query->best) {
            query->best = d;
            query->nearest = obstacle;
          }
          dist = query->best;
          return query->best <= 0.0;  // stop: nothing is nearer than contact
        });
    if (dq.best <= 0.0) {
      CollisionQuery cq;
      cq.robot = &object;
      const_cast<fcl::DynamicAABBTreeCollisionManagerd&>(manager).collide(
          &object, &cq, [](Object* a, Object* b, void* user) {
            auto* query = static_cast<CollisionQuery*>(user);
            fcl::CollisionRequestd request(1, true);
            request.gjk_solver_type = fcl::GST_INDEP;
            fcl::CollisionResultd result;
            if (fcl::collide(a, b, request, result) > 0) {
              const Object* obstacle = a->getUserData() != nullptr ? a : b;
              query->hits.emplace_back(obstacle, result.getContact(0).penetration_depth);
            }
            return false;  // keep going: report every obstacle in contact
          });
      for (const auto& [obstacle, depth] : cq.hits) {
        report.pairs.push_back({model.links()[shape.link].name, obstacle_name(obstacle), depth});
      }
      report.collision = report.collision || !cq.hits.empty();
    }
    double& part = report.part_clearance[static_cast<int>(parts[shape.link])];
    part = std::min(part, dq.best);
    if (!per_link) continue;
    int& row = link_row[shape.link];
    if (row < 0) {
      row = static_cast<int>(report.links.size());
      report.links.push_back(
          {model.links()[shape.link].name, parts[shape.link], std::numeric_limits<double>::infinity(), ""});
    }
    LinkClearance& lc = report.links[row];
    if (dq.best < lc.distance) {
      lc.distance = dq.best;
      lc.nearest_obstacle = dq.nearest != nullptr ? obstacle_name(dq.nearest) : "";
    }
  }
}

std::vector<CollisionReport> CollisionValidator::check_states(const std::vector<Eigen::Isometry3d>& chassis,
                                                              const std::vector<JointVector>& q,
                                                              const std::array<double, 3>& below) const {
  std::vector<CollisionReport> reports(chassis.size());
  constexpr int kStretch = 32;
  parallel_chunks(static_cast<int>(chassis.size()), kStretch, [&](int begin, int end) {
    Impl::Scratch scratch = impl_->make_scratch();
    for (int i = begin; i < end; ++i) impl_->check(chassis[i], q[i], below, false, scratch, reports[i]);
  });
  return reports;
}

const Clearances& CollisionValidator::clearances() const {
  return impl_->clearances;
}

const RobotModel& CollisionValidator::model() const {
  return impl_->model;
}

PathValidation CollisionValidator::validate(const Path& path) const {
  std::vector<Eigen::Isometry3d> chassis;
  std::vector<JointVector> q;
  chassis.reserve(path.size());
  q.reserve(path.size());
  for (const Waypoint& w : path) {
    chassis.push_back(to_isometry(w.base));
    q.push_back(w.q);
  }
  return validate_states(chassis, q);
}

PathValidation CollisionValidator::validate_states(const std::vector<Eigen::Isometry3d>& chassis,
                                                   const std::vector<JointVector>& q) const {
  // Stretches of the path on the cores, each validated exactly (below), then merged in path order: the same
  // result as one pass, whatever the number of threads.
  const int count = static_cast<int>(chassis.size());
  constexpr int kStretch = 32;  // waypoints per task: a task costs a few microseconds to start
  std::vector<PathValidation> parts(static_cast<std::size_t>(std::max(1, chunk_count(count, kStretch))));
  parallel_chunks(count, kStretch, [&](int begin, int end) {
    parts[static_cast<std::size_t>(begin / kStretch)] = impl_->validate_range(chassis, q, begin, end);
  });
  if (count == 0) parts[0] = impl_->validate_range(chassis, q, 0, 0);
  PathValidation& v = parts[0];
  for (std::size_t k = 1; k < parts.size(); ++k) {
    const PathValidation& later = parts[k];
    v.collision_free = v.collision_free && later.collision_free;
    v.clearances_respected = v.clearances_respected && later.clearances_respected;
    if (v.first_violation < 0) {
      v.first_violation = later.first_violation;
      v.first_violation_reason = later.first_violation_reason;
    }
    if (v.first_collision < 0) {
      v.first_collision = later.first_collision;
      v.first_collision_reason = later.first_collision_reason;
    }
    for (int part = 0; part < 3; ++part) {
      if (later.min_clearance[part] < v.min_clearance[part]) {  // a tie keeps the earlier waypoint
        v.min_clearance[part] = later.min_clearance[part];
        v.min_clearance_at[part] = later.min_clearance_at[part];
      }
    }
  }
  return std::move(v);
}

PathValidation CollisionValidator::Impl::validate_range(const std::vector<Eigen::Isometry3d>& chassis,
                                                        const std::vector<JointVector>& q, int begin,
                                                        int end) const {
  PathValidation v;
  v.min_clearance.fill(std::numeric_limits<double>::infinity());
  v.min_clearance_at.fill(-1);
  const double required[3] = {clearances.base, clearances.arm, clearances.end_effector};
  Scratch scratch = make_scratch();
  CollisionReport r;
  for (int i = begin; i < end; ++i) {
    // A part's distance matters only below its minimum so far and its clearance (it can lower the minimum
    // or break the clearance); above both, "at least that" gives the same validation, with most of the
    // narrowphase skipped. The floor keeps contact detectable once a minimum and a clearance are both 0.
    std::array<double, 3> below;
    for (int part = 0; part < 3; ++part)
      below[part] = std::max({v.min_clearance[part], required[part], 1e-9});
    check(chassis[i], q[i], below, false, scratch, r);
    std::string reason;
    if (r.collision) {
      v.collision_free = false;
      reason = "collision: " + r.pairs.front().link + " with " + r.pairs.front().obstacle;
      if (v.first_collision < 0) {
        v.first_collision = i;
        v.first_collision_reason = reason;
      }
    }
    for (int part = 0; part < 3; ++part) {
      if (r.part_clearance[part] < v.min_clearance[part]) {
        v.min_clearance[part] = r.part_clearance[part];
        v.min_clearance_at[part] = i;
      }
      if (r.part_clearance[part] < required[part]) {
        v.clearances_respected = false;
        if (reason.empty()) {
          reason = std::string(body_part_name(static_cast<BodyPart>(part))) + " clearance " +
                   std::to_string(r.part_clearance[part]) + " m below " + std::to_string(required[part]) +
                   " m";
        }
      }
    }
    if (!reason.empty() && v.first_violation < 0) {
      v.first_violation = i;
      v.first_violation_reason = reason;
    }
  }
  return v;
}

}  // namespace emma
