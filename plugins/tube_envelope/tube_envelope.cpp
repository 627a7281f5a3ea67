// Plugin tube_envelope (CollisionEnvelope): the robot as tubes around its centre line (paper Sec. III-B,
// Fig. 4). m points spaced evenly by arc length along the polyline through the centre-line links (base -
// shoulder - elbow - wrist - EE), each with the radius of its segment; the tool as EE points from the EE link
// to the URDF's tool tip link (one point at the EE link without one); points around the chassis footprint;
// and the elbow midline n_k. README.md beside this file: the parameters.
#include <cmath>
#include <stdexcept>

#include "emma/collision_envelope.hpp"
#include "emma/param_spec.hpp"
#include "emma/plugin_export.hpp"
#include "emma/sdk/robot_model.hpp"

namespace emma {
namespace {

const ParamSpec kParams[] = {
    string_list_param("centre_line", "[arm_base_link, upper_arm_link, forearm_link, wrist_1_link, tool0]",
                      "links whose origins the centre line runs through, base to EE"),
    string_param("elbow_link", "forearm_link",
                 "the centre-line link at the elbow (apex of the base-elbow-EE triangle)"),
    int_param("points", "12", "", "m: arm points along the centre line, ends included").range(2, 256),
    vector_param("radii", "[0.09, 0.07, 0.06, 0.05]", "m",
                 "tube radius of each centre-line segment (one fewer than centre_line)")
        .range(0.0, 2.0),
    real_param("ee_radius", "0.05", "m", "radius of each EE point (gripper, tool)").range(0.0, 1.0),
    string_param(
        "tool_tip", "tool0",
        "link at the tool's far end (a gripper's fingertips); the EE link itself: one EE point there"),
    int_param(
        "tool_points", "6", "",
        "EE points from the EE link to tool_tip, ends included (spaced closer than ee_radius to cover it)")
        .range(2, 64),
    vector_param("footprint", "[1.1, 0.88]", "m",
                 "chassis footprint length (x) and width (y), centred on the chassis frame")
        .range(0.0, 20.0)
        .size(2),
    real_param("footprint_height", "0.15", "m", "height of the footprint points above the chassis frame")
        .range(-5.0, 5.0),
    int_param("footprint_points_per_side", "4", "", "points on each side of the footprint").range(1, 64),
    real_param("footprint_radius", "0.15", "m", "radius of each footprint point").range(0.0, 2.0),
};

struct TubeWorkspace final : Workspace {
  RobotData data;
};

class TubeEnvelope final : public CollisionEnvelope {
 public:
  explicit TubeEnvelope(const PluginContext& c) : model_(c.robot()) {
    if (model_ == nullptr)
      throw std::runtime_error("tube_envelope needs the robot model (load it through a manifest)");
    const ParameterSet& p = c.parameters();
    for (const std::string& name : p.get_strings("centre_line")) {
      const int index = model_->link_index(name);
      if (index < 0) throw std::runtime_error("centre_line link '" + name + "' is not in the URDF");
      centre_line_.push_back(index);
    }
    if (centre_line_.size() < 2) throw std::runtime_error("centre_line needs at least two links");
    elbow_ = model_->link_index(p.get_string("elbow_link"));
    if (elbow_ < 0)
      throw std::runtime_error("elbow_link '" + p.get_string("elbow_link") + "' is not in the URDF");
    radii_ = p.get_vector("radii");
    if (radii_.size() != centre_line_.size() - 1) {
      throw std::runtime_error("radii has " + std::to_string(radii_.size()) + " values; centre_line has " +
                               std::to_string(centre_line_.size() - 1) + " segments");
    }
    arm_points_ = static_cast<int>(p.get_int("points"));
    ee_radius_ = p.get_double("ee_radius");
    tool_tip_ = model_->link_index(p.get_string("tool_tip"));
    if (tool_tip_ < 0)
      throw std::runtime_error("tool_tip link '" + p.get_string("tool_tip") + "' is not in the URDF");
    tool_points_ = tool_tip_ == model_->ee_link() ? 1 : static_cast<int>(p.get_int("tool_points"));
    const std::vector<double>& footprint = p.get_vector("footprint");
    const int per_side = static_cast<int>(p.get_int("footprint_points_per_side"));
    const double height = p.get_double("footprint_height");
    // Points evenly around the rectangle's perimeter, chassis frame, starting at the front-left corner.
    const double hx = footprint[0] / 2, hy = footprint[1] / 2;
    const Eigen::Vector3d corners[4] = {
        {hx, hy, height}, {-hx, hy, height}, {-hx, -hy, height}, {hx, -hy, height}};
    for (int side = 0; side < 4; ++side) {
      for (int k = 0; k < per_side; ++k) {
        const double t = static_cast<double>(k) / per_side;
        footprint_.push_back((1 - t) * corners[side] + t * corners[(side + 1) % 4]);
      }
    }
    footprint_radius_ = p.get_double("footprint_radius");
  }

  int point_capacity() const noexcept override {
    return arm_points_ + tool_points_ + static_cast<int>(footprint_.size());
  }

  std::unique_ptr<Workspace> make_workspace() const override {
    auto ws = std::make_unique<TubeWorkspace>();
    ws->data = model_->make_data();
    return ws;
  }

  Status sample(const Eigen::Isometry3d& world_T_chassis, const JointVector& q, EnvelopeSample& out,
                Workspace& workspace) const noexcept override {
    out.count = 0;
    if (out.points == nullptr || q.size() != model_->dof() || !q.allFinite() ||
        !world_T_chassis.matrix().allFinite()) {
      return Status::kInvalidInput;
    }
    auto& ws = static_cast<TubeWorkspace&>(workspace);
    model_->link_poses(world_T_chassis, q, ws.data);
    const auto vertex = [&](std::size_t k) -> Eigen::Vector3d {
      return ws.data.link_poses[centre_line_[k]].translation();
    };
    // Arm points by arc length along the centre line.
    double length = 0.0;
    for (std::size_t k = 0; k + 1 < centre_line_.size(); ++k) length += (vertex(k + 1) - vertex(k)).norm();
    std::size_t segment = 0;
    double segment_start = 0.0;
    for (int j = 0; j < arm_points_; ++j) {
      const double s = length * j / (arm_points_ - 1);
      double segment_length = (vertex(segment + 1) - vertex(segment)).norm();
      while (segment + 2 < centre_line_.size() && s > segment_start + segment_length) {
        segment_start += segment_length;
        ++segment;
        segment_length = (vertex(segment + 1) - vertex(segment)).norm();
      }
      const double t = segment_length > 0.0 ? std::min(1.0, (s - segment_start) / segment_length) : 0.0;
      EnvelopePoint& p = out.points[out.count++];
      p.position = (1 - t) * vertex(segment) + t * vertex(segment + 1);
      p.radius = radii_[segment];
      p.part = BodyPart::kArm;
    }
    const Eigen::Vector3d ee_position = ws.data.link_poses[model_->ee_link()].translation();
    const Eigen::Vector3d tip = ws.data.link_poses[tool_tip_].translation();
    for (int j = 0; j < tool_points_; ++j) {
      const double t = tool_points_ > 1 ? static_cast<double>(j) / (tool_points_ - 1) : 0.0;
      EnvelopePoint& p = out.points[out.count++];
      p.position = (1 - t) * ee_position + t * tip;
      p.radius = ee_radius_;
      p.part = BodyPart::kEndEffector;
    }
    for (const Eigen::Vector3d& f : footprint_) {
      EnvelopePoint& p = out.points[out.count++];
      p.position = world_T_chassis * f;
      p.radius = footprint_radius_;
      p.part = BodyPart::kBase;
    }
    // Fig. 4: n_k from the midpoint of base and EE towards the elbow.
    out.midline_origin = 0.5 * (vertex(0) + ee_position);
    const Eigen::Vector3d towards_elbow = ws.data.link_poses[elbow_].translation() - out.midline_origin;
    const double norm = towards_elbow.norm();
    out.elbow_midline = norm > 1e-12 ? Eigen::Vector3d(towards_elbow / norm) : Eigen::Vector3d::Zero();
    return Status::kOk;
  }

 private:
  const RobotModel* model_;
  std::vector<int> centre_line_;
  int elbow_ = -1;
  std::vector<double> radii_;
  int arm_points_ = 0;
  double ee_radius_ = 0.0;
  int tool_tip_ = -1;  // link index
  int tool_points_ = 1;
  std::vector<Eigen::Vector3d> footprint_;  // chassis frame
  double footprint_radius_ = 0.0;
};

const PluginDescriptor kPlugins[] = {describe<TubeEnvelope>(
    "tube_envelope",
    "tubes along the base-shoulder-elbow-wrist-EE centre line, EE points along the tool, the "
    "chassis footprint, and the elbow midline n_k (Fig. 4)",
    kParams)};

}  // namespace
}  // namespace emma

EMMA_PLUGIN_LIBRARY("0.1.0", emma::kPlugins)
