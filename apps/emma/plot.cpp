#include "plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "emma/kernel/errors.hpp"
#include "png.hpp"

namespace emma::cli {
namespace {

// 5x8 glyphs for ASCII 32..126, one byte a column, bit 0 the top row. Rows 0-6 are the 5x7 cell; bit 7 is
// the descender row (g j p q y), so lower case reads without being squashed.
constexpr std::uint8_t kFont[95][5] = {
    {0x00, 0x00, 0x00, 0x00, 0x00}, {0x00, 0x00, 0x5F, 0x00, 0x00}, {0x00, 0x07, 0x00, 0x07, 0x00},  //  !"
    {0x14, 0x7F, 0x14, 0x7F, 0x14}, {0x24, 0x2A, 0x7F, 0x2A, 0x12}, {0x23, 0x13, 0x08, 0x64, 0x62},  // #$%
    {0x36, 0x49, 0x55, 0x22, 0x50}, {0x00, 0x05, 0x03, 0x00, 0x00}, {0x00, 0x1C, 0x22, 0x41, 0x00},  // &'(
    {0x00, 0x41, 0x22, 0x1C, 0x00}, {0x14, 0x08, 0x3E, 0x08, 0x14}, {0x08, 0x08, 0x3E, 0x08, 0x08},  // )*+
    {0x00, 0x80, 0x60, 0x00, 0x00}, {0x08, 0x08, 0x08, 0x08, 0x08}, {0x00, 0x60, 0x60, 0x00, 0x00},  // ,-.
    {0x20, 0x10, 0x08, 0x04, 0x02}, {0x3E, 0x51, 0x49, 0x45, 0x3E}, {0x00, 0x42, 0x7F, 0x40, 0x00},  // /01
    {0x42, 0x61, 0x51, 0x49, 0x46}, {0x21, 0x41, 0x45, 0x4B, 0x31}, {0x18, 0x14, 0x12, 0x7F, 0x10},  // 234
    {0x27, 0x45, 0x45, 0x45, 0x39}, {0x3C, 0x4A, 0x49, 0x49, 0x30}, {0x01, 0x71, 0x09, 0x05, 0x03},  // 567
    {0x36, 0x49, 0x49, 0x49, 0x36}, {0x06, 0x49, 0x49, 0x29, 0x1E}, {0x00, 0x36, 0x36, 0x00, 0x00},  // 89:
    {0x00, 0x56, 0x36, 0x00, 0x00}, {0x08, 0x14, 0x22, 0x41, 0x00}, {0x14, 0x14, 0x14, 0x14, 0x14},  // ;<=
    {0x00, 0x41, 0x22, 0x14, 0x08}, {0x02, 0x01, 0x51, 0x09, 0x06}, {0x32, 0x49, 0x79, 0x41, 0x3E},  // >?@
    {0x7E, 0x11, 0x11, 0x11, 0x7E}, {0x7F, 0x49, 0x49, 0x49, 0x36}, {0x3E, 0x41, 0x41, 0x41, 0x22},  // ABC
    {0x7F, 0x41, 0x41, 0x22, 0x1C}, {0x7F, 0x49, 0x49, 0x49, 0x41}, {0x7F, 0x09, 0x09, 0x09, 0x01},  // DEF
    {0x3E, 0x41, 0x49, 0x49, 0x7A}, {0x7F, 0x08, 0x08, 0x08, 0x7F}, {0x00, 0x41, 0x7F, 0x41, 0x00},  // GHI
    {0x20, 0x40, 0x41, 0x3F, 0x01}, {0x7F, 0x08, 0x14, 0x22, 0x41}, {0x7F, 0x40, 0x40, 0x40, 0x40},  // JKL
    {0x7F, 0x02, 0x0C, 0x02, 0x7F}, {0x7F, 0x04, 0x08, 0x10, 0x7F}, {0x3E, 0x41, 0x41, 0x41, 0x3E},  // MNO
    {0x7F, 0x09, 0x09, 0x09, 0x06}, {0x3E, 0x41, 0x51, 0x21, 0x5E}, {0x7F, 0x09, 0x19, 0x29, 0x46},  // PQR
    {0x46, 0x49, 0x49, 0x49, 0x31}, {0x01, 0x01, 0x7F, 0x01, 0x01}, {0x3F, 0x40, 0x40, 0x40, 0x3F},  // STU
    {0x1F, 0x20, 0x40, 0x20, 0x1F}, {0x3F, 0x40, 0x38, 0x40, 0x3F}, {0x63, 0x14, 0x08, 0x14, 0x63},  // VWX
    {0x07, 0x08, 0x70, 0x08, 0x07}, {0x61, 0x51, 0x49, 0x45, 0x43}, {0x00, 0x7F, 0x41, 0x41, 0x00},  // YZ[
    {0x02, 0x04, 0x08, 0x10, 0x20}, {0x00, 0x41, 0x41, 0x7F, 0x00}, {0x04, 0x02, 0x01, 0x02, 0x04},  // \]^
    {0x80, 0x80, 0x80, 0x80, 0x80}, {0x00, 0x01, 0x02, 0x04, 0x00}, {0x20, 0x54, 0x54, 0x54, 0x78},  // _`a
    {0x7F, 0x48, 0x44, 0x44, 0x38}, {0x38, 0x44, 0x44, 0x44, 0x20}, {0x38, 0x44, 0x44, 0x48, 0x7F},  // bcd
    {0x38, 0x54, 0x54, 0x54, 0x18}, {0x08, 0x7E, 0x09, 0x01, 0x02}, {0x18, 0xA4, 0xA4, 0xA4, 0x7C},  // efg
    {0x7F, 0x08, 0x04, 0x04, 0x78}, {0x00, 0x44, 0x7D, 0x40, 0x00}, {0x40, 0x80, 0x84, 0x7D, 0x00},  // hij
    {0x7F, 0x10, 0x28, 0x44, 0x00}, {0x00, 0x41, 0x7F, 0x40, 0x00}, {0x7C, 0x04, 0x18, 0x04, 0x78},  // klm
    {0x7C, 0x08, 0x04, 0x04, 0x78}, {0x38, 0x44, 0x44, 0x44, 0x38}, {0xFC, 0x24, 0x24, 0x24, 0x18},  // nop
    {0x18, 0x24, 0x24, 0x24, 0xFC}, {0x7C, 0x08, 0x04, 0x04, 0x08}, {0x48, 0x54, 0x54, 0x54, 0x24},  // qrs
    {0x04, 0x3F, 0x44, 0x40, 0x20}, {0x3C, 0x40, 0x40, 0x20, 0x7C}, {0x1C, 0x20, 0x40, 0x20, 0x1C},  // tuv
    {0x3C, 0x40, 0x30, 0x40, 0x3C}, {0x44, 0x28, 0x10, 0x28, 0x44}, {0x1C, 0xA0, 0xA0, 0xA0, 0x7C},  // wxy
    {0x44, 0x64, 0x54, 0x4C, 0x44}, {0x00, 0x08, 0x36, 0x41, 0x00}, {0x00, 0x00, 0x7F, 0x00, 0x00},  // z{|
    {0x00, 0x41, 0x36, 0x08, 0x00}, {0x02, 0x01, 0x02, 0x04, 0x02},                                  // }~
};

// Figure style, in pixels at the default 1200 x 800.
constexpr int kTextScale = 2, kTitleScale = 3;
const Rgb kInk = {0, 0, 0}, kGrid = {226, 226, 226}, kWhite = {255, 255, 255};
constexpr double kPi = 3.14159265358979323846;

bool finite(double v) {
  return std::isfinite(v);
}
bool finite(Point p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

// floor(v) as a pixel index in [lo, hi]: clamped before the cast, which would be undefined for 1e12 or NaN.
int index_in(double v, int lo, int hi) {
  return std::isnan(v) ? lo : static_cast<int>(std::clamp(std::floor(v), double(lo), double(hi)));
}

Rgb mix(Rgb a, Rgb b, double t) {  // a at t = 0, b at t = 1
  const auto m = [t](std::uint8_t u, std::uint8_t v) {
    return static_cast<std::uint8_t>(std::lround(u + (v - u) * std::clamp(t, 0.0, 1.0)));
  };
  return {m(a.r, b.r), m(a.g, b.g), m(a.b, b.b)};
}

// Liang-Barsky: clips segment ab to the rectangle; false when nothing is left. Keeps the line loops bounded
// whatever the coordinates (a point far outside the axes must not cost a billion pixel steps).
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

void check_size(int width, int height, const char* what) {
  if (width < 200 || height < 150 || width > 10000 || height > 10000)
    throw Error(std::string(what) + ": figure size " + std::to_string(width) + " x " +
                std::to_string(height) + " px is outside 200 x 150 .. 10000 x 10000");
}

std::string name_of(const std::string& label) {
  return label.empty() ? "(unlabelled)" : "'" + label + "'";
}

void check_series(const Series& s, bool need_z, const char* what) {
  if (s.x.size() != s.y.size())
    throw Error(std::string(what) + ": series " + name_of(s.label) + " has " + std::to_string(s.x.size()) +
                " x values but " + std::to_string(s.y.size()) + " y values");
  if (need_z && s.z.size() != s.x.size())
    throw Error(std::string(what) + ": series " + name_of(s.label) + " has " + std::to_string(s.x.size()) +
                " x values but " + std::to_string(s.z.size()) + " z values");
  if (!(s.width_px > 0 && s.width_px <= 50))
    throw Error(std::string(what) + ": series " + name_of(s.label) + ": width_px must be in (0, 50]");
}

// The finite extent of some data, per axis.
struct Extent {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (finite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  bool empty() const { return lo > hi; }
};

// An axis range: what the caller fixed, the rest from the data with a 5% margin (so lines do not run on the
// frame); a single value gets a unit-ish span around it.
void resolve(const Range& given, Extent data, double& lo, double& hi, const char* axis) {
  if (data.empty()) data.lo = data.hi = 0;
  const double span = data.hi - data.lo;
  const double pad = span > 0 ? 0.05 * span : std::max(0.5, 0.1 * std::abs(data.lo));
  lo = finite(given.lo) ? given.lo : data.lo - pad;
  hi = finite(given.hi) ? given.hi : data.hi + pad;
  if (!(lo < hi))
    throw Error(std::string(axis) + " range [" + std::to_string(lo) + ", " + std::to_string(hi) +
                "] is empty");
}

// The ticks inside [lo, hi] about every 90 px of an axis `length_px` long, and the step they are written
// with.
struct Ticks {
  std::vector<double> at;
  double step;
};
Ticks ticks_within(double lo, double hi, double length_px) {
  Ticks t{nice_ticks(lo, hi, std::max(3, static_cast<int>(length_px / 90))), 0};
  t.step = t.at[1] - t.at[0];
  const double eps = 1e-9 * (hi - lo);
  t.at.erase(std::remove_if(t.at.begin(), t.at.end(), [&](double v) { return v < lo - eps || v > hi + eps; }),
             t.at.end());
  return t;
}
Ticks x_ticks(const Frame& f) {
  return ticks_within(f.x_lo, f.x_hi, f.right - f.left);
}
Ticks y_ticks(const Frame& f) {
  return ticks_within(f.y_lo, f.y_hi, f.bottom - f.top);
}

double tick_step(double lo, double hi, int target) {
  const std::vector<double> t = nice_ticks(lo, hi, target);
  return t[1] - t[0];
}

std::string format_value(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);  // no "-0"
  return s;
}

// As many decimals as the step needs (1, 2 or 5 x 10^k: one digit), so ticks read 0.5 1.0 1.5, not 0.50.
std::string format_tick(double v, double step) {
  return format_value(v, std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9))));
}

// The figure's pixel rectangle for axes: room on the left for tick numbers and the vertical label, under it
// for the x numbers and label, on top for the title.
Frame axes_box(int width, int height, bool title, bool x_axis_labels) {
  Frame f;
  f.left = 125;
  f.right = width - 30;
  f.top = title ? 65 : 25;
  f.bottom = height - (x_axis_labels ? 80 : 25);
  return f;
}

void draw_title(Canvas& c, const std::string& title) {
  if (!title.empty()) c.text({c.width() / 2.0, 18}, title, kInk, kTitleScale, Align::kCenter);
}

// Grid lines at the ticks, under the data.
void draw_grid(Canvas& c, const Frame& f, bool x_numeric) {
  if (x_numeric)
    for (double t : x_ticks(f).at) c.line(f.to_px(t, f.y_lo), f.to_px(t, f.y_hi), kGrid);
  for (double t : y_ticks(f).at) c.line(f.to_px(f.x_lo, t), f.to_px(f.x_hi, t), kGrid);
}

// The frame, tick marks and numbers, and the axis labels, over the data.
void draw_axes(Canvas& c, const Frame& f, const std::string& x_label, const std::string& y_label,
               bool x_numbers) {
  const double pad = 10;
  if (x_numbers) {
    const Ticks xt = x_ticks(f);
    for (double t : xt.at) {
      const double x = f.to_px(t, f.y_lo).x;
      c.line({x, f.bottom}, {x, f.bottom + 6}, kInk, 2);
      c.text({x, f.bottom + pad}, format_tick(t, xt.step), kInk, kTextScale, Align::kCenter);
    }
  }
  if (!x_label.empty())
    c.text({(f.left + f.right) / 2, f.bottom + pad + 35}, x_label, kInk, kTextScale, Align::kCenter);
  const Ticks yt = y_ticks(f);
  int widest = 0;
  for (double t : yt.at) {
    const double y = f.to_px(f.x_lo, t).y;
    const std::string s = format_tick(t, yt.step);
    c.line({f.left - 6, y}, {f.left, y}, kInk, 2);
    c.text({f.left - pad, y}, s, kInk, kTextScale, Align::kEnd, Align::kCenter);
    widest = std::max(widest, Canvas::text_width(s, kTextScale));
  }
  if (!y_label.empty())  // just left of the widest number, but inside the figure
    c.text(
        {std::max(f.left - 2 * pad - widest, 3.0 + Canvas::text_height(kTextScale)), (f.top + f.bottom) / 2},
        y_label, kInk, kTextScale, Align::kEnd, Align::kCenter, true);
  c.rect({f.left, f.top}, {f.right, f.bottom}, kInk, 2);
}

struct LegendEntry {
  std::string label;
  Rgb color;
  bool patch = false;  // a filled square (polygons, shading, bars), else a line sample
  double width_px = 2, dash_px = 0;
};

// The legend goes into the corner of [left, right] x [top, bottom] that covers the fewest drawn pixels: data
// ink is whatever is neither background nor grid, so this is called after the data and before the axes.
void draw_legend(Canvas& c, const std::vector<LegendEntry>& entries, double left, double top, double right,
                 double bottom) {
  if (entries.empty()) return;
  const int row = Canvas::text_height(kTextScale) + 10, swatch = 36, pad = 10;
  int text_w = 0;
  for (const LegendEntry& e : entries) text_w = std::max(text_w, Canvas::text_width(e.label, kTextScale));
  const double w = pad * 3 + swatch + text_w, h = pad + row * static_cast<double>(entries.size());
  const Point corners[4] = {{right - w - 8, top + 8},
                            {left + 8, top + 8},
                            {right - w - 8, bottom - h - 8},
                            {left + 8, bottom - h - 8}};
  const Rgb bg = c.pixel(0, 0);
  long best_ink = -1;
  Point at = corners[0];
  for (const Point& p : corners) {
    long ink = 0;
    for (int y = std::max(0, int(p.y)); y < std::min(c.height(), int(p.y + h)); ++y)
      for (int x = std::max(0, int(p.x)); x < std::min(c.width(), int(p.x + w)); ++x)
        ink += c.pixel(x, y) != bg && c.pixel(x, y) != kGrid;
    if (best_ink < 0 || ink < best_ink) best_ink = ink, at = p;
  }
  c.fill_rect(at, {at.x + w, at.y + h}, kWhite, 0.9);
  c.rect(at, {at.x + w, at.y + h}, {120, 120, 120});
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const double y = at.y + pad / 2.0 + row * (i + 0.5);
    if (e.patch)
      c.fill_rect({at.x + pad, y - 8}, {at.x + pad + swatch, y + 8}, e.color);
    else
      c.line({at.x + pad, y}, {at.x + pad + swatch, y}, e.color, std::max(2.0, e.width_px), e.dash_px);
    c.text({at.x + 2 * pad + swatch, y}, e.label, kInk, kTextScale, Align::kStart, Align::kCenter);
  }
}

void add_patch_entry(std::vector<LegendEntry>& entries, const std::string& label, Rgb color) {
  const auto same = [&](const LegendEntry& e) { return e.label == label; };
  if (!label.empty() && std::none_of(entries.begin(), entries.end(), same))
    entries.push_back({label, color, true});
}

void add_series_entries(std::vector<LegendEntry>& entries, const std::vector<Series>& series) {
  for (const Series& s : series)
    if (!s.label.empty()) entries.push_back({s.label, s.color, false, s.width_px, s.dash_px});
}

// A series as polylines in pixels, broken wherever a point is not finite.
void draw_series(Canvas& c, const Frame& f, const Series& s) {
  std::vector<Point> run;
  const auto flush = [&] {
    c.polyline(run, s.color, s.width_px, s.dash_px);
    run.clear();
  };
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (finite(s.x[i]) && finite(s.y[i]))
      run.push_back(f.to_px(s.x[i], s.y[i]));
    else if (!run.empty())
      flush();
  }
  if (!run.empty()) flush();
}

void draw_marker(Canvas& c, Point p, const Marker& m) {
  c.fill_circle(p, 7, m.color);
  c.circle(p, 7, kWhite, 2);
  if (m.label.empty()) return;
  const Point at{p.x + 11, p.y - 9};
  // A pale backing keeps the label readable over lines and obstacles.
  c.fill_rect({at.x - 2, at.y - 2}, {at.x + Canvas::text_width(m.label, kTextScale) + 2, at.y + 16}, kWhite,
              0.75);
  c.text(at, m.label, kInk, kTextScale);
}

}  // namespace

Rgb palette(std::size_t i) {
  static const Rgb kTab10[10] = {{31, 119, 180},  {255, 127, 14}, {44, 160, 44},   {214, 39, 40},
                                 {148, 103, 189}, {140, 86, 75},  {227, 119, 194}, {127, 127, 127},
                                 {188, 189, 34},  {23, 190, 207}};
  return kTab10[i % 10];
}

// ---- Canvas ----

Canvas::Canvas(int width, int height, Rgb background)
    : width_(width), height_(height), clip_x1_(width), clip_y1_(height) {
  if (width <= 0 || height <= 0)
    throw Error("canvas size " + std::to_string(width) + " x " + std::to_string(height) + " px is empty");
  rgb_.resize(static_cast<std::size_t>(width) * height * 3);
  for (std::size_t i = 0; i < rgb_.size(); i += 3)
    rgb_[i] = background.r, rgb_[i + 1] = background.g, rgb_[i + 2] = background.b;
}

Rgb Canvas::pixel(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_)
    throw Error("pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") is outside the " +
                std::to_string(width_) + " x " + std::to_string(height_) + " canvas");
  const std::uint8_t* p = &rgb_[(static_cast<std::size_t>(y) * width_ + x) * 3];
  return {p[0], p[1], p[2]};
}

void Canvas::save_png(const std::string& path) const {
  write_png(path, width_, height_, rgb_);
}

void Canvas::clip(Point a, Point b) {
  clip_x0_ = index_in(std::min(a.x, b.x), 0, width_),
  clip_x1_ = index_in(std::ceil(std::max(a.x, b.x)), 0, width_);
  clip_y0_ = index_in(std::min(a.y, b.y), 0, height_),
  clip_y1_ = index_in(std::ceil(std::max(a.y, b.y)), 0, height_);
}

void Canvas::unclip() {
  clip_x0_ = clip_y0_ = 0, clip_x1_ = width_, clip_y1_ = height_;
}

void Canvas::set(int x, int y, Rgb c, double opacity) {
  if (x < clip_x0_ || y < clip_y0_ || x >= clip_x1_ || y >= clip_y1_) return;
  std::uint8_t* p = &rgb_[(static_cast<std::size_t>(y) * width_ + x) * 3];
  const Rgb out = opacity >= 1 ? c : mix({p[0], p[1], p[2]}, c, opacity);
  p[0] = out.r, p[1] = out.g, p[2] = out.b;
}

void Canvas::line(Point a, Point b, Rgb c, double width_px, double dash_px) {
  polyline({a, b}, c, width_px, dash_px);
}

void Canvas::polyline(const std::vector<Point>& points, Rgb c, double width_px, double dash_px) {
  if (points.size() == 1) fill_circle(points[0], width_px / 2, c);
  if (points.size() < 2) return;
  if (!(dash_px > 0)) return stroke(points, c, width_px);
  // The arc length from the start, modulo one dash and one gap, says on or off. Only the part of each segment
  // on the canvas is walked, so a far-away point costs nothing.
  const double margin = width_px / 2 + 2;
  double s = 0;  // arc length at the segment's start
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Point a = points[i - 1], b = points[i];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    Point ca = a, cb = b;
    if (len > 0 && finite(a) && finite(b) &&
        clip_segment(ca, cb, -margin, -margin, width_ + margin, height_ + margin)) {
      const double t1 = std::hypot(cb.x - a.x, cb.y - a.y);
      const auto at = [&](double t) {
        return Point{a.x + (b.x - a.x) * t / len, a.y + (b.y - a.y) * t / len};
      };
      for (double t = std::hypot(ca.x - a.x, ca.y - a.y); t < t1;) {
        const double phase = std::fmod(s + t, 2 * dash_px);
        const double next = t + (phase < dash_px ? dash_px : 2 * dash_px) - phase;
        if (phase < dash_px) stroke({at(t), at(std::min(next, t1))}, c, width_px);
        t = next;
      }
    }
    s += len;
  }
}

void Canvas::stroke(const std::vector<Point>& points, Rgb c, double width_px) {
  const double r = width_px / 2, margin = r + 2;
  for (std::size_t i = 1; i < points.size(); ++i) {
    Point a = points[i - 1], b = points[i];
    if (!finite(a) || !finite(b) || !clip_segment(a, b, -margin, -margin, width_ + margin, height_ + margin))
      continue;
    if (width_px <= 1.5) {  // one pixel wide: step along the major axis
      const double dx = b.x - a.x, dy = b.y - a.y;
      const int n = std::max(1, static_cast<int>(std::ceil(std::max(std::abs(dx), std::abs(dy)))));
      for (int k = 0; k <= n; ++k)
        set(static_cast<int>(std::floor(a.x + dx * k / n)), static_cast<int>(std::floor(a.y + dy * k / n)),
            c);
      continue;
    }
    // Wide: the segment's rectangle, with round joins and caps from a disc at each end.
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    if (len > 0) {
      const double nx = -(b.y - a.y) / len * r, ny = (b.x - a.x) / len * r;
      fill_polygon({{a.x + nx, a.y + ny}, {b.x + nx, b.y + ny}, {b.x - nx, b.y - ny}, {a.x - nx, a.y - ny}},
                   c);
    }
    fill_circle(a, r, c);
    fill_circle(b, r, c);
  }
}

void Canvas::fill_polygon(const std::vector<Point>& points, Rgb c, double opacity) {
  if (points.size() < 3 || !std::all_of(points.begin(), points.end(), [](Point p) { return finite(p); }))
    return;
  double y_min = points[0].y, y_max = points[0].y;
  for (const Point& p : points) y_min = std::min(y_min, p.y), y_max = std::max(y_max, p.y);
  const int row0 = index_in(y_min, clip_y0_, clip_y1_), row1 = index_in(y_max, clip_y0_ - 1, clip_y1_ - 1);
  std::vector<double> xs;
  for (int y = row0; y <= row1; ++y) {
    // Pixels whose centres are inside: crossings of the row's centre line, paired up (even-odd).
    const double yc = y + 0.5;
    xs.clear();
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Point a = points[i], b = points[(i + 1) % points.size()];
      if ((a.y <= yc) != (b.y <= yc)) xs.push_back(a.x + (yc - a.y) * (b.x - a.x) / (b.y - a.y));
    }
    std::sort(xs.begin(), xs.end());
    for (std::size_t i = 0; i + 1 < xs.size(); i += 2) {
      const int x0 = index_in(std::ceil(xs[i] - 0.5), clip_x0_, clip_x1_);
      const int x1 = index_in(std::ceil(xs[i + 1] - 0.5) - 1, clip_x0_ - 1, clip_x1_ - 1);
      for (int x = x0; x <= x1; ++x) set(x, y, c, opacity);
    }
  }
}

void Canvas::polygon(const std::vector<Point>& points, Rgb c, double width_px) {
  if (points.empty()) return;
  std::vector<Point> closed = points;
  closed.push_back(points[0]);
  polyline(closed, c, width_px);
}

void Canvas::fill_rect(Point a, Point b, Rgb c, double opacity) {
  fill_polygon({a, {b.x, a.y}, b, {a.x, b.y}}, c, opacity);
}

void Canvas::rect(Point a, Point b, Rgb c, double width_px) {
  polygon({a, {b.x, a.y}, b, {a.x, b.y}}, c, width_px);
}

void Canvas::fill_circle(Point centre, double radius, Rgb c) {
  circle(centre, radius / 2, c, radius);
}

void Canvas::circle(Point centre, double radius, Rgb c, double width_px) {
  // The ring of pixel centres within width_px / 2 of the circle (a disc when it reaches the centre).
  const double outer = radius + width_px / 2, inner = radius - width_px / 2;
  if (!finite(centre) || !std::isfinite(outer)) return;
  if (outer < 0.5) return set(index_in(centre.x, -1, width_), index_in(centre.y, -1, height_), c);
  const int x0 = index_in(centre.x - outer, clip_x0_, clip_x1_),
            x1 = index_in(centre.x + outer, -1, clip_x1_ - 1);
  const int y0 = index_in(centre.y - outer, clip_y0_, clip_y1_),
            y1 = index_in(centre.y + outer, -1, clip_y1_ - 1);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const double d = std::hypot(x + 0.5 - centre.x, y + 0.5 - centre.y);
      if (d <= outer && d >= inner) set(x, y, c);
    }
}

void Canvas::text(Point at, const std::string& s, Rgb c, int scale, Align h, Align v, bool vertical) {
  if (scale < 1) throw Error("text scale must be >= 1, not " + std::to_string(scale));
  const double along = text_width(s, scale), across = text_height(scale);
  const double box_w = vertical ? across : along, box_h = vertical ? along : across;
  const auto offset = [](Align a, double size) {
    return a == Align::kStart ? 0.0 : a == Align::kCenter ? -size / 2 : -size;
  };
  if (!finite(at)) return;
  const int left = index_in(at.x + offset(h, box_w) + 0.5, -(1 << 20), 1 << 20);  // rounded
  const int top = index_in(at.y + offset(v, box_h) + 0.5, -(1 << 20), 1 << 20);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const unsigned char ch = static_cast<unsigned char>(s[i]);
    const std::uint8_t* glyph = kFont[(ch < 32 || ch > 126 ? '?' : ch) - 32];
    for (int col = 0; col < 5; ++col)
      for (int row = 0; row < 8; ++row) {
        if (!((glyph[col] >> row) & 1)) continue;
        const int u = (static_cast<int>(i) * 6 + col) * scale, w = row * scale;  // along, down the text
        // Turned counter-clockwise, the text runs up the image and its "down" points right.
        const int bx = vertical ? left + w : left + u;
        const int by = vertical ? top + static_cast<int>(box_h) - u - scale : top + w;
        for (int dy = 0; dy < scale; ++dy)
          for (int dx = 0; dx < scale; ++dx) set(bx + dx, by + dy, c);
      }
  }
}

// ---- ticks ----

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!finite(lo) || !finite(hi) || !(lo < hi))
    throw Error("nice_ticks: [" + std::to_string(lo) + ", " + std::to_string(hi) + "] is not a finite range");
  const double raw = (hi - lo) / std::max(1, target);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * magnitude;
  for (double m : {1.0, 2.0, 5.0})
    if (m * magnitude >= raw * (1 - 1e-9)) {
      step = m * magnitude;
      break;
    }
  // Tick k sits at k * step: no accumulated error, and 0 is exactly 0. The epsilon keeps 0.6 / 0.2 from
  // flooring to 2.
  const long k0 = static_cast<long>(std::floor(lo / step + 1e-9)),
             k1 = static_cast<long>(std::ceil(hi / step - 1e-9));
  std::vector<double> ticks;
  for (long k = k0; k <= k1; ++k) ticks.push_back(k * step);
  return ticks;
}

// ---- figures ----

Rendered render_xy(const PlotSpec& spec) {
  check_size(spec.width, spec.height, "plot_xy");
  if (spec.series.empty() && spec.polygons.empty() && spec.markers.empty())
    throw Error("plot_xy: nothing to draw (no series, polygons or markers)");
  Extent ex, ey;
  for (const Series& s : spec.series) {
    check_series(s, false, "plot_xy");
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (finite(s.x[i]) && finite(s.y[i])) ex.add(s.x[i]), ey.add(s.y[i]);
  }
  for (const FilledPolygon& p : spec.polygons) {
    if (p.x.size() != p.y.size() || p.x.size() < 3)
      throw Error("plot_xy: polygon " + name_of(p.label) + " needs >= 3 vertices with as many x as y values");
    for (std::size_t i = 0; i < p.x.size(); ++i) {
      if (!finite(p.x[i]) || !finite(p.y[i]))  // a shape, not a measurement: a missing vertex is an error
        throw Error("plot_xy: polygon " + name_of(p.label) + " has a non-finite vertex");
      ex.add(p.x[i]), ey.add(p.y[i]);
    }
  }
  for (const Marker& m : spec.markers)
    if (finite(m.x) && finite(m.y)) ex.add(m.x), ey.add(m.y);
  if (ex.empty()) throw Error("plot_xy: no finite data point to draw");

  Frame f = axes_box(spec.width, spec.height, !spec.title.empty(), true);
  resolve(spec.x_range, ex, f.x_lo, f.x_hi, "plot_xy: x");
  resolve(spec.y_range, ey, f.y_lo, f.y_hi, "plot_xy: y");
  if (spec.equal_aspect) {  // widen the axis with more pixels per unit about its centre
    const double s = std::min(f.px_per_x(), f.px_per_y());
    const double cx = (f.x_lo + f.x_hi) / 2, hx = (f.right - f.left) / s / 2;
    const double cy = (f.y_lo + f.y_hi) / 2, hy = (f.bottom - f.top) / s / 2;
    f.x_lo = cx - hx, f.x_hi = cx + hx, f.y_lo = cy - hy, f.y_hi = cy + hy;
  }

  Canvas c(spec.width, spec.height);
  draw_grid(c, f, true);
  c.clip({f.left, f.top}, {f.right, f.bottom});
  std::vector<LegendEntry> legend;
  for (const FilledPolygon& p : spec.polygons) {
    std::vector<Point> px;
    for (std::size_t i = 0; i < p.x.size(); ++i) px.push_back(f.to_px(p.x[i], p.y[i]));
    c.fill_polygon(px, p.color);
    c.polygon(px, mix(p.color, kInk, 0.4));
    add_patch_entry(legend, p.label, p.color);
  }
  for (const Series& s : spec.series) draw_series(c, f, s);
  for (const Marker& m : spec.markers)
    if (finite(m.x) && finite(m.y)) draw_marker(c, f.to_px(m.x, m.y), m);
  add_series_entries(legend, spec.series);
  draw_legend(c, legend, f.left, f.top, f.right, f.bottom);
  c.unclip();
  draw_axes(c, f, spec.x_label, spec.y_label, true);
  draw_title(c, spec.title);
  return {std::move(c), {f}};
}

Rendered render_time_series(const TimeSeriesSpec& spec) {
  check_size(spec.width, spec.height, "plot_time_series");
  if (spec.panels.empty()) throw Error("plot_time_series: no panels");
  Extent ex;
  for (const Panel& p : spec.panels) {
    if (p.series.empty()) throw Error("plot_time_series: panel '" + p.y_label + "' has no series");
    for (const Series& s : p.series) {
      check_series(s, false, "plot_time_series");
      for (std::size_t i = 0; i < s.x.size(); ++i)
        if (finite(s.y[i])) ex.add(s.x[i]);
    }
  }
  if (ex.empty()) throw Error("plot_time_series: no finite data point to draw");
  for (const Interval& iv : spec.shaded)
    if (!(iv.lo <= iv.hi))
      throw Error("plot_time_series: shaded interval [" + std::to_string(iv.lo) + ", " +
                  std::to_string(iv.hi) + "] is reversed or not finite");

  const Frame outer = axes_box(spec.width, spec.height, !spec.title.empty(), true);
  const double gap = 25, n = static_cast<double>(spec.panels.size());
  const double panel_h = (outer.bottom - outer.top - gap * (n - 1)) / n;
  if (panel_h < 60)
    throw Error("plot_time_series: " + std::to_string(spec.panels.size()) + " panels do not fit in " +
                std::to_string(spec.height) + " px");
  Canvas c(spec.width, spec.height);
  std::vector<Frame> frames;
  for (std::size_t k = 0; k < spec.panels.size(); ++k) {
    const Panel& panel = spec.panels[k];
    const bool last = k + 1 == spec.panels.size();
    Frame f = outer;
    f.top = outer.top + k * (panel_h + gap);
    f.bottom = f.top + panel_h;
    resolve(spec.x_range, ex, f.x_lo, f.x_hi, "plot_time_series: x");
    Extent ey;
    for (const Series& s : panel.series)
      for (std::size_t i = 0; i < s.x.size(); ++i)
        if (finite(s.x[i])) ey.add(s.y[i]);
    resolve(panel.y_range, ey, f.y_lo, f.y_hi, ("plot_time_series: panel '" + panel.y_label + "' y").c_str());

    c.clip({f.left, f.top}, {f.right, f.bottom});
    for (const Interval& iv : spec.shaded)
      c.fill_rect(f.to_px(iv.lo, f.y_lo), f.to_px(iv.hi, f.y_hi), spec.shade_color);
    c.unclip();
    draw_grid(c, f, true);
    c.clip({f.left, f.top}, {f.right, f.bottom});
    for (const Series& s : panel.series) draw_series(c, f, s);
    std::vector<LegendEntry> legend;
    if (k == 0 && !spec.shaded.empty()) add_patch_entry(legend, spec.shade_label, spec.shade_color);
    add_series_entries(legend, panel.series);
    draw_legend(c, legend, f.left, f.top, f.right, f.bottom);
    c.unclip();
    draw_axes(c, f, last ? spec.x_label : "", panel.y_label, last);
    frames.push_back(f);
  }
  draw_title(c, spec.title);
  return {std::move(c), std::move(frames)};
}

Rendered render_bars(const BarSpec& spec) {
  check_size(spec.width, spec.height, "plot_bars");
  if (spec.categories.empty() || spec.groups.empty())
    throw Error("plot_bars: needs >= 1 category and >= 1 group");
  Extent ev;
  for (const BarGroup& g : spec.groups) {
    if (g.values.size() != spec.categories.size())
      throw Error("plot_bars: group " + name_of(g.label) + " has " + std::to_string(g.values.size()) +
                  " values for " + std::to_string(spec.categories.size()) + " categories");
    for (double v : g.values) ev.add(v);
  }
  if (ev.empty()) throw Error("plot_bars: no finite value to draw");
  Frame f = axes_box(spec.width, spec.height, !spec.title.empty(), true);
  f.x_lo = 0, f.x_hi = static_cast<double>(spec.categories.size());
  // Bars grow from 0, so 0 stays on the axis; the far side gets room for the value labels.
  const double span = std::max(ev.hi, 0.0) - std::min(ev.lo, 0.0);
  const double pad = span > 0 ? 0.12 * span : 1;
  f.y_lo = finite(spec.y_range.lo) ? spec.y_range.lo : ev.lo < 0 ? ev.lo - pad : 0;
  f.y_hi = finite(spec.y_range.hi) ? spec.y_range.hi : ev.hi > 0 ? ev.hi + pad : 0;
  if (!(f.y_lo < f.y_hi)) throw Error("plot_bars: y range is empty");

  Canvas c(spec.width, spec.height);
  draw_grid(c, f, false);
  c.clip({f.left, f.top}, {f.right, f.bottom});
  const double groups = static_cast<double>(spec.groups.size()), bar = 0.8 / groups;
  // Value labels at the text size when the widest fits over its bar, else at the smallest.
  int widest = 0;
  for (const BarGroup& group : spec.groups)
    for (double v : group.values)
      if (finite(v) && spec.value_decimals >= 0)
        widest = std::max(widest, Canvas::text_width(format_value(v, spec.value_decimals), kTextScale));
  const int value_scale = bar * f.px_per_x() >= widest + 4 ? kTextScale : 1;
  std::vector<LegendEntry> legend;
  for (std::size_t g = 0; g < spec.groups.size(); ++g) {
    const BarGroup& group = spec.groups[g];
    for (std::size_t i = 0; i < spec.categories.size(); ++i) {
      const double v = group.values[i], x0 = i + 0.1 + g * bar;
      if (!finite(v)) {  // say so: a missing bar would read as zero
        const Point base = f.to_px(x0 + bar / 2, std::max(0.0, f.y_lo));
        c.text({base.x, base.y - 4}, "n/a", kInk, value_scale, Align::kCenter, Align::kEnd);
        continue;
      }
      c.fill_rect(f.to_px(x0, 0), f.to_px(x0 + bar, v), group.color);
      if (spec.value_decimals >= 0) {
        const Point top = f.to_px(x0 + bar / 2, v);
        c.text({top.x, top.y + (v >= 0 ? -4 : 4)}, format_value(v, spec.value_decimals), kInk, value_scale,
               Align::kCenter, v >= 0 ? Align::kEnd : Align::kStart);
      }
    }
    add_patch_entry(legend, group.label, group.color);
  }
  c.line(f.to_px(0, 0), f.to_px(f.x_hi, 0), kInk, 1);
  draw_legend(c, legend, f.left, f.top, f.right, f.bottom);
  c.unclip();
  for (std::size_t i = 0; i < spec.categories.size(); ++i)
    c.text({f.to_px(i + 0.5, 0).x, f.bottom + 10}, spec.categories[i], kInk, kTextScale, Align::kCenter);
  draw_axes(c, f, "", spec.y_label, false);
  draw_title(c, spec.title);
  return {std::move(c), {f}};
}

// ---- 3D ----

namespace {

struct Vec3 {
  double x, y, z;
};
Vec3 operator-(Vec3 a, Vec3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
double dot(Vec3 a, Vec3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

// An orthographic camera: right, up and towards-the-viewer unit vectors, and the pixel fit.
struct View {
  Vec3 right, up, toward;
  double scale = 1, cx = 0, cy = 0;  // pixels per metre; pixel position of the origin
  Point px(Vec3 p) const { return {cx + scale * dot(p, right), cy - scale * dot(p, up)}; }
  double depth(Vec3 p) const { return dot(p, toward); }  // larger is nearer
};

// Something to paint, at its mean depth: a face (filled and/or outlined) or a line segment.
struct Primitive {
  std::vector<Point> points;
  double depth = 0;
  Rgb fill, edge;
  bool filled = false, outlined = true;
  double width_px = 1, opacity = 1;
};

// Faces of a convex solid given its vertices (index lists, counter-clockwise seen from outside).
void add_solid(std::vector<Primitive>& out, const View& view, const Plot3dSpec& spec,
               const std::vector<Vec3>& v, const std::vector<std::vector<int>>& faces, Rgb color,
               bool seam_edges) {
  const Vec3 light = {-0.35, -0.45, 0.82};
  for (const std::vector<int>& face : faces) {
    const Vec3 a = v[face[0]], b = v[face[1]], c = v[face[2]];
    const Vec3 e1 = b - a, e2 = c - a;
    Vec3 n = {e1.y * e2.z - e1.z * e2.y, e1.z * e2.x - e1.x * e2.z, e1.x * e2.y - e1.y * e2.x};
    const double len = std::sqrt(dot(n, n));
    n = {n.x / len, n.y / len, n.z / len};
    if (spec.filled && dot(n, view.toward) <= 0) continue;  // back face: hidden behind the front ones
    Primitive p;
    double depth = 0;
    for (int i : face) p.points.push_back(view.px(v[i])), depth += view.depth(v[i]);
    p.depth = depth / face.size();
    // Lambert shading with ambient light, so faces of one box stay distinguishable.
    p.fill = mix(kInk, color, 0.55 + 0.45 * std::max(0.0, dot(n, light)));
    p.edge = mix(color, kInk, 0.5);
    p.filled = spec.filled;
    p.outlined = !spec.filled || seam_edges;
    p.opacity = spec.face_opacity;
    out.push_back(std::move(p));
  }
}

}  // namespace

Rendered render_3d(const Plot3dSpec& spec) {
  check_size(spec.width, spec.height, "plot_3d");
  if (spec.series.empty() && spec.boxes.empty() && spec.cylinders.empty() && spec.markers.empty())
    throw Error("plot_3d: nothing to draw (no series, boxes, cylinders or markers)");
  if (!(spec.face_opacity > 0 && spec.face_opacity <= 1))
    throw Error("plot_3d: face_opacity must be in (0, 1]");
  Extent ex, ey, ez;
  ez.add(spec.ground_z);
  const auto add = [&](double x, double y, double z) {
    if (finite(x) && finite(y) && finite(z)) ex.add(x), ey.add(y), ez.add(z);
  };
  for (const Series& s : spec.series) {
    check_series(s, true, "plot_3d");
    for (std::size_t i = 0; i < s.x.size(); ++i) add(s.x[i], s.y[i], s.z[i]);
  }
  std::vector<std::vector<Vec3>> box_corners;
  for (const Box3d& b : spec.boxes) {
    if (!(b.sx > 0 && b.sy > 0 && b.sz > 0) || !finite(b.cx + b.cy + b.cz + b.yaw))
      throw Error("plot_3d: box " + name_of(b.label) + " needs a finite centre and positive sizes");
    std::vector<Vec3> v;
    const double c = std::cos(b.yaw), s = std::sin(b.yaw);
    for (int k = 0; k < 8; ++k) {  // bit 0: +x, bit 1: +y, bit 2: +z
      const double lx = (k & 1 ? 0.5 : -0.5) * b.sx, ly = (k & 2 ? 0.5 : -0.5) * b.sy;
      v.push_back({b.cx + c * lx - s * ly, b.cy + s * lx + c * ly, b.cz + (k & 4 ? 0.5 : -0.5) * b.sz});
      add(v.back().x, v.back().y, v.back().z);
    }
    box_corners.push_back(std::move(v));
  }
  for (const Cylinder3d& cy : spec.cylinders) {
    if (!(cy.radius > 0 && cy.z_lo < cy.z_hi) || !finite(cy.cx + cy.cy))
      throw Error("plot_3d: cylinder " + name_of(cy.label) +
                  " needs a finite centre, radius > 0, z_lo < z_hi");
    add(cy.cx - cy.radius, cy.cy - cy.radius, cy.z_lo);
    add(cy.cx + cy.radius, cy.cy + cy.radius, cy.z_hi);
  }
  for (const Marker& m : spec.markers) add(m.x, m.y, m.z);
  if (ex.empty()) throw Error("plot_3d: no finite data point to draw");

  // The ground grid ends on ticks that cover the data; the z axis runs from the ground to the top tick.
  double x_lo, x_hi, y_lo, y_hi, z_lo, z_hi;
  resolve({}, ex, x_lo, x_hi, "plot_3d: x");
  resolve({}, ey, y_lo, y_hi, "plot_3d: y");
  // One cell size for both axes, so the grid's squares stay square.
  const double step_xy = std::max(tick_step(x_lo, x_hi, 6), tick_step(y_lo, y_hi, 6));
  const long ix0 = std::lround(std::floor(x_lo / step_xy)), ix1 = std::lround(std::ceil(x_hi / step_xy));
  const long iy0 = std::lround(std::floor(y_lo / step_xy)), iy1 = std::lround(std::ceil(y_hi / step_xy));
  x_lo = ix0 * step_xy, x_hi = ix1 * step_xy, y_lo = iy0 * step_xy, y_hi = iy1 * step_xy;
  resolve({spec.ground_z, kAuto}, ez, z_lo, z_hi, "plot_3d: z");
  std::vector<double> zt = nice_ticks(z_lo, z_hi, 4);
  z_hi = zt.back();
  zt.erase(std::remove_if(zt.begin(), zt.end(), [&](double t) { return t < z_lo - 1e-9; }), zt.end());

  const double az = spec.azimuth_deg * kPi / 180, el = spec.elevation_deg * kPi / 180;
  View view;
  view.toward = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
  view.right = {-std::sin(az), std::cos(az), 0};
  view.up = {-std::sin(el) * std::cos(az), -std::sin(el) * std::sin(az), std::cos(el)};
  // Fit the bounding box's projection into the figure, leaving room for the labels around it.
  Extent sr, su;
  for (int k = 0; k < 8; ++k) {
    const Vec3 p = {k & 1 ? x_hi : x_lo, k & 2 ? y_hi : y_lo, k & 4 ? z_hi : z_lo};
    sr.add(dot(p, view.right)), su.add(dot(p, view.up));
  }
  const double top = spec.title.empty() ? 40 : 80, margin = 110;
  view.scale =
      std::min((spec.width - 2 * margin) / (sr.hi - sr.lo), (spec.height - top - margin) / (su.hi - su.lo));
  view.cx = spec.width / 2.0 - view.scale * (sr.lo + sr.hi) / 2;
  view.cy = top + (spec.height - top - margin) / 2.0 + view.scale * (su.lo + su.hi) / 2;

  Canvas c(spec.width, spec.height);
  const double g = spec.ground_z;
  c.fill_polygon({view.px({x_lo, y_lo, g}), view.px({x_hi, y_lo, g}), view.px({x_hi, y_hi, g}),
                  view.px({x_lo, y_hi, g})},
                 {246, 246, 246});
  for (long i = ix0; i <= ix1; ++i)
    c.line(view.px({i * step_xy, y_lo, g}), view.px({i * step_xy, y_hi, g}), kGrid);
  for (long i = iy0; i <= iy1; ++i)
    c.line(view.px({x_lo, i * step_xy, g}), view.px({x_hi, i * step_xy, g}), kGrid);

  // Tick numbers along the grid's edges nearest the viewer, pushed outwards by a fraction of a cell.
  const double off = 0.35 * step_xy;
  const double y_edge = view.depth({0, y_lo, 0}) > view.depth({0, y_hi, 0}) ? y_lo : y_hi;
  const double x_edge = view.depth({x_lo, 0, 0}) > view.depth({x_hi, 0, 0}) ? x_lo : x_hi;
  const double y_out = y_edge == y_lo ? -off : off, x_out = x_edge == x_lo ? -off : off;
  for (long i = ix0; i <= ix1; ++i)
    c.text(view.px({i * step_xy, y_edge + y_out, g}), format_tick(i * step_xy, step_xy), kInk, kTextScale,
           Align::kCenter, Align::kCenter);
  for (long i = iy0; i <= iy1; ++i)
    c.text(view.px({x_edge + x_out, i * step_xy, g}), format_tick(i * step_xy, step_xy), kInk, kTextScale,
           Align::kCenter, Align::kCenter);
  c.text(view.px({(x_lo + x_hi) / 2, y_edge + 3.5 * y_out, g}), spec.x_label, kInk, kTextScale,
         Align::kCenter, Align::kCenter);
  c.text(view.px({x_edge + 3.5 * x_out, (y_lo + y_hi) / 2, g}), spec.y_label, kInk, kTextScale,
         Align::kCenter, Align::kCenter);
  // The z axis stands at the grid corner leftmost in the image, beside the data rather than over it.
  Vec3 corner = {x_lo, y_lo, g};
  for (const Vec3& p : {Vec3{x_hi, y_lo, g}, Vec3{x_lo, y_hi, g}, Vec3{x_hi, y_hi, g}})
    if (view.px(p).x < view.px(corner).x) corner = p;
  c.line(view.px(corner), view.px({corner.x, corner.y, z_hi}), kInk, 2);
  for (double t : zt) {
    const Point p = view.px({corner.x, corner.y, t});
    c.line({p.x - 6, p.y}, p, kInk, 2);
    c.text({p.x - 10, p.y}, format_tick(t, zt[1] - zt[0]), kInk, kTextScale, Align::kEnd, Align::kCenter);
  }
  const Point z_top = view.px({corner.x, corner.y, z_hi});
  c.text({z_top.x, z_top.y - 14}, spec.z_label, kInk, kTextScale, Align::kCenter, Align::kEnd);

  // Painter's algorithm over faces and path segments together, farthest first.
  std::vector<Primitive> prims;
  const std::vector<std::vector<int>> box_faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                                   {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  std::vector<LegendEntry> legend;
  for (std::size_t i = 0; i < spec.boxes.size(); ++i) {
    add_solid(prims, view, spec, box_corners[i], box_faces, spec.boxes[i].color, true);
    add_patch_entry(legend, spec.boxes[i].label, spec.boxes[i].color);
  }
  for (const Cylinder3d& cy : spec.cylinders) {
    constexpr int kSides = 32;
    std::vector<Vec3> v;
    for (int k = 0; k < kSides; ++k) {
      const double a = 2 * kPi * k / kSides;
      const double x = cy.cx + cy.radius * std::cos(a), y = cy.cy + cy.radius * std::sin(a);
      v.push_back({x, y, cy.z_lo}), v.push_back({x, y, cy.z_hi});
    }
    std::vector<std::vector<int>> sides, bottom(1), top(1);
    for (int k = 0; k < kSides; ++k) {
      const int n = (k + 1) % kSides;
      sides.push_back({2 * k, 2 * n, 2 * n + 1, 2 * k + 1});
      bottom[0].push_back(2 * (kSides - 1 - k));
      top[0].push_back(2 * k + 1);
    }
    add_solid(prims, view, spec, v, sides, cy.color, false);  // no seams: it is round
    add_solid(prims, view, spec, v, bottom, cy.color, true);
    add_solid(prims, view, spec, v, top, cy.color, true);
    add_patch_entry(legend, cy.label, cy.color);
  }
  for (const Series& s : spec.series) {
    for (std::size_t i = 1; i < s.x.size(); ++i) {
      const Vec3 a = {s.x[i - 1], s.y[i - 1], s.z[i - 1]}, b = {s.x[i], s.y[i], s.z[i]};
      if (!finite(a.x + a.y + a.z + b.x + b.y + b.z)) continue;
      Primitive p;
      p.points = {view.px(a), view.px(b)};
      p.depth = (view.depth(a) + view.depth(b)) / 2;
      p.edge = s.color;
      p.width_px = s.width_px;
      prims.push_back(std::move(p));
    }
  }
  add_series_entries(legend, spec.series);
  for (LegendEntry& e : legend) e.dash_px = 0;  // paths are drawn solid in 3D
  std::stable_sort(prims.begin(), prims.end(),
                   [](const Primitive& a, const Primitive& b) { return a.depth < b.depth; });
  for (const Primitive& p : prims) {
    if (p.points.size() == 2) {
      c.line(p.points[0], p.points[1], p.edge, p.width_px);
      continue;
    }
    if (p.filled) c.fill_polygon(p.points, p.fill, p.opacity);
    if (p.outlined) c.polygon(p.points, p.edge, 1);
  }
  for (const Marker& m : spec.markers)  // last: a label must not hide behind an obstacle
    if (finite(m.x) && finite(m.y) && finite(m.z)) draw_marker(c, view.px({m.x, m.y, m.z}), m);
  draw_legend(c, legend, 10, top - 10, spec.width - 10, spec.height - 10);
  draw_title(c, spec.title);
  return {std::move(c), {}};
}

// ---- files ----

void plot_xy(const std::string& png_path, const PlotSpec& spec) {
  render_xy(spec).canvas.save_png(png_path);
}
void plot_time_series(const std::string& png_path, const TimeSeriesSpec& spec) {
  render_time_series(spec).canvas.save_png(png_path);
}
void plot_3d(const std::string& png_path, const Plot3dSpec& spec) {
  render_3d(spec).canvas.save_png(png_path);
}
void plot_bars(const std::string& png_path, const BarSpec& spec) {
  render_bars(spec).canvas.save_png(png_path);
}

}  // namespace emma::cli
