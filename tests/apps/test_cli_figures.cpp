// The figures `emma run` and `emma eval` write, in the format --format names: PNG by default, SVG and PDF
// as vector documents, each with the extension of its format; a folder keeps only its latest run's.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_helpers.hpp"
#include "figure_files.hpp"

namespace {

using cli_test::read_file;
using cli_test::Result;
using cli_test::run;
using cli_test::ScratchDir;

const std::string& kSource = cli_test::kSource;
const std::string kUr5e = kSource + "/robots/raigor_ur5e/manifest.yaml";
const std::string kShort = kSource + "/tests/data/good/short_inspection.yaml";

// The width and height a PNG's header states (bytes 16-23, big-endian).
std::pair<unsigned, unsigned> png_size(const std::string& bytes) {
  const auto be32 = [&](std::size_t at) {
    unsigned v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes.at(at + i));
    return v;
  };
  return {be32(16), be32(20)};
}

void expect_svg(const std::string& file) {
  ASSERT_TRUE(std::filesystem::exists(file)) << file;
  const figure_test::SvgSummary svg = figure_test::parse_svg_file(file);
  EXPECT_TRUE(svg.well_formed) << file;
  EXPECT_EQ(svg.root, "svg") << file;
  EXPECT_EQ(svg.width, "1200pt") << file;
  EXPECT_EQ(svg.height, "800pt") << file;
  EXPECT_GT(svg.paths, 20) << file;
  EXPECT_EQ(svg.images, 0) << file << ": vectors, not an embedded raster";
}

TEST(CliFigures, RunWritesItsFiguresInTheFormatAskedAndNoneOfAnEarlierFormat) {
  const ScratchDir scratch("emma_cli_figures_run");
  const std::string& dir = scratch.path;
  const char* figures[] = {"top", "3d", "motion"};

  const Result svg = run("run " + kUr5e + " " + kShort + " -o " + dir + " --format svg");
  ASSERT_EQ(svg.exit_code, 0) << svg.out << svg.err;
  for (const char* f : figures) {
    expect_svg(dir + "/" + f + ".svg");
    EXPECT_NE(svg.out.find(dir + "/" + f + ".svg"), std::string::npos) << svg.out;
    EXPECT_FALSE(std::filesystem::exists(dir + "/" + f + ".png")) << f;
  }

  const Result pdf = run("run " + kUr5e + " " + kShort + " -o " + dir + " --format pdf");
  ASSERT_EQ(pdf.exit_code, 0) << pdf.out << pdf.err;
  for (const char* f : figures) {
    EXPECT_TRUE(figure_test::is_pdf_file(dir + "/" + f + ".pdf")) << f;
    EXPECT_FALSE(std::filesystem::exists(dir + "/" + f + ".svg")) << f << ": the earlier run's is left";
  }

  const Result png = run("run " + kUr5e + " " + kShort + " -o " + dir);  // the default
  ASSERT_EQ(png.exit_code, 0) << png.out << png.err;
  for (const char* f : figures) {
    const std::string bytes = read_file(dir + "/" + f + ".png");
    ASSERT_GT(bytes.size(), 24u) << f;
    EXPECT_EQ(bytes.substr(1, 3), "PNG") << f;
    EXPECT_EQ(png_size(bytes), std::make_pair(1200u, 800u)) << f;
    EXPECT_FALSE(std::filesystem::exists(dir + "/" + f + ".pdf")) << f;
  }
}

TEST(CliFigures, EvalWritesTheBarChartAndEachFirstTrialsFiguresInTheFormatAsked) {
  const ScratchDir scratch("emma_cli_figures_eval");
  const std::string& dir = scratch.path;
  const Result r =
      run("eval --suite " + kSource + "/tests/data/good/suite_short.yaml -o " + dir + " --format svg");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  expect_svg(dir + "/sigma_la.svg");
  for (const char* f : {"top", "3d", "motion"})
    expect_svg(dir + "/runs/short_inspection/emma/trial_0/" + f + ".svg");
  EXPECT_FALSE(std::filesystem::exists(dir + "/runs/short_inspection/emma/trial_1/top.svg"))
      << "first trial only";
  const std::string tables = read_file(dir + "/tables.md");
  EXPECT_NE(tables.find("`sigma_la.svg`"), std::string::npos) << tables;
  EXPECT_NE(tables.find("{top,3d,motion}.svg`"), std::string::npos) << tables;
  EXPECT_NE(r.out.find(dir + "/sigma_la.svg"), std::string::npos) << r.out;
}

}  // namespace
