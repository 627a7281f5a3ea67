// Legends: an entry per labelled series, polygon or bar group, placed in the corner of the axes where it
// hides the least of what is already drawn. Internal to the figure code.
#pragma once

#include <string>
#include <vector>

#include "plot.hpp"

namespace emma::cli::detail {

struct LegendEntry {
  std::string label;
  Rgb color;
  bool patch = false;  // a filled square (polygons, shading, bars), else a line sample
  double width_px = 2, dash_px = 0;
};

// Into the corner of [left, right] x [top, bottom] that covers the fewest data pixels: call it after the data
// and before the axes.
void draw_legend(Surface& c, const std::vector<LegendEntry>& entries, double left, double top, double right,
                 double bottom);

// A patch for `label` unless it is empty or already listed (obstacles share one entry).
void add_patch_entry(std::vector<LegendEntry>& entries, const std::string& label, Rgb color);
// A line sample per labelled series, in its colour, width and dashes.
void add_series_entries(std::vector<LegendEntry>& entries, const std::vector<Series>& series);

}  // namespace emma::cli::detail
