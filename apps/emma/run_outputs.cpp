#include "run_outputs.hpp"

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>

#include "emma/sdk/files.hpp"
#include "emma/types.hpp"

namespace emma::cli {
namespace {

constexpr const char* kPathColumns =
    "i,t,ee_x,ee_y,ee_z,ee_roll,ee_pitch,ee_yaw,base_x,base_y,base_yaw,q1,q2,q3,q4,q5,q6,fixed,marked,"
    "inserted";

void write_path_rows(std::ostream& out, const std::string& prefix, const Path& path) {
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Waypoint& x = path[i];
    const Eigen::Vector3d p = x.ee.translation();
    const Eigen::Vector3d rpy = rotation_to_rpy(x.ee.linear());  // R = Rz(yaw) Ry(pitch) Rx(roll)
    out << prefix
        << fmt::format("{},{:.6f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f}", i, x.t,
                       p.x(), p.y(), p.z(), rpy.x(), rpy.y(), rpy.z(), x.base.x, x.base.y, x.base.yaw);
    for (int j = 0; j < 6; ++j) out << fmt::format(",{:.9f}", j < x.q.size() ? x.q[j] : 0.0);
    out << ',' << ((x.flags & kWaypointFixed) ? 1 : 0) << ',' << ((x.flags & kWaypointMarked) ? 1 : 0) << ','
        << ((x.flags & kWaypointInserted) ? 1 : 0) << '\n';
  }
}

const char* loop_mode_name(LoopMode mode) {
  switch (mode) {
    case LoopMode::kTrack:
      return "track";
    case LoopMode::kBridge:
      return "bridge";
    case LoopMode::kRest:
      return "rest";
  }
  return "?";
}

}  // namespace

void write_path_csv(const std::string& file, const Path& path) {
  write_file_atomically(file, [&](std::ostream& out) {
    out << kPathColumns << '\n';
    write_path_rows(out, "", path);
  });
}

bool write_replans_csv(const std::string& dir, const RunResult& run) {
  const std::string file = dir + "/replans.csv";
  if (run.replans.empty()) {
    std::filesystem::remove(file);  // not this run's
    return false;
  }
  write_file_atomically(file, [&](std::ostream& out) {
    out << "replan," << kPathColumns << '\n';
    for (std::size_t k = 0; k < run.replans.size(); ++k)
      write_path_rows(out, std::to_string(k + 1) + ",", run.replans[k].path);
  });
  return true;
}

void write_trajectory_csv(const std::string& file, const RunResult& run, int stride) {
  write_file_atomically(file, [&](std::ostream& out) {
    out << "t,ee_x,ee_y,ee_z,ee_roll,ee_pitch,ee_yaw,ref_x,ref_y,ref_z,ref_roll,ref_pitch,ref_yaw,base_x,"
           "base_y,"
           "base_z,base_roll,base_pitch,base_yaw";
    const int dof = run.samples.empty() ? 0 : static_cast<int>(run.samples.front().q.size());
    for (int j = 1; j <= dof; ++j) out << ",q" << j;
    for (int j = 1; j <= dof; ++j) out << ",qdot_cmd" << j;
    out << ",v_cmd,omega_cmd,fixed,loop,fault\n";
    const auto pose = [&out](const Eigen::Isometry3d& x) {
      const Eigen::Vector3d p = x.translation();
      const Eigen::Vector3d rpy = rotation_to_rpy(x.linear());  // R = Rz(yaw) Ry(pitch) Rx(roll)
      out << fmt::format(",{:.7f},{:.7f},{:.7f},{:.7f},{:.7f},{:.7f}", p.x(), p.y(), p.z(), rpy.x(), rpy.y(),
                         rpy.z());
    };
    for (std::size_t i = 0; i < run.samples.size(); i += static_cast<std::size_t>(std::max(1, stride))) {
      const RunSample& s = run.samples[i];
      out << fmt::format("{:.4f}", s.t);
      pose(s.ee);
      pose(s.ee_reference);
      pose(s.chassis);
      for (int j = 0; j < dof; ++j) out << fmt::format(",{:.7f}", s.q[j]);
      for (int j = 0; j < dof; ++j) out << fmt::format(",{:.7f}", s.qdot_command[j]);
      out << fmt::format(",{:.6f},{:.6f},{},{},{}\n", s.v_command, s.omega_command, s.fixed ? 1 : 0,
                         loop_mode_name(s.mode), s.fault >= 0 ? run.faults[s.fault].kind : "");
    }
  });
}

Json metrics_json(const Scenario& scenario, std::uint64_t seed, const ExecutionSettings& e,
                  const std::string& variant, const std::string& arm, const RunResult& run,
                  const RunMetrics& m, const std::string& reference) {
  Json j;
  j["scenario"] = {{"name", scenario.name}, {"file", scenario.file}, {"seed", seed}};
  j["robot"] = {{"manifest", scenario.robot_manifest}};  // the run's, which `emma view` draws
  j["variant"] = variant;
  j["controllers"] = {{"plant", e.plant}, {"base", e.base_controller}, {"arm", arm}};
  j["settings"] = {{"control_rate_hz", e.control_rate},
                   {"settle_s", e.settle},
                   {"twist_window_s", e.twist_window},
                   {"twist_from", e.twist_from_poses ? "poses" : "measurement"},
                   {"metrics_rate_hz", e.metrics_rate},
                   {"collision_check_rate_hz", e.collision_check_rate},
                   {"position_tolerance_m", e.position_tolerance},
                   {"orientation_tolerance_rad", e.orientation_tolerance},
                   {"reference", e.swing ? "swing" : reference},
                   {"replan_drift_m", e.replan_drift},
                   {"replan_interval_s", e.replan_interval},
                   {"measurement_timeout_s", e.measurement_timeout},
                   {"servo_window_s", e.servo_window},
                   {"servo_command_rad", e.servo_command},
                   {"servo_still_rad", e.servo_still},
                   {"servo_still_time_s", e.servo_still_time}};
  j["success"] = m.success;
  j["failures"] = m.failures;
  j["run"] = {
      {"status", to_string(run.status)},     {"stop_reason", run.stop_reason},
      {"stop_time_s", run.stop_time},        {"duration_s", run.samples.empty() ? 0.0 : run.samples.back().t},
      {"control_ticks", run.samples.size()}, {"ik_warnings", run.ik_warnings},
      {"wall_seconds", run.wall_seconds}};
  Json replans = Json::array();
  for (const ReplanEvent& r : run.replans)
    replans.push_back({{"t_s", r.t},
                       {"drift_m", r.drift},
                       {"wall_seconds", r.wall_seconds},
                       {"waypoints", r.waypoints},
                       {"accepted", r.accepted},
                       {"reason", r.reason}});
  j["replans"] = replans;
  Json injected = Json::array();
  using Kind = InjectedFault::Kind;
  for (const InjectedFault& f : e.faults) {
    Json entry = {{"kind", fault_kind_name(f.kind)}, {"at_s", f.at}};
    if (f.kind == Kind::kChassisStall || f.kind == Kind::kMocapDropout || f.kind == Kind::kMeasurementBurst)
      entry["duration_s"] = f.duration;
    if (f.kind == Kind::kSensorNan)
      entry["signal"] = f.signal == InjectedFault::Signal::kJoints ? "joints" : "base_pose";
    if (f.kind == Kind::kServoStuck) entry["joint"] = f.joint + 1;
    injected.push_back(entry);
  }
  Json faults = Json::array();
  for (const FaultEvent& f : run.faults)
    faults.push_back({{"kind", f.kind},
                      {"detected_t_s", f.t},
                      {"detected_tick", f.tick},
                      {"end_t_s", f.end_t < 0.0 ? Json(nullptr) : Json(f.end_t)},
                      {"action", f.action}});
  const ServoStill& still = run.servo_still;
  j["faults"] = {{"injected", injected},
                 {"detected", faults},
                 {"servo_watch",
                  {{"longest_still_s", still.seconds},
                   {"joint", still.joint >= 0 ? Json(still.joint + 1) : Json(nullptr)},
                   {"t_s", still.joint >= 0 ? Json(still.t) : Json(nullptr)}}}};
  j["timing_s"] = {{"base_solve_mean", run.base_timing.mean},
                   {"base_solve_max", run.base_timing.max},
                   {"base_solves", run.base_timing.ticks},
                   {"arm_tick_mean", run.arm_timing.mean},
                   {"arm_tick_max", run.arm_timing.max}};
  j["ee_motion"] = {{"sigma_la_m_per_s2", m.sigma_la},
                    {"sigma_aa_rad_per_s2", m.sigma_aa},
                    {"kappa_max_per_m", m.kappa_max},
                    {"kappa_spacing_m", m.kappa_spacing},
                    {"kappa_max_speed_floor_per_m", m.kappa_max_speed_floor},
                    {"kappa_speed_floor_m_per_s", m.speed_floor},
                    {"p_max_m", m.p_max},
                    {"v_mean_m_per_s", m.v_mean},
                    {"v_max_m_per_s", m.v_max},
                    {"a_mean_m_per_s2", m.a_mean},
                    {"a_max_m_per_s2", m.a_max},
                    {"sample_rate_hz", m.sample_rate}};
  const auto or_null = [](double v) { return v < 0.0 ? Json(nullptr) : Json(v); };
  j["tracking"] = {{"position_error_mean_m", m.position_error_mean},
                   {"position_error_rms_m", m.position_error_rms},
                   {"position_error_max_m", m.position_error_max},
                   {"orientation_error_mean_rad", m.orientation_error_mean},
                   {"orientation_error_max_rad", m.orientation_error_max},
                   {"fixed_window_position_error_max_m", or_null(m.fixed_position_error_max)},
                   {"fixed_window_orientation_error_max_rad", or_null(m.fixed_orientation_error_max)}};
  if (m.validated) {
    Json parts;
    for (int p = 0; p < 3; ++p) parts[body_part_name(static_cast<BodyPart>(p))] = m.min_clearance[p];
    j["collisions"] = {{"collision_free", m.collision_free},
                       {"clearances_respected", m.clearances_respected},
                       {"first_violation_t_s", or_null(m.first_collision_t)},
                       {"first_violation", m.first_collision},
                       {"min_clearance_m", parts},
                       {"states_checked", m.collision_states_checked}};
  } else {
    j["collisions"] = nullptr;  // no world: nothing to collide with was checked
  }
  return j;
}

std::string markdown_link(const std::string& text, const std::string& target) {
  return target.empty() ? text : "[" + text + "](" + target + ")";
}

std::string ablation_table_markdown(const std::vector<VariantRow>& rows) {
  std::string t =
      "| | p_max (m) | v_mean (m/s) | v_max (m/s) | a_mean (m/s^2) | a_max (m/s^2) | sigma_la (m/s^2) | "
      "sigma_aa (rad/s^2) | success |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const VariantRow& r : rows) {
    const RunMetrics& m = r.metrics;
    t += fmt::format("| {} | {:.4f} | {:.4f} | {:.4f} | {:.4f} | {:.4f} | {:.4f} | {:.4f} | {} |\n",
                     markdown_link(r.name, r.view),
                     m.p_max, m.v_mean, m.v_max, m.a_mean, m.a_max, m.sigma_la, m.sigma_aa,
                     m.success ? "yes" : "no");
  }
  return t;
}

void print_run_summary(const std::string& label, const RunResult& run, const RunMetrics& m) {
  fmt::print("{}: {} ({:.1f} s simulated in {:.2f} s)\n", label, m.success ? "success" : "FAILED",
             run.samples.empty() ? 0.0 : run.samples.back().t, run.wall_seconds);
  fmt::print("  EE tracking  mean {:.4f} m, max {:.4f} m; {}\n", m.position_error_mean, m.position_error_max,
             m.fixed_position_error_max < 0.0
                 ? std::string("no fixed-pose window")
                 : fmt::format("fixed windows max {:.4f} m / {:.4f} rad", m.fixed_position_error_max,
                               m.fixed_orientation_error_max));
  fmt::print(
      "  EE motion    sigma_la {:.4f} m/s^2, sigma_aa {:.4f} rad/s^2, kappa_max {:.3f} 1/m, p_max {:.4f} "
      "m\n",
      m.sigma_la, m.sigma_aa, m.kappa_max, m.p_max);
  if (m.validated)
    fmt::print("  clearance    EE {:.3f} m, arm {:.3f} m, base {:.3f} m (FCL){}\n",
               m.min_clearance[static_cast<int>(BodyPart::kEndEffector)],
               m.min_clearance[static_cast<int>(BodyPart::kArm)],
               m.min_clearance[static_cast<int>(BodyPart::kBase)], m.collision_free ? "" : ", COLLISION");
  fmt::print(
      "  control      base MPC {:.3f} ms mean / {:.3f} ms max per solve; arm {:.2f} us mean per tick\n",
      1e3 * run.base_timing.mean, 1e3 * run.base_timing.max, 1e6 * run.arm_timing.mean);
  if (!run.replans.empty()) {
    int accepted = 0;
    double mean = 0.0, max = 0.0;
    for (const ReplanEvent& r : run.replans) {
      accepted += r.accepted ? 1 : 0;
      mean += r.wall_seconds / static_cast<double>(run.replans.size());
      max = std::max(max, r.wall_seconds);
    }
    fmt::print("  replans      {} on drift, {} accepted; {:.2f} ms mean / {:.2f} ms max each\n",
               run.replans.size(), accepted, 1e3 * mean, 1e3 * max);
  }
  for (const std::string& f : m.failures) fmt::print("  failure      {}\n", f);
}

}  // namespace emma::cli
