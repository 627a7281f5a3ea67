#include "json_output.hpp"

#include <iostream>

namespace emma::cli {

Json pose_json(const Eigen::Isometry3d& pose) {
  const Eigen::Vector3d p = pose.translation();
  const Eigen::Vector3d rpy = rotation_to_rpy(pose.linear());
  const Eigen::Quaterniond q(pose.linear());
  Json m = Json::array();
  for (int r = 0; r < 4; ++r) {
    m.push_back({pose.matrix()(r, 0), pose.matrix()(r, 1), pose.matrix()(r, 2), pose.matrix()(r, 3)});
  }
  return {{"position", {p.x(), p.y(), p.z()}},
          {"rpy", {rpy.x(), rpy.y(), rpy.z()}},
          {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}},
          {"matrix", m}};
}

void print_json(const Json& j) {
  std::cout << j.dump(2) << '\n';
}

}  // namespace emma::cli
