#include "emma/kernel/planner.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "emma/collision_envelope.hpp"
#include "emma/constraint.hpp"
#include "emma/distance_field.hpp"
#include "emma/ik_solver.hpp"
#include "emma/kernel/path_problem.hpp"
#include "holistic_avoidance.hpp"
#include "path_timing.hpp"
#include "plan_checks.hpp"

namespace emma {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The first segment of a replan, from the robot (held) to the next waypoint, made one a tracked chassis can
// drive: unless held, that waypoint's base moves sideways onto the arc of constant curvature from the robot's
// pose to its own yaw (zero sideways offset), keeping its EE. Left sideways, it stays there wherever the
// optimiser finds no descent, and the chassis, unable to follow, drifts and replans from where it stood.
void drivable_first_segment(Path& path) {
  if (path.size() < 2 || (path[1].flags & kWaypointHeld)) return;
  const Pose2& robot = path[0].base;
  Pose2& next = path[1].base;
  const double yaw = mean_yaw(robot, next), c = std::cos(yaw), s = std::sin(yaw);
  const double forward = c * (next.x - robot.x) + s * (next.y - robot.y);
  next.x = robot.x + forward * c;
  next.y = robot.y + forward * s;
}

}  // namespace

struct Planner::Impl {
  const Robot& robot;
  const RobotModel& model;
  PlannerOptions options;
  const IkSolver* ik = nullptr;
  const CollisionEnvelope* envelope = nullptr;
  const DistanceField* field = nullptr;
  const Interpolator* interpolator = nullptr;
  std::unique_ptr<HolisticAvoidance> avoidance;  // Algorithm 1
  std::unique_ptr<CollisionValidator> validator;
  std::vector<CostTerm> terms;
  std::vector<std::pair<std::string, const Constraint*>> inequalities;

  Impl(const Robot& r, PlannerOptions o) : robot(r), model(r.model()), options(std::move(o)) {
    ik = robot.find<IkSolver>(options.ik);
    if (ik == nullptr)
      throw Error("planner: the manifest has no enabled ik_solver named '" + options.ik + "'");
    envelope = robot.find<CollisionEnvelope>(options.envelope);
    if (envelope == nullptr)
      throw Error("planner: the manifest has no enabled collision_envelope named '" + options.envelope + "'");
    // Without a world there is nothing to avoid: a field built from no world would call everything occupied.
    if (robot.world() != nullptr) field = robot.find<DistanceField>(options.field);
    interpolator = robot.find<Interpolator>(options.interpolator);
    avoidance =
        std::make_unique<HolisticAvoidance>(model, *ik, *envelope, field, robot.manifest().clearances);
    if (robot.world() != nullptr)
      validator = std::make_unique<CollisionValidator>(model, *robot.world(), robot.manifest().clearances);
    for (const LoadedPlugin& p : robot.plugins()) {
      if (p.instance == nullptr) continue;
      if (p.entry->kind == PluginKind::kCost)
        terms.push_back(CostTerm{static_cast<const Cost*>(&p.instance->get()), p.entry->instance,
                                 p.entry->weight.value_or(1.0)});
      if (p.entry->kind == PluginKind::kConstraint) {
        const auto* c = static_cast<const Constraint*>(&p.instance->get());
        if (c->sense() == ConstraintSense::kLessEqual) inequalities.emplace_back(p.entry->instance, c);
      }
    }
  }

  const Solver& solver(const PlanTask& task) const {
    const Solver* s = robot.find<Solver>(task.solver);
    if (s == nullptr)
      throw ConfigError(task.where, "task.solver",
                        "the robot's manifest has no enabled solver named '" + task.solver + "'");
    return *s;
  }

  SolverReport last_solve;  // the previous solve's report: a replan continues from its damping

  // How many waypoints from the start the problem needs: all, or up to the last free one (a replan's
  // re-join stretch) and the terms' stencil reach beyond it. The held waypoints further on cannot change
  // the solution, and leaving them out makes a replan's cost per step that of its stretch.
  std::size_t problem_extent(const Path& path) const {
    std::size_t last_free = 0;
    bool held = false;
    for (std::size_t i = 0; i < path.size(); ++i) {
      if (path[i].flags & kWaypointHeld)
        held = true;
      else
        last_free = i;
    }
    if (!held) return path.size();
    int reach = 0;
    for (const CostTerm& t : terms)
      reach = std::max(reach, t.cost->shape().stencil_last - t.cost->shape().stencil_first);
    return std::min(path.size(), last_free + 1 + static_cast<std::size_t>(reach));
  }

  // Algorithm 1 over the first `active` waypoints (all of them when active == path.size()).
  AvoidanceCounts avoid(Path& path, std::size_t active) {
    if (active >= path.size()) return avoidance->avoid(path);
    Path head(path.begin(), path.begin() + static_cast<std::ptrdiff_t>(active));
    const AvoidanceCounts counts = avoidance->avoid(head);
    for (std::size_t i = 0; i < active; ++i) {
      path[i].q = head[i].q;
      path[i].flags = head[i].flags;
    }
    return counts;
  }

  // Where validation ends on the refined path: just after the waypoint `active` of the optimised one (the
  // first beyond the problem, where the previous plan's path goes on unchanged), Algorithm 2's insertions
  // before it included.
  static std::size_t validated_end(const Path& refined, std::size_t active) {
    std::size_t seen = 0;
    for (std::size_t i = 0; i < refined.size(); ++i)
      if (!(refined[i].flags & kWaypointInserted) && seen++ == active) return i + 1;
    return refined.size();
  }

  SolverReport optimise(Path& whole, const PlanTask& task, double dt, bool first, bool warm,
                        PlanResult& result) {
    const std::size_t extent = problem_extent(whole);
    Path part;
    if (extent < whole.size())
      part.assign(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(extent));
    Path& path = extent < whole.size() ? part : whole;
    PathProblemOptions o;
    o.dt = dt;
    o.field = field;
    o.hold_first = true;
    o.hold_last = task.hold_last;
    PathProblem problem(path, terms, o);
    const Solver& s = solver(task);
    // The residual structure is fixed for the problem's life: one count serves before and after.
    const std::vector<int> counts = problem.term_block_counts();
    if (first) {  // the initial costs are those of the task's path, before any round
      const std::vector<double> before = problem.term_costs();
      result.terms.clear();
      for (std::size_t t = 0; t < terms.size(); ++t)
        result.terms.push_back(TermCost{terms[t].name, terms[t].weight, counts[t], before[t], before[t]});
    }
    const std::unique_ptr<Workspace> ws = s.make_workspace(problem);
    const SolverReport report = s.solve(problem, *ws, warm ? &last_solve : nullptr);
    last_solve = report;
    for (std::size_t i = 0; i < part.size(); ++i) {
      whole[i].ee = part[i].ee;
      whole[i].base = part[i].base;
    }
    const std::vector<double> after = problem.term_costs();
    for (std::size_t t = 0; t < terms.size(); ++t) {
      result.terms[t].final = after[t];
      result.terms[t].waypoints = counts[t];
    }
    return report;
  }

  // Stages 2-5 on a prepared path; `entry` and `first_nominal` as time_path takes them.
  void run(PlanResult& r, const PlanTask& task, bool validate, Clock::time_point start,
           const RobotState& entry, bool first_nominal, bool warm) {
    r.solver_name = task.solver;
    r.dt_nominal = task.step / task.v_max;
    Path& path = r.path;
    // A replan's held waypoints beyond its problem are the previous plan's, joints included: Algorithm 1
    // and FCL validation run over the problem's waypoints and the segment that joins them to the rest.
    const std::size_t active = problem_extent(path);
    for (int round = 0;; ++round) {
      auto t0 = Clock::now();
      r.avoidance = avoid(path, active);
      r.times.avoidance += seconds_since(t0);
      // Another round only when Algorithm 1 marked new waypoints: with the same marks the problem is the one
      // just solved, and solving it again from its optimum changes nothing.
      if (round == options.avoidance_rounds || (round > 0 && r.avoidance.newly_marked == 0)) break;
      t0 = Clock::now();
      r.solver = optimise(path, task, r.dt_nominal, round == 0, warm, r);
      r.times.optimisation += seconds_since(t0);
      r.solver_iterations += r.solver.iterations;
      r.solver_hit_cap |= r.solver.hit_cap;
      ++r.optimisation_rounds;
    }
    r.optimised_path = path;
    auto t0 = Clock::now();
    if (interpolator != nullptr) r.interpolation = interpolator->interpolate(path);
    r.times.interpolation = seconds_since(t0);
    t0 = Clock::now();
    time_path(path, task, model.velocity_limits(), r.dt_nominal, entry, first_nominal);
    r.times.timing = seconds_since(t0);
    t0 = Clock::now();
    if (validate && validator != nullptr) {
      const std::size_t end = validated_end(path, active);
      r.validation =
          end == path.size()
              ? validator->validate(path)
              : validator->validate(Path(path.begin(), path.begin() + static_cast<std::ptrdiff_t>(end)));
      r.validated = true;
    }
    r.times.validation = seconds_since(t0);
    check_plan(r, task, model, inequalities, robot.manifest().clearances);
    r.times.total = seconds_since(start);
  }

  // Stage 1: the initial EE path is the FK of the initial base path and posture (paper Sec. III); the EE
  // vertices of each window are the desired pose, held there (Eq. 13).
  Path initial_path(const PlanTask& task) const {
    JointVector q(model.dof());
    for (int j = 0; j < q.size(); ++j) q[j] = task.arm_posture[j];
    Path path;
    for (const Pose2& base : task.base_path) {
      Waypoint& x = path.emplace_back();
      x.base = base;
      x.q = q;
      x.ee = model.ee_pose_world(to_isometry(base), q);
    }
    for (const FixedPoseWindow& w : task.fixed_poses) {
      for (int i = w.first; i <= w.last; ++i) {
        path[i].ee = w.pose;
        path[i].flags |= kWaypointFixed;
      }
    }
    return path;
  }

  void check_task(const PlanTask& task) const {
    if (static_cast<int>(task.arm_posture.size()) != model.dof())
      throw ConfigError(task.posture_where, "task.arm_posture",
                        "has " + std::to_string(task.arm_posture.size()) + " joints; the robot's arm has " +
                            std::to_string(model.dof()));
    solver(task);
    // A fixed pose no waypoint of the initial base path can hold within the manifest's inequality
    // constraints (Eq. 12's reach bound) is unreachable: the optimisation moves the base only locally.
    for (std::size_t k = 0; k < task.fixed_poses.size(); ++k) {
      const FixedPoseWindow& w = task.fixed_poses[k];
      std::string worst_name;
      double best = HUGE_VAL;  // over base waypoints of the worst constraint's h
      for (const Pose2& base : task.base_path) {
        Waypoint x;
        x.ee = w.pose;
        x.base = base;
        double worst = -HUGE_VAL;
        std::string name;
        for (const auto& [instance, constraint] : inequalities) {
          double h = 0.0;
          if (constraint->dimension() != 1 || constraint->evaluate(x, w.first, &h) != Status::kOk) continue;
          if (h > worst) {
            worst = h;
            name = instance;
          }
        }
        if (worst < best) {
          best = worst;
          worst_name = name;
        }
      }
      if (best > 0.0)
        throw ConfigError(w.where, "task.fixed_poses[" + std::to_string(k) + "]",
                          "the pose is out of reach from every waypoint of the base path: constraint '" +
                              worst_name + "' is violated by at least h = " + std::to_string(best) +
                              " (Eq. 12: D^2 - eps_ew^2)");
    }
    // A base path through an obstacle: the chassis centre, at hull height above the ground, inside a
    // primitive of the world. The optimisation cannot take the base around a wall.
    const World* world = robot.world();
    if (world == nullptr) return;
    constexpr double kHullCentreHeight = 0.25;  // m above the ground
    for (std::size_t i = 0; i < task.base_path.size(); ++i) {
      const Pose2& b = task.base_path[i];
      const double ground = world->terrain.empty() ? 0.0 : world->terrain.height(b.x, b.y);
      const Eigen::Vector3d centre(b.x, b.y, ground + kHullCentreHeight);
      for (const WorldShape& shape : world->shapes) {
        const double d = signed_distance(shape, centre);
        if (d < 0.0)
          throw ConfigError(
              task.where, "task.base_path",
              fmt::format("waypoint {} ({:.2f}, {:.2f}) passes through obstacle '{}' (line {} of "
                          "{}): the chassis centre is {:.2f} m inside it",
                          i, b.x, b.y, shape.name.empty() ? "unnamed" : shape.name, shape.where.line,
                          world->file, -d));
      }
    }
  }
};

Path Planner::task_path(const PlanTask& task) const {
  impl_->check_task(task);
  Path path = impl_->initial_path(task);
  time_path(path, task, impl_->model.velocity_limits(), task.step / task.v_max, RobotState{}, true);
  return path;
}

Planner::Planner(const Robot& robot, PlannerOptions options)
    : impl_(std::make_unique<Impl>(robot, std::move(options))) {}

Planner::~Planner() = default;

void Planner::check(const PlanTask& task) const {
  impl_->check_task(task);
}

PlanResult Planner::plan(const PlanTask& task, bool validate) {
  const auto start = Clock::now();
  impl_->check_task(task);
  PlanResult r;
  r.path = impl_->initial_path(task);
  r.initial_path = r.path;
  if (validate && impl_->validator != nullptr)
    r.initial_validation = impl_->validator->validate(r.initial_path);
  r.times.initial = seconds_since(start);
  impl_->run(r, task, validate, start, RobotState{}, true, false);
  return r;
}

PlanResult Planner::replan(const PlanTask& task, const Path& previous, const RobotState& state,
                           bool validate) {
  const auto start = Clock::now();
  impl_->check_task(task);
  if (previous.empty()) throw Error("replan: the previous path is empty");
  // The previous solution's optimised waypoints; those Algorithm 2 inserted are dropped (derived from their
  // neighbours, they are re-derived below), so the problem keeps the task's waypoint spacing.
  std::vector<const Waypoint*> kept;
  for (const Waypoint& w : previous)
    if (!(w.flags & kWaypointInserted)) kept.push_back(&w);
  if (kept.empty()) kept.push_back(&previous.back());
  const auto distance = [&](std::size_t k) {
    return std::hypot(kept[k]->base.x - state.base.x, kept[k]->base.y - state.base.y);
  };
  // The nearest waypoint along the path: the first at which the distance to the robot stops falling (a
  // path that comes back near itself is not searched beyond the robot's part of it).
  std::size_t nearest = 0;
  while (nearest + 1 < kept.size() && distance(nearest + 1) <= distance(nearest)) ++nearest;
  // The path continues from the first waypoint the robot has not passed: `nearest`, or the next one when the
  // robot is beyond it along the segment that follows.
  std::size_t next = nearest;
  if (nearest + 1 < kept.size()) {
    const Pose2 &a = kept[nearest]->base, &b = kept[nearest + 1]->base;
    if ((b.x - a.x) * (state.base.x - a.x) + (b.y - a.y) * (state.base.y - a.y) > 0.0) ++next;
  }
  // The robot stands in for a waypoint less than half a step ahead of it, unless that one is held (a fixed
  // pose, or the goal): the first segment then spans half a step to one and a half, not a sliver.
  if (next + 1 < kept.size() && !(kept[next]->flags & kWaypointFixed) && distance(next) < 0.5 * task.step)
    ++next;
  if (next + 1 == kept.size() && distance(next) < 1e-6)
    throw Error("replan: the robot is at the previous path's end; there is nothing left to replan");
  // Waypoint 0 is the robot now (EE by FK; held as the first waypoint), then the rest from `next` on: every
  // fixed-pose waypoint ahead and the goal stay.
  PlanResult r;
  Waypoint& now = r.path.emplace_back();
  now.base = state.base;
  now.q = state.q;
  now.ee = impl_->model.ee_pose_world(to_isometry(state.base), state.q);
  // Only the re-join stretch moves: the waypoints beyond it are held where the robot expects them.
  const double rejoin_end = kept[next]->t + impl_->options.replan_rejoin_s;
  for (std::size_t k = next; k < kept.size(); ++k) {
    Waypoint& w = r.path.emplace_back(*kept[k]);
    w.flags &= static_cast<std::uint8_t>(~kWaypointHeld);  // an earlier replan's
    if (w.t > rejoin_end) w.flags |= kWaypointHeld;
  }
  r.path.back().flags &= static_cast<std::uint8_t>(~kWaypointInserted);
  if (r.path.size() > 2 || !task.hold_last) drivable_first_segment(r.path);
  r.initial_path = r.path;
  r.times.initial = seconds_since(start);
  impl_->run(r, task, validate, start, state, false, true);
  return r;
}

}  // namespace emma
