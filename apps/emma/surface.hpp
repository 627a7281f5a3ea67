// A figure's drawing surface on Cairo: every shape and string is kept as a drawing step, and the steps are
// replayed antialiased onto an image (a PNG, or pixels to read back) or as vectors onto an SVG or a PDF, so
// every format shows the same figure. Geometry is in pixels of the PNG (1 pixel = 1 pt in SVG and PDF);
// (0, 0) is the top-left corner of the top-left pixel. The steps are ours, not a Cairo recording surface:
// Cairo 1.16's SVG backend never frees a recording surface painted into it.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "figure_format.hpp"

struct _cairo;          // cairo_t
struct _cairo_surface;  // cairo_surface_t

namespace emma::cli {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};
inline bool operator==(Rgb a, Rgb b) {
  return a.r == b.r && a.g == b.g && a.b == b.b;
}
inline bool operator!=(Rgb a, Rgb b) {
  return !(a == b);
}

struct Point {
  double x = 0, y = 0;
};

enum class Align { kStart, kCenter, kEnd };  // left/top, centre, right/bottom of the text box

// An RGB image: a figure read back, or pixels computed elsewhere (a slice of the distance field).
class Raster {
 public:
  Raster(int width, int height, std::vector<std::uint8_t> rgb);  // rows top to bottom, 3 bytes a pixel
  static Raster load_png(const std::string& path);               // throws emma::Error
  int width() const { return width_; }
  int height() const { return height_; }
  Rgb pixel(int x, int y) const;  // throws emma::Error outside the image
  const std::vector<std::uint8_t>& rgb() const { return rgb_; }
  void save_png(const std::string& path) const;  // complete or not at all

 private:
  int width_, height_;
  std::vector<std::uint8_t> rgb_;
};

class Surface {
 public:
  Surface(int width, int height, Rgb background = {255, 255, 255});
  ~Surface();
  Surface(Surface&& other) noexcept;
  Surface& operator=(Surface&& other) noexcept;
  Surface(const Surface&) = delete;
  Surface& operator=(const Surface&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  Raster raster() const;
  // The format follows the extension (.png, .svg, .pdf); the file appears complete or not at all.
  void save(const std::string& path) const;

  // Drawing is limited to the rectangle [a, b] until unclip(): keeps data inside its axes.
  void clip(Point a, Point b);
  void unclip();

  // Lines have round caps and joins; dash_px > 0: dashes and gaps of that length along the whole polyline.
  void line(Point a, Point b, Rgb c, double width_px = 1, double dash_px = 0);
  void polyline(const std::vector<Point>& points, Rgb c, double width_px = 1, double dash_px = 0);
  void fill_polygon(const std::vector<Point>& points, Rgb c, double opacity = 1.0);  // even-odd rule
  void polygon(const std::vector<Point>& points, Rgb c, double width_px = 1);        // closed outline
  void fill_rect(Point a, Point b, Rgb c, double opacity = 1.0);
  void rect(Point a, Point b, Rgb c, double width_px = 1);
  void fill_circle(Point centre, double radius, Rgb c);
  void circle(Point centre, double radius, Rgb c, double width_px = 1);
  // Sans-serif text of `size_px` (the em). Its box is text_width() wide and text_height() (the capitals)
  // tall, descenders below it; h and v say where `at` is on the box: (kEnd, kCenter) is right-aligned and
  // vertically centred on it. `vertical` turns it 90 degrees counter-clockwise (y-axis labels).
  void text(Point at, const std::string& s, Rgb c, double size_px, Align h = Align::kStart,
            Align v = Align::kStart, bool vertical = false);
  double text_width(const std::string& s, double size_px) const;
  double text_height(double size_px) const;

 private:
  using Step = std::function<void(_cairo*)>;
  using Subpaths = std::vector<std::vector<Point>>;
  // The part of a polyline or polygon inside a band around the image; empty when nothing is left to draw.
  Subpaths clipped(const std::vector<Point>& points, bool closed) const;
  // Stroked `width_px` wide, or filled (even-odd) when width_px is 0.
  void shape(Subpaths paths, bool closed, Rgb c, double opacity, double width_px, double dash_px);
  void arc(Point centre, double radius, Rgb c, double width_px);
  void replay(_cairo* target) const;  // throws emma::Error on a Cairo error
  void release();
  int width_, height_;
  std::vector<Step> steps_;
  // Text is measured on a 1 x 1 image, with the same font options as every target.
  _cairo_surface* measure_surface_ = nullptr;
  _cairo* measure_ = nullptr;
};

}  // namespace emma::cli
