#include "rect_clip.hpp"

#include <algorithm>

namespace emma::cli {

bool clip_segment(Point& a, Point& b, double x0, double y0, double x1, double y1) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double p[4] = {-dx, dx, -dy, dy}, q[4] = {a.x - x0, x1 - a.x, a.y - y0, y1 - a.y};
  double t0 = 0, t1 = 1;
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;
    } else if (p[i] < 0) {
      t0 = std::max(t0, q[i] / p[i]);
    } else {
      t1 = std::min(t1, q[i] / p[i]);
    }
  }
  if (t0 > t1) return false;
  const Point a0 = a;
  a = {a0.x + t0 * dx, a0.y + t0 * dy};
  b = {a0.x + t1 * dx, a0.y + t1 * dy};
  return true;
}

// Sutherland-Hodgman, one side at a time.
std::vector<Point> clip_polygon(std::vector<Point> poly, double x0, double y0, double x1, double y1) {
  const auto side = [&](int k, Point p) {  // > 0 inside
    return k == 0 ? p.x - x0 : k == 1 ? x1 - p.x : k == 2 ? p.y - y0 : y1 - p.y;
  };
  for (int k = 0; k < 4 && !poly.empty(); ++k) {
    std::vector<Point> out;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Point a = poly[i], b = poly[(i + 1) % poly.size()];
      const double sa = side(k, a), sb = side(k, b);
      if (sa >= 0) out.push_back(a);
      if ((sa >= 0) != (sb >= 0)) {
        const double t = sa / (sa - sb);
        out.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
      }
    }
    poly = std::move(out);
  }
  return poly;
}

}  // namespace emma::cli
