// `emma view`: a run folder made into one self-contained HTML page. The browser test opens the page in
// headless Chromium (WebGL through SwiftShader) and checks what it drew: the page's status element reports
// the run's sample count, the screenshot is not blank, the robot covers the box the page says it projects
// to, and pixels of the planned EE path's colour lie where the page projects the path's waypoints.
#include <cairo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "cli_helpers.hpp"

namespace {

using cli_test::read_file;
using cli_test::read_lines;
using cli_test::Result;
using cli_test::run;
using cli_test::ScratchDir;

const std::string kManifest = cli_test::kSource + "/robots/raigor_ur5e/manifest.yaml";
// A 3 m line with a crate beside it and a stall that makes the run replan: every kind of path.
const std::string kScenario = cli_test::kSource + "/tests/data/good/run_stall_replan.yaml";

// Skips the test when this emma has no page to write.
#define SKIP_WITHOUT_VIEWER()                                                                        \
  if (run("view " + cli_test::kSource).exit_code == 8)                                               \
  GTEST_SKIP() << "emma was built without web/node_modules (run ./setup.sh, or npm ci in web/, and " \
                  "configure again): emma view tests skipped"

std::string make_run(const std::string& dir) {
  const Result r = run("run " + kManifest + " " + kScenario + " -o " + dir);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  return dir;
}

std::string attribute(const std::string& dom, const std::string& name) {
  std::smatch m;
  return std::regex_search(dom, m, std::regex(name + "=\"([^\"]*)\"")) ? m[1].str() : std::string();
}

// Chromium on PATH, or empty: the browser test is skipped without it.
std::string chromium() {
  for (const char* name : {"chromium", "chromium-browser"}) {
    const std::string probe = std::string("command -v ") + name + " >/dev/null 2>&1";
    if (std::system(probe.c_str()) == 0) return name;
  }
  return "";
}

// Headless Chromium on `page` with WebGL in software; `what` is --screenshot=FILE or --dump-dom. Output
// goes to `out_file`.
int run_chromium(const std::string& browser, const std::string& profile, const std::string& page,
                 const std::string& what, const std::string& out_file) {
  const std::string command = browser + " --headless " + (geteuid() == 0 ? "--no-sandbox " : "") +
                              "--use-gl=angle --use-angle=swiftshader --enable-unsafe-swiftshader "
                              "--window-size=1200,800 --hide-scrollbars --virtual-time-budget=15000 "
                              "--user-data-dir=" +
                              profile + " " + what + " file://" + page + " >" + out_file + " 2>" + out_file +
                              ".err";
  return std::system(command.c_str());
}

struct Image {
  int width = 0, height = 0, stride = 0;
  std::vector<unsigned char> argb;
  // Red, green, blue of pixel (x, y).
  std::array<int, 3> rgb(int x, int y) const {
    const auto* p = &argb[static_cast<std::size_t>(y) * stride + 4 * x];
    return {p[2], p[1], p[0]};  // CAIRO_FORMAT_RGB24/ARGB32: native-endian 0xAARRGGBB
  }
};

Image read_png(const std::string& file) {
  Image image;
  cairo_surface_t* s = cairo_image_surface_create_from_png(file.c_str());
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    cairo_surface_flush(s);
    image.width = cairo_image_surface_get_width(s);
    image.height = cairo_image_surface_get_height(s);
    image.stride = cairo_image_surface_get_stride(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    image.argb.assign(data, data + static_cast<std::size_t>(image.stride) * image.height);
  }
  cairo_surface_destroy(s);
  return image;
}

bool near(const std::array<int, 3>& a, const std::array<int, 3>& b, int tolerance) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(a[k] - b[k]) > tolerance) return false;
  return true;
}

// The page's on-screen points (offsets from the centre in canvas heights, view.js) as pixels of `image`.
std::vector<std::array<int, 2>> pixels(const std::string& list, const Image& image) {
  std::vector<std::array<int, 2>> out;
  std::stringstream in(list);
  for (std::string item; in >> item;) {
    const std::size_t comma = item.find(',');
    const double u = std::stod(item.substr(0, comma)), v = std::stod(item.substr(comma + 1));
    out.push_back({static_cast<int>(std::lround(image.width / 2.0 + u * image.height)),
                   static_cast<int>(std::lround(image.height / 2.0 + v * image.height))});
  }
  return out;
}

TEST(View, HeadlessChromiumDrawsTheRobotAndThePaths) {
  SKIP_WITHOUT_VIEWER();
  const std::string browser = chromium();
  if (browser.empty())
    GTEST_SKIP() << "chromium is not installed (./setup.sh installs it): browser test skipped";
  const ScratchDir scratch("emma_view_browser");
  const std::string dir = make_run(scratch.path + "/run");
  const Result v = run("view " + dir);
  ASSERT_EQ(v.exit_code, 0) << v.out << v.err;
  // Six seconds in: the chassis has stalled and the run has replanned.
  const std::string page = std::filesystem::absolute(dir + "/view.html").string() + "#t=6";

  ASSERT_EQ(run_chromium(browser, scratch.path + "/profile", page, "--dump-dom", scratch.path + "/dom.html"),
            0)
      << read_file(scratch.path + "/dom.html.err");
  const std::string dom = read_file(scratch.path + "/dom.html");
  const std::size_t samples = read_lines(dir + "/trajectory.csv").size() - 1;
  EXPECT_NE(dom.find("ready: " + std::to_string(samples) + " samples"), std::string::npos)
      << dom.substr(0, 400);
  ASSERT_EQ(attribute(dom, "data-samples"), std::to_string(samples));
  const int frames = std::stoi(attribute(dom, "data-frames"));
  EXPECT_GT(frames, 100);
  EXPECT_LE(frames, 2000);
  std::set<std::string> replans;  // the replan numbers of replans.csv
  for (const std::string& line : read_lines(dir + "/replans.csv"))
    replans.insert(line.substr(0, line.find(',')));
  ASSERT_GT(replans.size(), 1u);  // a header and at least one replan
  EXPECT_EQ(attribute(dom, "data-replans"), std::to_string(replans.size() - 1));

  const std::string shot = scratch.path + "/view.png";
  ASSERT_EQ(run_chromium(browser, scratch.path + "/profile", page, "--screenshot=" + shot,
                         scratch.path + "/shot.txt"),
            0)
      << read_file(scratch.path + "/shot.txt.err");
  const Image image = read_png(shot);
  ASSERT_EQ(image.width, 1200);
  ASSERT_EQ(image.height, 800);
  if (const char* keep = std::getenv("EMMA_VIEW_SCREENSHOT"))
    std::filesystem::copy_file(shot, keep, std::filesystem::copy_options::overwrite_existing);

  // Not blank: a good share of the picture is not the page's background.
  const std::array<int, 3> background{0xf4, 0xf4, 0xf2};
  int drawn = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) drawn += near(image.rgb(x, y), background, 12) ? 0 : 1;
  EXPECT_GT(drawn, image.width * image.height / 20) << "the page looks blank";

  // The robot: most of the box its links project to is drawn over.
  const std::vector<std::array<int, 2>> robot = pixels(attribute(dom, "data-robot-uv"), image);
  ASSERT_EQ(robot.size(), 2u) << attribute(dom, "data-robot-uv");
  int inside = 0, covered = 0;
  for (int y = std::max(0, robot[0][1] - 4); y <= std::min(image.height - 1, robot[1][1] + 4); ++y)
    for (int x = std::max(0, robot[0][0] - 4); x <= std::min(image.width - 1, robot[1][0] + 4); ++x, ++inside)
      covered += near(image.rgb(x, y), background, 12) ? 0 : 1;
  EXPECT_GT(inside, 400) << "the robot projects to a tiny box";
  EXPECT_GT(covered, inside / 4) << "the robot's box is mostly background";

  // The planned EE path: its colour within 4 px of most waypoints the page projected.
  const std::string hex = attribute(dom, "data-path-color");
  ASSERT_EQ(hex.size(), 6u);
  const int colour = std::stoi(hex, nullptr, 16);
  const std::array<int, 3> path{colour >> 16, (colour >> 8) & 0xff, colour & 0xff};
  std::vector<std::array<int, 2>> waypoints;  // those on the picture
  for (const auto& w : pixels(attribute(dom, "data-path-uv"), image))
    if (w[0] >= 0 && w[1] >= 0 && w[0] < image.width && w[1] < image.height) waypoints.push_back(w);
  ASSERT_GE(waypoints.size(), 8u) << attribute(dom, "data-path-uv");
  int found = 0;
  for (const auto& w : waypoints) {
    bool hit = false;
    for (int dy = -4; dy <= 4 && !hit; ++dy)
      for (int dx = -4; dx <= 4 && !hit; ++dx) {
        const int x = w[0] + dx, y = w[1] + dy;
        hit = x >= 0 && y >= 0 && x < image.width && y < image.height && near(image.rgb(x, y), path, 24);
      }
    found += hit ? 1 : 0;
  }
  EXPECT_GE(found, static_cast<int>(waypoints.size()) * 3 / 4)
      << found << " of " << waypoints.size() << " projected waypoints have the path's colour near them";
}

TEST(View, SameRunSameBytesAndNothingFetched) {
  SKIP_WITHOUT_VIEWER();
  const ScratchDir scratch("emma_view_bytes");
  const std::string dir = make_run(scratch.path + "/run");
  ASSERT_EQ(run("view " + dir + " -o " + scratch.path + "/a.html").exit_code, 0);
  ASSERT_EQ(run("view " + dir + " -o " + scratch.path + "/b.html").exit_code, 0);
  const std::string a = read_file(scratch.path + "/a.html");
  EXPECT_TRUE(a == read_file(scratch.path + "/b.html"));
  EXPECT_GT(a.size(), 200000u);  // three.js is inside
  EXPECT_LT(a.size(), 4000000u);
  for (const char* external : {"<script src", "<link", "import(", "fetch("})
    EXPECT_EQ(a.find(external), std::string::npos) << external;
  EXPECT_NE(a.find("\"name\":\"crate\""), std::string::npos);  // the world's obstacle
}

TEST(View, MissingOrBrokenRunFilesAreNamed) {
  SKIP_WITHOUT_VIEWER();
  const ScratchDir scratch("emma_view_errors");
  Result r = run("view " + scratch.path + "/nowhere");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("is not a folder"), std::string::npos) << r.err;

  std::filesystem::create_directories(scratch.path + "/empty");
  r = run("view " + scratch.path + "/empty");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("empty/metrics.json"), std::string::npos) << r.err;

  const std::string dir = make_run(scratch.path + "/run");
  std::filesystem::remove(dir + "/path.csv");
  r = run("view " + dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("path.csv"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/view.html"));  // nothing half-written

  { std::ofstream(dir + "/path.csv") << "i,t\n0,0.0\n"; }  // not the columns of a path
  r = run("view " + dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("path.csv:1: field 'ee_x': missing column"), std::string::npos) << r.err;

  std::filesystem::remove(dir + "/path.csv");
  ASSERT_EQ(run("run " + kManifest + " " + kScenario + " -o " + dir).exit_code, 0);
  { std::ofstream(dir + "/trajectory.csv", std::ios::app) << "1.0,abc\n"; }
  r = run("view " + dir);
  EXPECT_EQ(r.exit_code, 1);
  const std::size_t last = read_lines(dir + "/trajectory.csv").size();
  EXPECT_NE(r.err.find("trajectory.csv:" + std::to_string(last) + ":2: field 'ee_x'"), std::string::npos)
      << r.err;

  r = run("view " + dir + " --manifest " + scratch.path + "/none.yaml");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("none.yaml' is not a file"), std::string::npos) << r.err;

  // A folder of runs (an ablation's variants, eval's runs/) names the run folders below it.
  r = run("view " + scratch.path);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("holds 1 run folder(s), view one, e.g. `emma view " + dir + "`: run"), std::string::npos)
      << r.err;
}

}  // namespace
