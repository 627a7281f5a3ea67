// How data appears on a figure: a series as polylines broken at its non-finite points, a marker as a dot
// with its label on a pale backing. Internal to the figure code.
#pragma once

#include "plot.hpp"

namespace emma::cli::detail {

void draw_series(Surface& c, const Frame& f, const Series& s);
void draw_marker(Surface& c, Point p, const Marker& m);  // p: where the marker is, in pixels

}  // namespace emma::cli::detail
