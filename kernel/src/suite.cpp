#include "emma/kernel/suite.hpp"

#include <filesystem>

#include "yaml_reader.hpp"

namespace emma {
namespace {

std::string existing_file(const yaml::Field& f, const std::string& directory, const char* what) {
  const std::string path = yaml::resolve_path(directory, f.as_string());
  if (!yaml::is_file(path)) f.fail(std::string(what) + " '" + path + "' does not exist");
  return path;
}

SuiteMethod parse_method(const yaml::Field& f, const std::string& directory) {
  f.expect_map();
  f.check_keys({"name", "manifest", "base_controller", "arm_controller", "reference"});
  SuiteMethod m;
  m.where = f.where();
  m.name = f.child("name").as_string();
  if (m.name.empty()) f.child("name").fail("a method needs a name");
  m.manifest = existing_file(f.child("manifest"), directory, "manifest");
  if (f.has("base_controller")) m.base_controller = f.child("base_controller").as_string();
  if (f.has("arm_controller")) m.arm_controller = f.child("arm_controller").as_string();
  if (f.has("reference")) {
    const yaml::Field r = f.child("reference");
    const std::string reference = r.as_string();
    if (reference == "task")
      m.reference = ReferenceSource::kTask;
    else if (reference != "plan")
      r.fail("reference must be plan or task, not '" + reference + "'");
  }
  return m;
}

SuiteEntry parse_entry(const yaml::Field& f, const std::string& directory) {
  f.expect_map();
  f.check_keys({"scenario", "label", "table", "v_max", "trials"});
  SuiteEntry e;
  e.where = f.where();
  e.scenario = existing_file(f.child("scenario"), directory, "scenario");
  if (f.has("label")) e.label = f.child("label").as_string();
  if (f.has("table")) {
    const yaml::Field t = f.child("table");
    const std::string table = t.as_string();
    if (table == "simulation")
      e.table = SuiteTable::kSimulation;
    else if (table == "experiment")
      e.table = SuiteTable::kExperiment;
    else if (table == "ablation")
      e.table = SuiteTable::kAblation;
    else
      t.fail("table must be simulation, experiment or ablation, not '" + table + "'");
  }
  if (f.has("v_max")) {
    const yaml::Field v = f.child("v_max");
    v.expect_sequence();
    for (std::size_t i = 0; i < v.node.size(); ++i)
      e.v_max.push_back(yaml::read_positive(v.element(i), "v_max"));
  }
  if (f.has("trials")) {
    const yaml::Field t = f.child("trials");
    const long long trials = t.as_int();
    if (trials < 1 || trials > 1000) t.fail("trials must be between 1 and 1000");
    e.trials = static_cast<int>(trials);
  }
  if (e.table == SuiteTable::kAblation && (e.trials != 1 || !e.v_max.empty()))
    f.fail("an ablation entry runs its scenario's variants once: no trials or v_max");
  return e;
}

}  // namespace

Suite load_suite(const std::string& path) {
  const yaml::Field root = yaml::load_file(path);
  root.expect_map();
  root.check_keys({"name", "description", "methods", "entries", "paper_values"});
  const std::string directory = std::filesystem::path(path).parent_path().string();
  Suite s;
  s.file = path;
  s.name = root.child("name").as_string();
  if (root.has("description")) s.description = root.child("description").as_string();
  if (root.has("paper_values"))
    s.paper_values = existing_file(root.child("paper_values"), directory, "paper values");
  const yaml::Field methods = root.child("methods");
  methods.expect_sequence();
  if (methods.node.size() == 0) methods.fail("a suite needs at least one method");
  for (std::size_t i = 0; i < methods.node.size(); ++i) {
    SuiteMethod m = parse_method(methods.element(i), directory);
    for (const SuiteMethod& other : s.methods)
      if (other.name == m.name) methods.element(i).child("name").fail("method name '" + m.name + "' repeats");
    s.methods.push_back(std::move(m));
  }
  const yaml::Field entries = root.child("entries");
  entries.expect_sequence();
  if (entries.node.size() == 0) entries.fail("a suite needs at least one entry");
  for (std::size_t i = 0; i < entries.node.size(); ++i)
    s.entries.push_back(parse_entry(entries.element(i), directory));
  return s;
}

std::string suite_path(const std::string& name, const std::string& suites_directory) {
  if (yaml::is_file(name)) return name;
  return suites_directory + "/" + name + ".yaml";
}

}  // namespace emma
