// The PNG figure module (apps/emma/plot.hpp): files decode to what was drawn, data lands on the right
// pixels, ticks are nice, bad input is refused with a message.
#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>

#include <gtest/gtest.h>

#include "emma/kernel/errors.hpp"
#include "plot.hpp"

namespace {

using emma::cli::Canvas;
using emma::cli::Frame;
using emma::cli::Rgb;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const Rgb kRed = {214, 39, 40}, kWhite = {255, 255, 255};

std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) | p[3];
}

struct Decoded {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};

// A decoder for what write_png writes (8-bit RGB, filter 0): checks the signature and every chunk's CRC.
Decoded decode_png(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (b.size() < 8 || !std::equal(signature, signature + 8, b.begin()))
    throw std::runtime_error("no signature");
  Decoded d;
  std::vector<std::uint8_t> z;
  bool end = false;
  for (std::size_t at = 8; !end;) {
    if (at + 12 > b.size()) throw std::runtime_error("truncated chunk");
    const std::uint32_t n = be32(&b[at]);
    const std::string type(b.begin() + at + 4, b.begin() + at + 8);
    if (at + 12 + n > b.size()) throw std::runtime_error("truncated " + type);
    if (crc32(0, &b[at + 4], n + 4) != be32(&b[at + 8 + n])) throw std::runtime_error("bad CRC in " + type);
    const std::uint8_t* data = &b[at + 8];
    if (type == "IHDR") {
      d.width = int(be32(data)), d.height = int(be32(data + 4));
      if (data[8] != 8 || data[9] != 2) throw std::runtime_error("not 8-bit RGB");
    }
    if (type == "IDAT") z.insert(z.end(), data, data + n);
    end = type == "IEND";
    at += 12 + n;
  }
  std::vector<std::uint8_t> raw(std::size_t(d.height) * (1 + 3 * std::size_t(d.width)));
  uLongf size = raw.size();
  if (uncompress(raw.data(), &size, z.data(), z.size()) != Z_OK || size != raw.size())
    throw std::runtime_error("bad deflate stream");
  for (int y = 0; y < d.height; ++y) {
    const auto row = raw.begin() + std::ptrdiff_t(y) * (1 + 3 * d.width);
    if (*row != 0) throw std::runtime_error("unexpected filter");
    d.rgb.insert(d.rgb.end(), row + 1, row + 1 + 3 * d.width);
  }
  return d;
}

emma::cli::Series line_series(std::vector<double> x, std::vector<double> y, Rgb color = kRed) {
  emma::cli::Series s;
  s.x = std::move(x), s.y = std::move(y), s.color = color, s.label = "line";
  return s;
}

// The message of the emma::Error `f` throws ("" when it throws none).
template <typename F>
std::string error_of(F f) {
  try {
    f();
  } catch (const emma::Error& e) {
    return e.what();
  }
  return "";
}

TEST(Plot, WrittenPngDecodesToTheStatedSizeAndPixels) {
  emma::cli::PlotSpec spec;
  spec.title = "decode";
  spec.width = 640, spec.height = 480;
  spec.series = {line_series({0, 1, 2}, {0, 1, 0})};
  const std::string path = ::testing::TempDir() + "emma_plot_decode.png";
  std::remove(path.c_str());
  emma::cli::plot_xy(path, spec);
  const Decoded d = decode_png(path);
  EXPECT_EQ(d.width, 640);
  EXPECT_EQ(d.height, 480);
  EXPECT_EQ(d.rgb, emma::cli::render_xy(spec).canvas.rgb());  // deterministic, and what was drawn
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  EXPECT_LT(file.tellg(), 640 * 480 * 3 / 10) << "compressed";
}

TEST(Plot, HorizontalLineAtZeroLandsOnItsPixelRow) {
  emma::cli::PlotSpec spec;
  spec.series = {line_series({0, 10}, {0, 0})};
  spec.series[0].width_px = 3;
  spec.y_range = {-1, 1};
  const emma::cli::Rendered r = emma::cli::render_xy(spec);
  const Frame& f = r.frames.at(0);
  const emma::cli::Point zero = f.to_px(5, 0);
  EXPECT_NEAR(zero.y, (f.top + f.bottom) / 2, 1e-9);
  const int x = int(zero.x), row = int(std::floor(zero.y));
  EXPECT_EQ(r.canvas.pixel(x, row), kRed);
  EXPECT_EQ(r.canvas.pixel(x, row - 1), kRed);  // 3 px wide: centre row +-1
  EXPECT_EQ(r.canvas.pixel(x, row + 1), kRed);
  EXPECT_NE(r.canvas.pixel(x, row - 3), kRed);
  EXPECT_NE(r.canvas.pixel(x, row + 3), kRed);
}

TEST(Plot, EqualAspectGivesTheSamePixelsPerMetre) {
  emma::cli::PlotSpec spec;
  spec.equal_aspect = true;
  spec.series = {line_series({0, 10}, {0, 1})};
  spec.polygons = {{{2, 3, 3, 2}, {0, 0, 1, 1}, {90, 90, 200}, ""}};  // no legend patch of that colour
  const emma::cli::Rendered r = emma::cli::render_xy(spec);
  const Frame& f = r.frames.at(0);
  EXPECT_NEAR(f.px_per_x(), f.px_per_y(), 1e-9 * f.px_per_x());
  EXPECT_GT(f.x_hi - f.x_lo, 10);  // the data still fits
  EXPECT_LT(f.y_lo, 0);
  EXPECT_GT(f.y_hi, 1);
  // The square's pixels: as many across as down.
  int min_x = 1 << 20, max_x = -1, min_y = 1 << 20, max_y = -1;
  for (int y = int(f.top); y < int(f.bottom); ++y)
    for (int x = int(f.left); x < int(f.right); ++x)
      if (r.canvas.pixel(x, y) == Rgb{90, 90, 200})
        min_x = std::min(min_x, x), max_x = std::max(max_x, x), min_y = std::min(min_y, y),
        max_y = std::max(max_y, y);
  ASSERT_GE(max_x, 0);
  EXPECT_NEAR(max_x - min_x, max_y - min_y, 1);
  EXPECT_NEAR(max_x - min_x + 1, f.px_per_x(), 3);  // minus the outline
}

TEST(Plot, NiceTicksAreOneTwoOrFiveTimesAPowerOfTen) {
  const auto expect_ticks = [](double lo, double hi, std::vector<double> want) {
    const std::vector<double> got = emma::cli::nice_ticks(lo, hi);
    ASSERT_EQ(got.size(), want.size()) << lo << ".." << hi;
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-12) << lo << ".." << hi;
  };
  expect_ticks(0, 9.7, {0, 2, 4, 6, 8, 10});
  expect_ticks(-1, 1, {-1, -0.5, 0, 0.5, 1});
  expect_ticks(0.013, 0.087, {0, 0.02, 0.04, 0.06, 0.08, 0.1});
  expect_ticks(100, 3500, {0, 1000, 2000, 3000, 4000});
  expect_ticks(0.6, 1.4, {0.6, 0.8, 1.0, 1.2, 1.4});  // 0.6 / 0.2 must not floor to 2
  EXPECT_NE(error_of([] { emma::cli::nice_ticks(1, 1); }).find("not a finite range"), std::string::npos);
  EXPECT_NE(error_of([] { emma::cli::nice_ticks(0, kNaN); }), "");
}

TEST(Plot, NonFinitePointsAreSkippedNotDrawn) {
  emma::cli::PlotSpec spec;
  spec.series = {line_series({0, 1, 2, 3, 4}, {0, 0, kNaN, 0, 0}),
                 line_series({std::numeric_limits<double>::infinity(), 2}, {5, kNaN}, {0, 0, 255})};
  spec.x_range = {-1, 5};
  const emma::cli::Rendered r = emma::cli::render_xy(spec);
  const Frame& f = r.frames.at(0);
  EXPECT_LT(f.y_hi, 1) << "the non-finite points must not widen the range";
  const emma::cli::Point drawn = f.to_px(0.5, 0), gap = f.to_px(2, 0);
  EXPECT_EQ(r.canvas.pixel(int(drawn.x), int(drawn.y)), kRed);
  EXPECT_NE(r.canvas.pixel(int(gap.x), int(gap.y)), kRed) << "no line through the NaN";

  emma::cli::PlotSpec all_nan;
  all_nan.series = {line_series({kNaN, 1}, {0, kNaN})};
  EXPECT_NE(error_of([&] { emma::cli::render_xy(all_nan); }).find("no finite data point"), std::string::npos);
}

TEST(Plot, BadInputThrowsWithAMessage) {
  using namespace emma::cli;
  const auto message = [](auto f) { return error_of(f); };
  EXPECT_NE(message([] { render_xy(PlotSpec{}); }).find("nothing to draw"), std::string::npos);
  PlotSpec mismatched;
  mismatched.series = {line_series({0, 1, 2}, {0, 1})};
  EXPECT_NE(message([&] { render_xy(mismatched); }).find("series 'line' has 3 x values but 2 y values"),
            std::string::npos);
  PlotSpec small;
  small.series = {line_series({0, 1}, {0, 1})};
  small.width = 10;
  EXPECT_NE(message([&] { render_xy(small); }).find("figure size 10 x 800"), std::string::npos);
  PlotSpec reversed = small;
  reversed.width = 1200, reversed.x_range = {2, 1};
  EXPECT_NE(message([&] { render_xy(reversed); }).find("range [2"), std::string::npos);
  PlotSpec polygon = small;
  polygon.width = 1200, polygon.polygons = {{{0, 1}, {0, 1}, {}, "wall"}};
  EXPECT_NE(message([&] { render_xy(polygon); }).find("polygon 'wall' needs >= 3 vertices"),
            std::string::npos);

  EXPECT_NE(message([] { render_time_series(TimeSeriesSpec{}); }).find("no panels"), std::string::npos);
  TimeSeriesSpec empty_panel;
  empty_panel.panels = {{"v [m/s]", {}, {}}};
  EXPECT_NE(message([&] { render_time_series(empty_panel); }).find("'v [m/s]' has no series"),
            std::string::npos);

  BarSpec bars;
  bars.categories = {"a", "b"};
  bars.groups = {{"EMMa", {1.0}, {}}};
  EXPECT_NE(message([&] { render_bars(bars); }).find("'EMMa' has 1 values for 2 categories"),
            std::string::npos);

  Plot3dSpec flat;
  flat.series = {line_series({0, 1}, {0, 1})};  // no z
  EXPECT_NE(message([&] { render_3d(flat); }).find("2 x values but 0 z values"), std::string::npos);
  Plot3dSpec box;
  box.boxes = {{0, 0, 0, 1, -1, 1, 0, {}, "crate"}};
  EXPECT_NE(message([&] { render_3d(box); }).find("box 'crate'"), std::string::npos);

  EXPECT_NE(message([] { Canvas(10, 10).pixel(10, 0); }).find("outside the 10 x 10 canvas"),
            std::string::npos);
}

TEST(Plot, NoFileIsLeftWhenTheDirectoryDoesNotExist) {
  emma::cli::PlotSpec spec;
  spec.series = {line_series({0, 1}, {0, 1})};
  const std::string dir = ::testing::TempDir() + "emma_plot_no_such_dir/";
  const std::string path = dir + "figure.png";
  EXPECT_NE(error_of([&] { emma::cli::plot_xy(path, spec); }).find("emma_plot_no_such_dir"),
            std::string::npos);
  EXPECT_FALSE(std::ifstream(path).good());
  EXPECT_FALSE(std::ifstream(path + ".partial").good());

  const std::string ok = ::testing::TempDir() + "emma_plot_ok.png";
  emma::cli::plot_xy(ok, spec);
  EXPECT_TRUE(std::ifstream(ok).good());
  EXPECT_FALSE(std::ifstream(ok + ".partial").good());
}

TEST(Plot, TimeSeriesPanelsShareTheXAxisAndTheShading) {
  emma::cli::TimeSeriesSpec spec;
  spec.x_label = "t [s]";
  spec.panels = {{"speed [m/s]", {line_series({0, 10}, {0, 1})}, {}},
                 {"accel. [m/s^2]", {line_series({0, 5, 10}, {0, -2, 0})}, {}}};
  spec.shaded = {{4, 6}};
  spec.shade_label = "fixed pose";
  const emma::cli::Rendered r = emma::cli::render_time_series(spec);
  ASSERT_EQ(r.frames.size(), 2u);
  EXPECT_EQ(r.frames[0].x_lo, r.frames[1].x_lo);
  EXPECT_EQ(r.frames[0].x_hi, r.frames[1].x_hi);
  EXPECT_LT(r.frames[0].bottom, r.frames[1].top);
  for (const Frame& f : r.frames) {
    // Off the grid lines (drawn over the shading): x and y between ticks.
    const emma::cli::Point p = f.to_px(4.7, f.y_lo + 0.13 * (f.y_hi - f.y_lo));
    EXPECT_EQ(r.canvas.pixel(int(p.x), int(p.y)), spec.shade_color);
    const emma::cli::Point q = f.to_px(7.7, f.y_lo + 0.13 * (f.y_hi - f.y_lo));
    EXPECT_NE(r.canvas.pixel(int(q.x), int(q.y)), spec.shade_color);
  }
}

TEST(Plot, BarsRiseFromZeroToTheirValue) {
  emma::cli::BarSpec spec;
  spec.categories = {"grasping", "inspection"};
  spec.groups = {{"EMMa", {0.01, 0.02}, {31, 119, 180}}, {"baseline", {0.03, kNaN}, {255, 127, 14}}};
  const emma::cli::Rendered r = emma::cli::render_bars(spec);
  const Frame& f = r.frames.at(0);
  EXPECT_EQ(f.y_lo, 0);
  // Category 1, group 0 spans x in [1.1, 1.5]; its bar is 0.02 high.
  const emma::cli::Point inside = f.to_px(1.3, 0.019), above = f.to_px(1.3, 0.0215);
  EXPECT_EQ(r.canvas.pixel(int(inside.x), int(inside.y)), (Rgb{31, 119, 180}));
  EXPECT_NE(r.canvas.pixel(int(above.x), int(above.y)), (Rgb{31, 119, 180}));
  const emma::cli::Point missing = f.to_px(1.7, 0.005);  // the NaN bar is not drawn
  EXPECT_NE(r.canvas.pixel(int(missing.x), int(missing.y)), (Rgb{255, 127, 14}));
}

TEST(Plot, ThreeDViewDrawsPathsAndObstacles) {
  emma::cli::Plot3dSpec spec;
  emma::cli::Series path = line_series({0, 1, 2, 3}, {0, 1, 1, 0});
  path.z = {0.5, 0.8, kNaN, 0.5};
  spec.series = {path};
  spec.boxes = {{1.5, -0.5, 0.3, 0.4, 0.4, 0.6, 0.5, {120, 120, 200}, "box"}};
  spec.cylinders = {{2.5, 1.5, 0.2, 0, 1, {200, 150, 100}, "pillar"}};
  const emma::cli::Rendered r = emma::cli::render_3d(spec);
  long red = 0, non_white = 0;
  for (int y = 0; y < r.canvas.height(); ++y)
    for (int x = 0; x < r.canvas.width(); ++x) {
      red += r.canvas.pixel(x, y) == kRed;
      non_white += r.canvas.pixel(x, y) != kWhite;
    }
  EXPECT_GT(red, 100);  // the path segment 0-1 (the others touch the NaN)
  EXPECT_GT(non_white, 20000);
  spec.filled = false;
  const std::string path_png = ::testing::TempDir() + "emma_plot_3d.png";
  emma::cli::plot_3d(path_png, spec);
  EXPECT_EQ(decode_png(path_png).width, 1200);
}

TEST(PlotCanvas, TextUsesTheBitmapFontAtAnIntegerScale) {
  Canvas c(40, 40);
  c.text({10, 10}, "I", {0, 0, 0}, 2);  // 'I': a vertical bar in column 2, serifs in columns 1 and 3
  EXPECT_EQ(c.pixel(10 + 2 * 2, 10), (Rgb{0, 0, 0}));
  EXPECT_EQ(c.pixel(10 + 2 * 2 + 1, 10 + 13), (Rgb{0, 0, 0}));
  EXPECT_EQ(c.pixel(10, 10), kWhite);
  EXPECT_EQ(c.pixel(10 + 2 * 2, 10 + 14), kWhite);  // 7 rows of 2 px
  EXPECT_EQ(Canvas::text_width("ab", 2), 22);

  Canvas v(40, 40);
  v.text({10, 30}, "I", {0, 0, 0}, 1, emma::cli::Align::kStart, emma::cli::Align::kEnd, true);
  // Turned up: the bar runs left to right on one row (column 2 of the glyph counts up from the bottom).
  EXPECT_EQ(v.pixel(10, 30 - 3), (Rgb{0, 0, 0}));
  EXPECT_EQ(v.pixel(16, 30 - 3), (Rgb{0, 0, 0}));
}

TEST(PlotCanvas, ShapesFillTheirPixelsAndClip) {
  Canvas c(100, 100);
  c.fill_rect({10, 10}, {20, 30}, kRed);
  EXPECT_EQ(c.pixel(10, 10), kRed);
  EXPECT_EQ(c.pixel(19, 29), kRed);
  EXPECT_EQ(c.pixel(20, 15), kWhite);  // [10, 20) x [10, 30)
  c.fill_circle({60, 60}, 10, kRed);
  EXPECT_EQ(c.pixel(60, 60), kRed);
  EXPECT_EQ(c.pixel(60, 72), kWhite);
  c.clip({0, 0}, {50, 50});
  c.line({0, 80}, {1e12, 80}, kRed, 3);  // far outside: clipped, and cheap
  EXPECT_EQ(c.pixel(45, 80), kWhite);
  c.unclip();
  c.line({0, 90}, {1e12, 90}, kRed, 1, 10);  // dashed: 10 on, 10 off
  EXPECT_EQ(c.pixel(5, 90), kRed);
  EXPECT_EQ(c.pixel(15, 90), kWhite);
  EXPECT_EQ(c.pixel(25, 90), kRed);
}

}  // namespace
