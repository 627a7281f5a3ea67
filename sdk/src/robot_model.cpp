// RobotModel's kinematics: FK and the geometric Jacobian of the arm chain, the poses of every link, with
// the chain's joint axes classified at load (urdf_reader.cpp) so rotations about coordinate axes touch two
// columns.
#include "emma/sdk/robot_model.hpp"

#include <cmath>
#include <limits>

#include "emma/sdk/math/sin_cos.hpp"

namespace emma {
namespace {

// Motion of a joint about/along its axis by `value` (rad or m).
Eigen::Isometry3d joint_motion(const JointInfo& j, double value) {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  if (j.type == JointType::kPrismatic) {
    m.translation() = j.axis * value;
  } else if (j.type != JointType::kFixed) {
    m.linear() = Eigen::AngleAxisd(value, j.axis).toRotationMatrix();
  }
  return m;
}

// r <- r * Rot(axis_k, angle) for a coordinate axis: only two columns change.
inline void rotate_columns(Eigen::Matrix3d& r, int a, int b, double c, double s) {
  const Eigen::Vector3d ca = r.col(a);
  const Eigen::Vector3d cb = r.col(b);
  r.col(a) = c * ca + s * cb;
  r.col(b) = c * cb - s * ca;
}

// r <- r * m, written out: Eigen's generic 3x3 product costs about twice the instructions here.
inline void post_multiply(Eigen::Matrix3d& r, const Eigen::Matrix3d& m) {
  const Eigen::Vector3d c0 = r.col(0), c1 = r.col(1), c2 = r.col(2);
  r.col(0) = c0 * m(0, 0) + c1 * m(1, 0) + c2 * m(2, 0);
  r.col(1) = c0 * m(0, 1) + c1 * m(1, 1) + c2 * m(2, 1);
  r.col(2) = c0 * m(0, 2) + c1 * m(1, 2) + c2 * m(2, 2);
}

// The angle whose sine and cosine rotate_about takes: negated about a negative coordinate axis.
inline double signed_angle(int axis_kind, double angle) {
  return axis_kind >= 3 && axis_kind < 6 ? -angle : angle;
}

// r <- r * Rot(axis, angle), axis_kind from classify_axis; c and s are the cosine and sine of
// signed_angle(axis_kind, angle).
inline void rotate_about(Eigen::Matrix3d& r, int axis_kind, const Eigen::Vector3d& axis, double angle, double c,
                         double s) {
  switch (axis_kind % 3 + (axis_kind == 6 ? 3 : 0)) {
    case 0:
      rotate_columns(r, 1, 2, c, s);
      break;  // about x
    case 1:
      rotate_columns(r, 2, 0, c, s);
      break;  // about y
    case 2:
      rotate_columns(r, 0, 1, c, s);
      break;  // about z
    default:
      r = r * Eigen::AngleAxisd(angle, axis).toRotationMatrix();
      break;
  }
}

}  // namespace

int RobotModel::link_index(const std::string& name) const noexcept {
  for (int i = 0; i < link_count(); ++i) {
    if (links_[i].name == name) return i;
  }
  return -1;
}

double RobotModel::total_mass() const noexcept {
  double sum = 0.0;
  for (const auto& l : links_) sum += l.mass;
  return sum;
}

int RobotModel::first_limit_violation(const JointVector& q) const noexcept {
  for (int i = 0; i < dof(); ++i) {
    if (!(q[i] >= lower_[i] && q[i] <= upper_[i])) return i;
  }
  return -1;
}

template <bool kWithJacobian>
void RobotModel::chain_fk(const JointVector& q, Eigen::Matrix3d& r_out, Eigen::Vector3d& p_out,
                          Jacobian* jacobian) const noexcept {
  const int n = dof();
  // Locals, not the output references: the compiler may then keep them in registers (an output could alias
  // the segment data as far as it knows).
  Eigen::Matrix3d r;
  Eigen::Vector3d p;
  Eigen::Matrix<double, 3, kMaxDof> axes;
  Eigen::Matrix<double, 3, kMaxDof> origins;
  // All trig first, in a loop of its own that the compiler can vectorise.
  double sines[kMaxDof];
  double cosines[kMaxDof];
  for (int k = 0; k < n; ++k) {
    sin_cos(signed_angle(segments_[k].axis_kind, q[k]), sines[k], cosines[k]);
  }
  r.setIdentity();
  p.setZero();
  for (int k = 0; k < n; ++k) {
    const Segment& s = segments_[k];
    p += r * s.pre_translation;
    post_multiply(r, s.pre_rotation);
    if constexpr (kWithJacobian) {
      axes.col(k).noalias() = r * s.axis;
      origins.col(k) = p;
    }
    if (s.prismatic) {
      p.noalias() += r * (s.axis * q[k]);
      continue;
    }
    rotate_about(r, s.axis_kind, s.axis, q[k], cosines[k], sines[k]);
  }
  p.noalias() += r * tip_translation_;
  r = r * tip_rotation_;
  r_out = r;
  p_out = p;
  if constexpr (kWithJacobian) {
    jacobian->resize(6, n);
    for (int k = 0; k < n; ++k) {
      if (segments_[k].prismatic) {
        jacobian->col(k) << axes.col(k), Eigen::Vector3d::Zero();
      } else {
        jacobian->col(k) << axes.col(k).cross(p - origins.col(k)), axes.col(k);
      }
    }
  }
}

Eigen::Isometry3d RobotModel::fk(const JointVector& q) const noexcept {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d r;
  Eigen::Vector3d p;
  chain_fk<false>(q, r, p, nullptr);
  t.linear() = r;
  t.translation() = p;
  return t;
}

void RobotModel::fk_jacobian(const JointVector& q, Eigen::Isometry3d& ee, Jacobian& jacobian,
                             JacobianFrame frame) const noexcept {
  Eigen::Matrix3d r;
  Eigen::Vector3d p;
  chain_fk<true>(q, r, p, &jacobian);
  ee.setIdentity();
  ee.linear() = r;
  ee.translation() = p;
  if (frame == JacobianFrame::kChassis) {
    const Eigen::Matrix3d& m = chassis_T_arm_base_.linear();
    jacobian.topRows<3>() = m * jacobian.topRows<3>();
    jacobian.bottomRows<3>() = m * jacobian.bottomRows<3>();
  }
}

Jacobian RobotModel::jacobian(const JointVector& q, JacobianFrame frame) const noexcept {
  Eigen::Isometry3d ee;
  Jacobian j;
  fk_jacobian(q, ee, j, frame);
  return j;
}

Jacobian RobotModel::jacobian_world(const Eigen::Isometry3d& world_T_chassis,
                                    const JointVector& q) const noexcept {
  Jacobian j = jacobian(q, JacobianFrame::kArmBase);
  const Eigen::Matrix3d r = world_T_chassis.linear() * chassis_T_arm_base_.linear();
  j.topRows<3>() = r * j.topRows<3>();
  j.bottomRows<3>() = r * j.bottomRows<3>();
  return j;
}

Eigen::Isometry3d RobotModel::ee_pose_world(const Eigen::Isometry3d& world_T_chassis,
                                            const JointVector& q) const noexcept {
  return world_T_chassis * chassis_T_arm_base_ * fk(q);
}

RobotData RobotModel::make_data() const {
  RobotData d;
  d.link_poses.assign(links_.size(), Eigen::Isometry3d::Identity());
  return d;
}

void RobotModel::link_poses(const Eigen::Isometry3d& world_T_chassis, const JointVector& q,
                            RobotData& data) const noexcept {
  const Eigen::Isometry3d world_T_root = world_T_chassis * root_T_chassis_.inverse();
  // Rotation and translation apart, with the chain joints' axis kinds: the generic Isometry products (4 x 4
  // affine) and angle-axis conversions cost twice as much, and every envelope sample and FCL check calls this.
  for (int l = 0; l < link_count(); ++l) {  // parents precede children
    const LinkInfo& link = links_[l];
    Eigen::Isometry3d& out = data.link_poses[l];
    if (link.parent_link < 0) {
      out = world_T_root;
      continue;
    }
    const JointInfo& j = tree_joints_[link.parent_joint];
    const Eigen::Isometry3d& parent = data.link_poses[link.parent_link];
    Eigen::Matrix3d r = parent.linear();
    Eigen::Vector3d p = parent.translation() + r * j.origin.translation();
    post_multiply(r, j.origin.linear());
    if (link.chain_joint >= 0) {  // joints off the chain are held at 0
      const Segment& s = segments_[link.chain_joint];
      const double value = q[link.chain_joint];
      if (s.prismatic) {
        p += r * (s.axis * value);
      } else {
        double sn = 0.0, c = 1.0;
        sin_cos(signed_angle(s.axis_kind, value), sn, c);
        rotate_about(r, s.axis_kind, s.axis, value, c, sn);
      }
    }
    out.linear() = r;
    out.translation() = p;
    out.makeAffine();
  }
}

Eigen::Isometry3d RobotModel::link_pose(int link, const JointVector& q) const noexcept {
  Eigen::Isometry3d root_T_link = Eigen::Isometry3d::Identity();
  for (int l = link; l >= 0 && links_[l].parent_link >= 0; l = links_[l].parent_link) {
    const JointInfo& j = tree_joints_[links_[l].parent_joint];
    const double value = links_[l].chain_joint >= 0 ? q[links_[l].chain_joint] : 0.0;
    root_T_link = j.origin * joint_motion(j, value) * root_T_link;
  }
  return root_T_chassis_.inverse() * root_T_link;
}

}  // namespace emma
