#include "surface.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <ostream>

#include "emma/kernel/errors.hpp"
#include "emma/kernel/files.hpp"

namespace emma::cli {
namespace {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;

// Cairo keeps geometry in 24.8 fixed point: a coordinate beyond about 8e6 px wraps around. Everything drawn
// is clipped to this band around the image first, which is wider than any line is thick.
constexpr double kGuard = 100;

bool finite(Point p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

void check_status(cairo_status_t status, const std::string& what) {
  if (status != CAIRO_STATUS_SUCCESS) throw Error(what + ": Cairo: " + cairo_status_to_string(status));
}

cairo_status_t write_to_stream(void* stream, const unsigned char* data, unsigned int length) {
  auto& out = *static_cast<std::ostream*>(stream);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(length));
  return out ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

// `source` painted over white into a new RGB image: what a PNG holds, and what pixels are read from.
SurfacePtr flatten(cairo_surface_t* source, int width, int height) {
  SurfacePtr image(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height));
  cairo_t* cr = cairo_create(image.get());
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_source_surface(cr, source, 0, 0);
  cairo_paint(cr);
  const cairo_status_t status = cairo_status(cr);
  cairo_destroy(cr);
  check_status(status, "figure");
  cairo_surface_flush(image.get());
  return image;
}

Raster read_pixels(cairo_surface_t* image) {  // an RGB24 image surface
  const int w = cairo_image_surface_get_width(image), h = cairo_image_surface_get_height(image);
  const int stride = cairo_image_surface_get_stride(image);
  const unsigned char* data = cairo_image_surface_get_data(image);
  std::vector<std::uint8_t> rgb;
  rgb.reserve(static_cast<std::size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < w; ++x)  // 0x00RRGGBB in native byte order
      rgb.insert(rgb.end(), {std::uint8_t(row[x] >> 16), std::uint8_t(row[x] >> 8), std::uint8_t(row[x])});
  }
  return Raster(w, h, std::move(rgb));
}

void write_png(cairo_surface_t* image, const std::string& path) {
  write_file_atomically(path, [&](std::ostream& out) {
    check_status(cairo_surface_write_to_png_stream(image, write_to_stream, &out), "PNG " + path);
  });
}

// Liang-Barsky: clips segment ab to the rectangle; false when nothing is left.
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

// Sutherland-Hodgman against the rectangle, one side at a time: the part of the polygon inside it, exact
// inside (edges along the rectangle may be added, which lie outside the image).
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

// Cairo refuses invalid UTF-8 by putting the whole context into an error state: such bytes become '?', as
// do control characters.
std::string printable(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    bool valid = n > 0 && i + n <= s.size() && !(n == 1 && c < 0x20);
    for (std::size_t k = 1; valid && k < n; ++k) valid = (static_cast<unsigned char>(s[i + k]) >> 6) == 0x2;
    out += valid ? s.substr(i, n) : "?";
    i += valid ? n : 1;
  }
  return out;
}

}  // namespace

// ---- Raster ----

Raster::Raster(int width, int height, std::vector<std::uint8_t> rgb)
    : width_(width), height_(height), rgb_(std::move(rgb)) {
  if (width <= 0 || height <= 0 || rgb_.size() != static_cast<std::size_t>(width) * height * 3)
    throw Error(std::to_string(rgb_.size()) + " bytes do not make a " + std::to_string(width) + " x " +
                std::to_string(height) + " RGB image");
}

Raster Raster::load_png(const std::string& path) {
  SurfacePtr png(cairo_image_surface_create_from_png(path.c_str()));
  check_status(cairo_surface_status(png.get()), "PNG " + path);
  return read_pixels(
      flatten(png.get(), cairo_image_surface_get_width(png.get()), cairo_image_surface_get_height(png.get()))
          .get());
}

Rgb Raster::pixel(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_)
    throw Error("pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") is outside the " +
                std::to_string(width_) + " x " + std::to_string(height_) + " image");
  const std::uint8_t* p = &rgb_[(static_cast<std::size_t>(y) * width_ + x) * 3];
  return {p[0], p[1], p[2]};
}

void Raster::save_png(const std::string& path) const {
  SurfacePtr image(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width_, height_));
  check_status(cairo_surface_status(image.get()), "PNG " + path);
  cairo_surface_flush(image.get());
  unsigned char* data = cairo_image_surface_get_data(image.get());
  const int stride = cairo_image_surface_get_stride(image.get());
  for (int y = 0; y < height_; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < width_; ++x) {
      const Rgb c = pixel(x, y);
      row[x] = (std::uint32_t(c.r) << 16) | (std::uint32_t(c.g) << 8) | c.b;
    }
  }
  cairo_surface_mark_dirty(image.get());
  write_png(image.get(), path);
}

// ---- Surface ----

Surface::Surface(int width, int height, Rgb background) : width_(width), height_(height) {
  if (width <= 0 || height <= 0)
    throw Error("figure size " + std::to_string(width) + " x " + std::to_string(height) + " px is empty");
  const cairo_rectangle_t extents = {0, 0, double(width), double(height)};
  recording_ = cairo_recording_surface_create(CAIRO_CONTENT_COLOR, &extents);
  cr_ = cairo_create(recording_);
  cairo_set_fill_rule(cr_, CAIRO_FILL_RULE_EVEN_ODD);
  cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  set_color(background);
  cairo_paint(cr_);
  check();
}

Surface::~Surface() {
  release();
}

void Surface::release() {
  if (cr_ != nullptr) cairo_destroy(cr_);
  if (recording_ != nullptr) cairo_surface_destroy(recording_);
  cr_ = nullptr, recording_ = nullptr;
}

Surface::Surface(Surface&& other) noexcept
    : width_(other.width_), height_(other.height_), recording_(other.recording_), cr_(other.cr_) {
  other.recording_ = nullptr, other.cr_ = nullptr;
}

Surface& Surface::operator=(Surface&& other) noexcept {
  if (this != &other) {
    release();
    width_ = other.width_, height_ = other.height_, recording_ = other.recording_, cr_ = other.cr_;
    other.recording_ = nullptr, other.cr_ = nullptr;
  }
  return *this;
}

void Surface::check() const {
  check_status(cairo_status(cr_), "figure");
}

Raster Surface::raster() const {
  check();
  return read_pixels(flatten(recording_, width_, height_).get());
}

void Surface::save(const std::string& path) const {
  const FigureFormat format = figure_format_of_file(path);
  check();
  if (format == FigureFormat::kPng) return write_png(flatten(recording_, width_, height_).get(), path);
  write_file_atomically(path, [&](std::ostream& out) {
    SurfacePtr target(format == FigureFormat::kSvg
                          ? cairo_svg_surface_create_for_stream(write_to_stream, &out, width_, height_)
                          : cairo_pdf_surface_create_for_stream(write_to_stream, &out, width_, height_));
    cairo_t* cr = cairo_create(target.get());
    cairo_set_source_surface(cr, recording_, 0, 0);  // replayed as vectors, not as an image
    cairo_paint(cr);
    const cairo_status_t status = cairo_status(cr);
    cairo_destroy(cr);
    check_status(status, name_of(format) + " " + path);
    cairo_surface_finish(target.get());
    check_status(cairo_surface_status(target.get()), name_of(format) + " " + path);
  });
}

void Surface::clip(Point a, Point b) {
  const auto x = [this](double v) { return std::clamp(v, -kGuard, width_ + kGuard); };
  const auto y = [this](double v) { return std::clamp(v, -kGuard, height_ + kGuard); };
  cairo_reset_clip(cr_);
  cairo_rectangle(cr_, x(std::min(a.x, b.x)), y(std::min(a.y, b.y)),
                  x(std::max(a.x, b.x)) - x(std::min(a.x, b.x)),
                  y(std::max(a.y, b.y)) - y(std::min(a.y, b.y)));
  cairo_clip(cr_);
}

void Surface::unclip() {
  cairo_reset_clip(cr_);
}

void Surface::set_color(Rgb c, double opacity) {
  cairo_set_source_rgba(cr_, c.r / 255.0, c.g / 255.0, c.b / 255.0, std::clamp(opacity, 0.0, 1.0));
}

bool Surface::path(const std::vector<Point>& points, bool closed) {
  const double x0 = -kGuard, y0 = -kGuard, x1 = width_ + kGuard, y1 = height_ + kGuard;
  cairo_new_path(cr_);
  if (closed) {  // a shape, drawn whole or not at all
    if (points.size() < 2 || !std::all_of(points.begin(), points.end(), [](Point p) { return finite(p); }))
      return false;
    const std::vector<Point> inside = clip_polygon(points, x0, y0, x1, y1);
    for (const Point& p : inside) cairo_line_to(cr_, p.x, p.y);  // the first line_to starts the path
    if (!inside.empty()) cairo_close_path(cr_);
    return !inside.empty();
  }
  bool joined = false, any = false;  // joined: the previous segment ended where this one starts
  for (std::size_t i = 1; i < points.size(); ++i) {
    Point a = points[i - 1], b = points[i];
    if (!finite(a) || !finite(b) || !clip_segment(a, b, x0, y0, x1, y1)) {
      joined = false;
      continue;
    }
    if (!joined || a.x != points[i - 1].x || a.y != points[i - 1].y) cairo_move_to(cr_, a.x, a.y);
    cairo_line_to(cr_, b.x, b.y);
    joined = b.x == points[i].x && b.y == points[i].y;
    any = true;
  }
  return any;
}

void Surface::line(Point a, Point b, Rgb c, double width_px, double dash_px) {
  polyline({a, b}, c, width_px, dash_px);
}

void Surface::polyline(const std::vector<Point>& points, Rgb c, double width_px, double dash_px) {
  if (points.size() == 1) fill_circle(points[0], width_px / 2, c);
  if (points.size() < 2 || !path(points, false)) return;
  const double dashes[2] = {dash_px, dash_px};
  cairo_set_dash(cr_, dashes, dash_px > 0 ? 2 : 0, 0);
  cairo_set_line_width(cr_, width_px);
  set_color(c);
  cairo_stroke(cr_);
  cairo_set_dash(cr_, nullptr, 0, 0);
}

void Surface::fill_polygon(const std::vector<Point>& points, Rgb c, double opacity) {
  if (points.size() < 3 || !path(points, true)) return;
  set_color(c, opacity);
  cairo_fill(cr_);
}

void Surface::polygon(const std::vector<Point>& points, Rgb c, double width_px) {
  if (!path(points, true)) return;
  cairo_set_line_width(cr_, width_px);
  set_color(c);
  cairo_stroke(cr_);
}

void Surface::fill_rect(Point a, Point b, Rgb c, double opacity) {
  fill_polygon({a, {b.x, a.y}, b, {a.x, b.y}}, c, opacity);
}

void Surface::rect(Point a, Point b, Rgb c, double width_px) {
  polygon({a, {b.x, a.y}, b, {a.x, b.y}}, c, width_px);
}

bool Surface::circle_path(Point centre, double radius) {
  if (!finite(centre) || !(radius > 0) || std::abs(centre.x) > 1e6 || std::abs(centre.y) > 1e6) return false;
  cairo_new_path(cr_);
  cairo_arc(cr_, centre.x, centre.y, std::min(radius, 1e6), 0, 2 * M_PI);
  return true;
}

void Surface::fill_circle(Point centre, double radius, Rgb c) {
  if (!circle_path(centre, radius)) return;
  set_color(c);
  cairo_fill(cr_);
}

void Surface::circle(Point centre, double radius, Rgb c, double width_px) {
  if (!circle_path(centre, radius)) return;
  cairo_set_line_width(cr_, width_px);
  set_color(c);
  cairo_stroke(cr_);
}

double Surface::text_width(const std::string& s, double size_px) const {
  cairo_set_font_size(cr_, size_px);
  cairo_text_extents_t e;
  cairo_text_extents(cr_, printable(s).c_str(), &e);
  return e.x_advance;
}

double Surface::text_height(double size_px) const {
  cairo_set_font_size(cr_, size_px);
  cairo_text_extents_t e;
  cairo_text_extents(cr_, "H", &e);
  return e.height;
}

void Surface::text(Point at, const std::string& s, Rgb c, double size_px, Align h, Align v, bool vertical) {
  if (!(size_px > 0)) throw Error("text size must be > 0 px, not " + std::to_string(size_px));
  if (s.empty() || !finite(at) || std::abs(at.x) > 1e6 || std::abs(at.y) > 1e6) return;
  const std::string shown = printable(s);
  const double along = text_width(shown, size_px), across = text_height(size_px);
  const double box_w = vertical ? across : along, box_h = vertical ? along : across;
  const auto offset = [](Align a, double size) {
    return a == Align::kStart ? 0.0 : a == Align::kCenter ? -size / 2 : -size;
  };
  const double left = at.x + offset(h, box_w), top = at.y + offset(v, box_h);
  cairo_save(cr_);
  // The baseline runs along the box's bottom edge, or up its right edge when turned.
  cairo_translate(cr_, vertical ? left + across : left, vertical ? top + box_h : top + across);
  if (vertical) cairo_rotate(cr_, -M_PI / 2);
  cairo_move_to(cr_, 0, 0);
  set_color(c);
  cairo_show_text(cr_, shown.c_str());
  cairo_restore(cr_);
}

}  // namespace emma::cli
