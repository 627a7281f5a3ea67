#include "remaining_path.hpp"

#include <algorithm>
#include <cmath>

namespace emma::loop {

Path remaining_path(const Path& path, int segment, const Pose2& base) {
  const auto distance = [&](std::size_t i) {
    return std::hypot(path[i].base.x - base.x, path[i].base.y - base.y);
  };
  const std::size_t stop = path.size() > 1 && !(path[0].flags & kWaypointFixed) ? 1 : 0;
  std::size_t first = std::min(path.size() - 1, static_cast<std::size_t>(segment) + 1);
  while (first > stop && distance(first - 1) <= distance(first)) --first;
  return Path(path.begin() + static_cast<std::ptrdiff_t>(first), path.end());
}

}  // namespace emma::loop
