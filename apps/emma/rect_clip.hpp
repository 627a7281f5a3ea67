// Clipping to a rectangle, so that a point far outside the image (1e12 px) still draws what lies inside:
// Cairo's fixed-point coordinates would wrap around.
#pragma once

#include <vector>

#include "surface.hpp"

namespace emma::cli {

// Liang-Barsky: segment ab cut to the rectangle [x0, x1] x [y0, y1]; false when nothing of it is inside.
bool clip_segment(Point& a, Point& b, double x0, double y0, double x1, double y1);

// The part of a polygon inside the rectangle: exact inside it; edges along the rectangle's sides may be
// added, which lie outside the image when the rectangle surrounds it.
std::vector<Point> clip_polygon(std::vector<Point> polygon, double x0, double y0, double x1, double y1);

}  // namespace emma::cli
