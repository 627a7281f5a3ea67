// Each plugin's README.md documents every parameter its schema declares, with the schema's default: the
// tables are read by people choosing values, and a parameter added in code but not in its README would be
// invisible there. The schema is what `emma info --json` prints for every plugin the shipped manifests load.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "cli_helpers.hpp"

namespace {

using namespace cli_test;  // run, read_file, kSource

// The plugin's source folder: the one whose CMakeLists.txt builds the library (emma_add_plugin(STEM ...)).
std::string plugin_folder(const std::string& library) {
  const std::string declaration = "emma_add_plugin(" + std::filesystem::path(library).stem().string() + " ";
  for (const auto& entry : std::filesystem::directory_iterator(kSource + "/plugins")) {
    const std::filesystem::path cmake = entry.path() / "CMakeLists.txt";
    if (std::filesystem::exists(cmake) && read_file(cmake.string()).find(declaration) != std::string::npos)
      return entry.path().string();
  }
  return "";
}

// The default column of every table row whose first cell is `name` (a README of several plugins may list
// a parameter name once per plugin).
std::set<std::string> documented_defaults(const std::string& readme, const std::string& name) {
  std::set<std::string> defaults;
  std::istringstream lines(readme);
  const std::string head = "| `" + name + "` | ";
  for (std::string line; std::getline(lines, line);) {
    if (line.compare(0, head.size(), head) != 0) continue;
    const std::size_t end = line.find(" |", head.size());
    defaults.insert(line.substr(head.size(), end == std::string::npos ? std::string::npos : end - head.size()));
  }
  return defaults;
}

TEST(PluginReadmes, EveryParameterIsInItsPluginsTableWithItsDefault) {
  int checked = 0;
  for (const char* manifest : {"/robots/raigor_ur5e/manifest.yaml", "/robots/raigor_ur10e/manifest.yaml"}) {
    const Result info = run("info --json " + kSource + manifest);
    ASSERT_EQ(info.exit_code, 0) << info.err;
    const nlohmann::json listing = nlohmann::json::parse(info.out);
    for (const auto& plugin : listing.at("plugins")) {
      if (!plugin.contains("parameters")) continue;  // a disabled instance is not loaded
      const std::string folder = plugin_folder(plugin.at("library").get<std::string>());
      ASSERT_TRUE(!folder.empty() && std::filesystem::exists(folder + "/README.md"))
          << "no plugins/ folder with a README builds " << plugin.at("library");
      const std::string readme = read_file(folder + "/README.md");
      for (const auto& parameter : plugin.at("parameters")) {
        const std::string name = parameter.at("name");
        const std::set<std::string> defaults = documented_defaults(readme, name);
        EXPECT_FALSE(defaults.empty()) << folder << "/README.md has no row for `" << name << "` ("
                                       << plugin.at("plugin").get<std::string>() << ")";
        if (!defaults.empty()) {
          EXPECT_EQ(defaults.count(parameter.at("default").get<std::string>()), 1u)
              << folder << "/README.md: `" << name << "` default " << parameter.at("default");
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 200);  // both manifests' plugins, not an empty listing
}

}  // namespace
