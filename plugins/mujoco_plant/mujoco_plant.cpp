// Plugin mujoco_plant (Plant): the same robot as tracked_plant, its dynamics simulated by MuJoCo 2.2 from an
// MJCF written at load from the robot's URDF model and the scenario's world (mjcf_writer.hpp): the hull's x,
// y, yaw prescribed by tracked_plant's drive on heavy planar joints, heave, pitch and roll on a compliant
// foundation (track_support.hpp), the arm's shaped speed commands tracked by torque-limited servos
//     tau = kp (q_ref - q) + kd (qdot_ref - qdot) + bias(q, qdot),
// and tracked_plant's sensors and Plant plumbing (plugins/common). README.md beside this file says what is
// modelled and why, and lists the parameters.
//
// One mjModel per instance (immutable after construction), copied with an mjData into each workspace (a
// run's own, whose contact switch step() sets): step() allocates nothing and touches no global state.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "contact_gate.hpp"
#include "emma/plugin_common/simulated_plant.hpp"
#include "emma/plugin_export.hpp"
#include "emma/sdk/world.hpp"
#include "mjcf_writer.hpp"
#include "mujoco_model.hpp"
#include "mujoco_plant_params.hpp"
#include "track_support.hpp"

namespace emma {
namespace {

using mujoco_plant::DataPtr;
using mujoco_plant::ModelPtr;

class MujocoWorkspace final : public SimulatedPlantWorkspace {
 public:
  ModelPtr model;  // the instance's, copied: step() switches its contact detection on and off
  DataPtr data;
  JointVector q_ref, qdot_ref;  // the servos' references
  std::vector<double> depth;    // each support point's depth in the ground at the last step
};

class MujocoPlant final : public SimulatedPlant {
 public:
  explicit MujocoPlant(const PluginContext& c) : SimulatedPlant(c, "mujoco_plant") {
    const ParameterSet& p = c.parameters();
    const int n = robot_->dof();
    const mujoco_plant::MjcfSettings settings = mujoco_plant::mjcf_settings(p, *robot_, dt_);
    model_ = mujoco_plant::compile_model(mujoco_plant::write_mjcf(*robot_, c.world(), settings), c.world());
    for (int i = 0; i < n; ++i) {
      const int joint = mujoco_plant::require_id(*model_, mjOBJ_JOINT, robot_->chain_joints()[i].name);
      qpos_[i] = model_->jnt_qposadr[joint];
      dof_[i] = model_->jnt_dofadr[joint];
    }
    for (int k = 0; k < 6; ++k)  // the writer puts the chassis joints first
      if (model_->jnt_qposadr[mujoco_plant::require_id(*model_, mjOBJ_JOINT, mujoco_plant::kBaseJoints[k])] !=
          k)
        throw std::runtime_error("mujoco_plant: the chassis joints are not the model's first");
    if (settings.slosh_mass > 0.0)
      slosh_joint_ = mujoco_plant::require_id(*model_, mjOBJ_JOINT, mujoco_plant::kSloshJoints[0]);
    stiffness_ = settings.stiffness;
    damping_ = settings.damping;
    slosh_damping_ = settings.slosh_damping;
    for (int i = 0; i < n; ++i) {
      torque_limit_[i] = settings.torque_limit[i] > 0.0 ? settings.torque_limit[i] : HUGE_VAL;
      // The reference runs at most this far ahead of the joint: the error that saturates the torque (no
      // wind-up while the servo is at its limit).
      lead_limit_[i] = settings.torque_limit[i] > 0.0 ? settings.torque_limit[i] / stiffness_[i] : HUGE_VAL;
    }
    settle_steps_ = whole_steps(p.get_double("settle_time"), dt_);
    feedforward_ = p.get_bool("gravity_compensation");
    const Terrain* terrain =
        c.world() != nullptr && !c.world()->terrain.empty() ? &c.world()->terrain : nullptr;
    double mass = 0.0;  // the whole robot's, payload included
    for (int b = 0; b < model_->nbody; ++b) mass += model_->body_mass[b];
    gate_.emplace(*model_, c.world(), 0.05);  // 5 cm: the arm moves a few mm in a step
    support_.emplace(static_cast<int>(p.get_int("support_points")), drive_.footprint_length(),
                     drive_.half_gauge(), mass, p.get_double("ground_frequency"),
                     p.get_double("ground_damping_ratio"), terrain);
  }

  std::unique_ptr<Workspace> make_workspace(std::uint64_t seed) const override {
    auto ws = std::make_unique<MujocoWorkspace>();
    const PlantState initial = prepare(*ws, seed);
    ws->model.reset(mj_copyModel(nullptr, model_.get()));
    if (ws->model) ws->data.reset(mj_makeData(ws->model.get()));
    if (!ws->data) throw std::runtime_error("mujoco_plant: MuJoCo could not allocate its data");
    ws->depth.assign(support_->points(), 0.0);
    if (reset(initial, *ws) != Status::kOk)
      throw std::runtime_error("mujoco_plant: the model does not settle");
    return ws;
  }

  Status reset(const PlantState& initial, Workspace& workspace) const noexcept override {
    auto& ws = static_cast<MujocoWorkspace&>(workspace);
    const int n = robot_->dof();
    if (!valid(initial)) return Status::kInvalidInput;
    mjData* d = ws.data.get();
    mjModel* m = ws.model.get();
    mj_resetData(m, d);
    start_drive(ws, initial.world_T_chassis);
    d->qpos[0] = ws.drive.x;
    d->qpos[1] = ws.drive.y;
    d->qpos[2] = ws.drive.yaw;
    d->qpos[3] = support_->highest_ground(ws.drive.x, ws.drive.y, ws.drive.yaw);
    ws.q = initial.q.cwiseMax(robot_->lower_limits()).cwiseMin(robot_->upper_limits());
    for (int i = 0; i < n; ++i) d->qpos[qpos_[i]] = ws.q[i];
    ws.q_ref = ws.q;
    ws.qdot_ref = JointVector::Zero(n);
    ws.commands.fill(JointVector::Zero(n));
    // The hull settles onto the ground with the arm held (the start is at rest: the initial velocities
    // are not taken), then the clock starts.
    m->opt.disableflags &= ~mjDSBL_CONTACT;
    mj_forward(m, d);
    hang_slosh(d);
    mj_forward(m, d);
    const JointVector zero = JointVector::Zero(n);
    support_->depths(d->qpos, ws.depth.data());
    for (std::size_t k = 0; k < settle_steps_; ++k) {
      d->qvel[0] = d->qvel[1] = d->qvel[2] = 0.0;
      support_->forces(d->qpos, dt_, Eigen::Vector3d::Zero(), ws.depth.data(), d->qfrc_applied + 3);
      set_servos(d, ws.q_ref, zero);
      mj_step(m, d);
      d->qpos[0] = ws.drive.x;
      d->qpos[1] = ws.drive.y;
      d->qpos[2] = ws.drive.yaw;
    }
    d->qvel[0] = d->qvel[1] = d->qvel[2] = 0.0;
    if (!healthy(ws)) return Status::kDiverged;
    read_state(ws);
    start_clock(ws, initial.t);
    return Status::kOk;
  }

  Status step(const PlantCommand& command, Workspace& workspace) const noexcept override {
    auto& ws = static_cast<MujocoWorkspace&>(workspace);
    const int n = robot_->dof();
    if (!valid(command)) return Status::kInvalidInput;
    mjData* d = ws.data.get();

    // The chassis: the drive model's next x, y, yaw on the hull's present tilt, reached in one step by the
    // planar joints' acceleration (their armature dwarfs every other force on them), then set exactly.
    const double x = d->qpos[0], y = d->qpos[1], yaw = d->qpos[2];
    drive_.step(ws.drive, command.v, command.omega, d->qpos[5], d->qpos[4]);
    const double target[3] = {ws.drive.x, ws.drive.y, ws.drive.yaw};
    const double now[3] = {x, y, yaw};
    for (int k = 0; k < 3; ++k) {
      const double velocity = (target[k] - now[k]) / dt_;
      d->qfrc_applied[k] = model_->dof_armature[k] * (velocity - d->qvel[k]) / dt_;
    }

    Eigen::Vector3d raise = Eigen::Vector3d::Zero();  // heave, roll, pitch
    vibration_.offsets(ws.vibration, ws.drive, raise[0], raise[1], raise[2]);
    support_->forces(d->qpos, dt_, raise, ws.depth.data(), d->qfrc_applied + 3);

    // The arm: the delayed command shaped into the servos' reference speed, integrated into their reference.
    ws.commands.push(command.qdot);
    const JointVector& delayed = ws.commands.oldest();
    for (int i = 0; i < n; ++i) {
      ws.qdot_ref[i] = servo_.next(i, ws.qdot_ref[i], delayed[i]);
      const double q = d->qpos[qpos_[i]];
      ws.q_ref[i] = std::clamp(ws.q_ref[i] + ws.qdot_ref[i] * dt_, q - lead_limit_[i], q + lead_limit_[i]);
      ws.q_ref[i] = std::clamp(ws.q_ref[i], robot_->lower_limits()[i], robot_->upper_limits()[i]);
    }
    set_servos(d, ws.q_ref, ws.qdot_ref);
    mjModel* m = ws.model.get();
    if (gate_->near(*m, *d))
      m->opt.disableflags &= ~mjDSBL_CONTACT;
    else
      m->opt.disableflags |= mjDSBL_CONTACT;
    mj_step(m, d);
    for (int k = 0; k < 3; ++k) {
      d->qpos[k] = target[k];
      d->qvel[k] = (target[k] - now[k]) / dt_;
    }
    if (!healthy(ws)) return Status::kDiverged;

    const Eigen::Isometry3d previous = ws.pose;
    read_state(ws);
    finish_step(ws, previous);
    return Status::kOk;
  }

 private:

  // The servo law tau = kp (q_ref - q) + kd' (qdot_ref - qdot) + bias within the torque limit, as joint
  // forces. kd' = kd / (1 + dt kd / M_ii), M_ii the joint's inertia (armature included) at the last step,
  // damps each joint as implicit Euler would (exactly so for one joint alone): explicitly, kd dt / M_ii > 2
  // is unstable (the UR10e's 500 N m s/rad on a 0.1 kg m^2 wrist). The bias (gravity and velocity
  // products) is the last step's, as MuJoCo computes it at the start of a step: 1 ms old. The slosh
  // pendulum's damping likewise.
  void set_servos(mjData* d, const JointVector& q_ref, const JointVector& qdot_ref) const noexcept {
    for (int i = 0; i < robot_->dof(); ++i) {
      const double q = d->qpos[qpos_[i]], qdot = d->qvel[dof_[i]];
      const double inertia = d->qM[model_->dof_Madr[dof_[i]]];
      const double damping = damping_[i] / (1.0 + dt_ * damping_[i] / inertia);
      const double bias = feedforward_ ? d->qfrc_bias[dof_[i]] : 0.0;
      const double tau = stiffness_[i] * (q_ref[i] - q) + damping * (qdot_ref[i] - qdot) + bias;
      d->qfrc_applied[dof_[i]] = std::clamp(tau, -torque_limit_[i], torque_limit_[i]);
    }
    if (slosh_joint_ >= 0)
      for (int k = 0; k < 2; ++k) {
        const int dof = model_->jnt_dofadr[slosh_joint_] + k;
        const double c = slosh_damping_ / (1.0 + dt_ * slosh_damping_ / d->qM[model_->dof_Madr[dof]]);
        d->qfrc_applied[dof] = -c * d->qvel[dof];
      }
  }

  // The slosh pendulum's hinges (x then y in the EE link's axes) turned so the bob hangs along gravity.
  void hang_slosh(mjData* d) const noexcept {
    if (slosh_joint_ < 0) return;
    const int pivot = model_->body_parentid[model_->jnt_bodyid[slosh_joint_]];
    Eigen::Matrix3d r;  // world_R_EE-link, MuJoCo's row-major xmat
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) r(a, b) = d->xmat[9 * pivot + 3 * a + b];
    const Eigen::Vector3d down = r.transpose() * Eigen::Vector3d(0.0, 0.0, -1.0);
    // Rx(a) Ry(b) (0, 0, -1) = (-sin b, sin a cos b, -cos a cos b).
    const int adr = model_->jnt_qposadr[slosh_joint_];
    d->qpos[adr] = std::atan2(down.y(), -down.z());
    d->qpos[adr + 1] = std::asin(std::clamp(-down.x(), -1.0, 1.0));
  }

  bool healthy(MujocoWorkspace& ws) const noexcept {
    const mjData* d = ws.data.get();
    for (int i = 0; i < model_->nq; ++i)
      if (!std::isfinite(d->qpos[i])) return false;
    // MuJoCo resets the data itself after a numerically bad step: seen in its warning count.
    return d->warning[mjWARN_BADQACC].number == 0 && d->warning[mjWARN_BADQPOS].number == 0 &&
           d->warning[mjWARN_BADQVEL].number == 0;
  }

  void read_state(MujocoWorkspace& ws) const noexcept {
    const mjData* d = ws.data.get();
    const int n = robot_->dof();
    ws.q.resize(n);
    ws.qdot.resize(n);
    for (int i = 0; i < n; ++i) {
      ws.q[i] = d->qpos[qpos_[i]];
      ws.qdot[i] = d->qvel[dof_[i]];
    }
    // The chassis joints compose as x, y, yaw, heave, pitch, roll about the chassis origin.
    ws.pose = make_pose(Eigen::Vector3d(d->qpos[0], d->qpos[1], d->qpos[3]),
                        Eigen::Vector3d(d->qpos[5], d->qpos[4], d->qpos[2]));
  }

  ModelPtr model_;
  std::optional<mujoco_plant::TrackSupport> support_;  // built once the model's mass is known
  std::optional<mujoco_plant::ContactGate> gate_;
  int qpos_[kMaxDof] = {}, dof_[kMaxDof] = {};
  int slosh_joint_ = -1;  // the first slosh hinge, -1 without a slosh pendulum
  std::vector<double> stiffness_, damping_;
  double slosh_damping_ = 0.0;
  double lead_limit_[kMaxDof] = {}, torque_limit_[kMaxDof] = {};
  std::size_t settle_steps_ = 0;
  bool feedforward_ = true;
};

const PluginDescriptor kPlugins[] = {describe<MujocoPlant>("mujoco_plant",
    "the tracked robot simulated by MuJoCo 2.2 (MJCF from the URDF and the world): the chassis prescribed by "
    "tracked_plant's drive and slip model, heave/pitch/roll from track contacts on the terrain, velocity "
    "servos with torque limits, a payload and a slosh pendulum, tracked_plant's sensors, at 1 kHz",
    mujoco_plant::kParams)};

}  // namespace
}  // namespace emma

EMMA_PLUGIN_LIBRARY("0.1.0", emma::kPlugins)
