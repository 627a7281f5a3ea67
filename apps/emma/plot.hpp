// The figures of runs and evaluations (top views, 3D views, time series, bar charts), drawn on a Cairo
// surface (surface.hpp) and written as PNG, SVG or PDF. The layout, ranges, ticks and legends are ours; no
// plotting library. Every function throws emma::Error on bad input; non-finite data points are skipped (a
// gap in a line), never drawn; files appear complete or not at all.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "surface.hpp"

namespace emma::cli {

// A qualitative palette (matplotlib's "tab10"), cycled: distinct series colours without choosing them.
Rgb palette(std::size_t i);

// ---- data ----

constexpr double kAuto = std::numeric_limits<double>::quiet_NaN();

struct Range {
  double lo = kAuto, hi = kAuto;  // NaN: from the data, with a margin
};

struct Series {
  std::vector<double> x, y;
  std::vector<double> z;  // plot_3d only (same size as x); ignored by the 2D figures
  Rgb color = {31, 119, 180};
  std::string label;  // empty: not in the legend
  double width_px = 2;
  double dash_px = 0;  // > 0: dashed (2D figures; plot_3d draws every path solid)
};

struct FilledPolygon {  // e.g. an obstacle footprint, in data coordinates
  std::vector<double> x, y;
  Rgb color = {170, 170, 170};
  std::string label;  // polygons sharing a label get one legend entry
};

struct Marker {  // a labelled point (viewpoint, grasp pose); z for plot_3d only
  double x = 0, y = 0, z = 0;
  Rgb color = {0, 0, 0};
  std::string label;  // written beside the point
};

// Maps data coordinates onto a pixel rectangle of a figure (y up in data, down in pixels).
struct Frame {
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;    // data
  double left = 0, top = 0, right = 1, bottom = 1;  // pixels
  double px_per_x() const { return (right - left) / (x_hi - x_lo); }
  double px_per_y() const { return (bottom - top) / (y_hi - y_lo); }
  Point to_px(double x, double y) const {
    return {left + (x - x_lo) * px_per_x(), bottom - (y - y_lo) * px_per_y()};
  }
};

struct Rendered {
  Surface surface;
  std::vector<Frame> frames;  // one per axes panel, top to bottom (none for plot_3d)
};

// Tick values 1, 2 or 5 x 10^k apart, about `target` of them, covering [lo, hi]: the first <= lo, the last
// >= hi. [0, 9.7] -> 0 2 4 6 8 10.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

// ---- figures ----

struct PlotSpec {                       // an x-y plot: paths seen from above (equal_aspect), or any curves
  std::string title, x_label, y_label;  // labels with units: "x [m]"
  std::vector<Series> series;
  std::vector<FilledPolygon> polygons;  // drawn under the series
  std::vector<Marker> markers;          // drawn over them
  bool equal_aspect = false;            // the same pixels per unit on both axes (a range may widen for it)
  Range x_range, y_range;
  int width = 1200, height = 800;
};

struct Panel {  // one axes of a stacked time-series figure
  std::string y_label;
  std::vector<Series> series;
  Range y_range;
};

struct Interval {  // a shaded x-interval, e.g. a fixed-pose window
  double lo = 0, hi = 0;
};

struct TimeSeriesSpec {  // panels stacked top to bottom, sharing the x axis (labelled under the last)
  std::string title, x_label;
  std::vector<Panel> panels;
  std::vector<Interval> shaded;  // in every panel
  Rgb shade_color = {255, 226, 160};
  std::string shade_label;  // legend entry of the first panel
  Range x_range;
  int width = 1200, height = 800;
};

struct Box3d {  // axis-aligned box turned by `yaw` (rad) about its vertical centre line
  double cx = 0, cy = 0, cz = 0, sx = 1, sy = 1, sz = 1, yaw = 0;
  Rgb color = {170, 170, 170};
  std::string label;
};

struct Cylinder3d {  // vertical
  double cx = 0, cy = 0, radius = 0.5, z_lo = 0, z_hi = 1;
  Rgb color = {170, 170, 170};
  std::string label;
};

struct Plot3dSpec {  // orthographic view from (azimuth, elevation); x, y, z in metres
  std::string title, x_label = "x [m]", y_label = "y [m]", z_label = "z [m]";
  std::vector<Series> series;  // with z
  std::vector<Box3d> boxes;
  std::vector<Cylinder3d> cylinders;
  std::vector<Marker> markers;
  double azimuth_deg = -60, elevation_deg = 30;  // azimuth from +x towards +y, of the viewer
  double ground_z = 0;                           // height of the ground grid
  bool filled = true;                            // shaded faces in painter's order; false: wireframes
  double face_opacity = 0.8;                     // < 1 lets paths behind obstacles show through
  int width = 1200, height = 800;
};

struct BarGroup {  // one colour: e.g. a method, with one value per category (NaN: no bar)
  std::string label;
  std::vector<double> values;
  Rgb color = {31, 119, 180};
};

struct BarSpec {  // categories along x (e.g. scenarios), a bar per group in each
  std::string title, y_label;
  std::vector<std::string> categories;
  std::vector<BarGroup> groups;
  int value_decimals = 3;  // of the value written over each bar; < 0: none
  Range y_range;
  int width = 1200, height = 800;
};

Rendered render_xy(const PlotSpec& spec);
Rendered render_time_series(const TimeSeriesSpec& spec);
Rendered render_3d(const Plot3dSpec& spec);
Rendered render_bars(const BarSpec& spec);

// Rendered and written to `path`, in the format its extension names (.png, .svg or .pdf).
void plot_xy(const std::string& path, const PlotSpec& spec);
void plot_time_series(const std::string& path, const TimeSeriesSpec& spec);
void plot_3d(const std::string& path, const Plot3dSpec& spec);
void plot_bars(const std::string& path, const BarSpec& spec);

}  // namespace emma::cli
