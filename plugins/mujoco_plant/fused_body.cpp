#include "fused_body.hpp"

namespace emma::mujoco_plant {

FusedBody fuse(const RobotModel& model, int root) {
  FusedBody body;
  body.links.push_back({root, Eigen::Isometry3d::Identity()});
  for (std::size_t k = 0; k < body.links.size(); ++k) {  // breadth first over fixed joints
    const FusedLink parent = body.links[k];
    for (int child = 0; child < model.link_count(); ++child) {
      const LinkInfo& c = model.links()[child];
      if (c.parent_link != parent.link) continue;
      if (c.chain_joint >= 0)
        body.moving_children.push_back(child);
      else
        body.links.push_back({child, parent.body_T_link * model.tree_joints()[c.parent_joint].origin});
    }
  }
  // Mass, centre of mass, then the inertia about it: each link's tensor turned into the body's axes and
  // moved by the parallel-axis theorem.
  for (const FusedLink& f : body.links) {
    const LinkInfo& l = model.links()[f.link];
    body.mass += l.mass;
    body.com += l.mass * (f.body_T_link * l.inertial_origin.translation());
  }
  if (body.mass > 0.0) body.com /= body.mass;
  for (const FusedLink& f : body.links) {
    const LinkInfo& l = model.links()[f.link];
    const Eigen::Matrix3d r = f.body_T_link.linear() * l.inertial_origin.linear();
    const Eigen::Vector3d d = f.body_T_link * l.inertial_origin.translation() - body.com;
    body.inertia += r * l.inertia * r.transpose() +
                    l.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  return body;
}

}  // namespace emma::mujoco_plant
