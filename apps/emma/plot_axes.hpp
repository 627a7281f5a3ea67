// The frame a figure's data is drawn in, shared by the 2D charts and the 3D view: input checks, axis ranges
// from the data, nice ticks and their numbers, the axes' place in the figure, and the title, grid and axes
// drawn around the data. Internal to the figure code.
#pragma once

#include <limits>
#include <string>

#include "plot.hpp"
#include "plot_style.hpp"

namespace emma::cli::detail {

// Throws emma::Error (prefixed with `what`, e.g. "plot_xy") for a figure too small or too large to lay out.
void check_size(int width, int height, const char* what);
// A series' x, y (and for 3D z) of one length, and a sensible line width.
void check_series(const Series& s, bool need_z, const char* what);
std::string quoted(const std::string& label);  // 'label', or (unlabelled)

// The finite extent of some data, per axis.
struct Extent {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (finite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  bool empty() const { return lo > hi; }
};

// An axis range: what the caller fixed, the rest from the data with a 5% margin (so lines do not run on the
// frame); a single value gets a unit-ish span around it. Throws emma::Error naming `axis` if it is empty.
void resolve(const Range& given, Extent data, double& lo, double& hi, const char* axis);

double tick_step(double lo, double hi, int target);  // the spacing nice_ticks chooses
std::string format_value(double v, int decimals);    // never "-0"
// As many decimals as the step needs (1, 2 or 5 x 10^k: one digit), so ticks read 0.5 1.0 1.5, not 0.50.
std::string format_tick(double v, double step);

// The figure's pixel rectangle for axes: room on the left for tick numbers and the vertical label, under it
// for the x numbers and label, on top for the title.
Frame axes_box(int width, int height, bool title, bool x_axis_labels);

void draw_title(Surface& c, const std::string& title);
// Grid lines at the ticks, under the data.
void draw_grid(Surface& c, const Frame& f, bool x_numeric);
// The frame, tick marks and numbers, and the axis labels, over the data.
void draw_axes(Surface& c, const Frame& f, const std::string& x_label, const std::string& y_label,
               bool x_numbers);

}  // namespace emma::cli::detail
