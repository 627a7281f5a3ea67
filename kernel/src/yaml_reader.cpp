#include "yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

namespace emma::yaml {
namespace {

SourceLocation location_of(const YAML::Mark& mark, const std::string& file) {
  SourceLocation loc;
  loc.file = file;
  if (mark.line >= 0) {
    loc.line = mark.line + 1;
    loc.column = mark.column + 1;
  }
  return loc;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

const char* node_kind(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Scalar:
      return "a scalar";
    case YAML::NodeType::Null:
      return "empty";
    default:
      return "undefined";
  }
}

}  // namespace

SourceLocation Field::where() const {
  return location_of(node.Mark(), file);
}

void Field::fail(const std::string& message) const {
  throw ConfigError(where(), path, message);
}

bool Field::has(const std::string& key) const {
  return node.IsMap() && node[key].IsDefined();
}

Field Field::child(const std::string& key) const {
  expect_map();
  const std::string child_path = path.empty() ? key : path + "." + key;
  YAML::Node c = node[key];
  if (!c.IsDefined()) throw ConfigError(where(), child_path, "missing required field '" + key + "'");
  return Field{c, file, child_path};
}

Field Field::optional_child(const std::string& key) const {
  const std::string child_path = path.empty() ? key : path + "." + key;
  return Field{node.IsMap() ? node[key] : YAML::Node(YAML::NodeType::Undefined), file, child_path};
}

Field Field::element(std::size_t i) const {
  return Field{node[i], file, path + "[" + std::to_string(i) + "]"};
}

void Field::expect_map() const {
  if (!node.IsMap()) fail(std::string("expected a map, found ") + node_kind(node));
}

void Field::expect_sequence() const {
  if (!node.IsSequence()) fail(std::string("expected a list, found ") + node_kind(node));
}

void Field::check_keys(std::initializer_list<const char*> allowed) const {
  expect_map();
  const std::vector<std::string> names(allowed.begin(), allowed.end());
  for (const auto& kv : node) {
    const std::string key = this->key(kv.first);
    if (std::find(names.begin(), names.end(), key) != names.end()) continue;
    std::string message = "unknown key '" + key + "'";
    const std::string hint = closest_match(key, names);
    if (!hint.empty()) message += " (did you mean '" + hint + "'?)";
    const std::string child_path = path.empty() ? key : path + "." + key;
    throw ConfigError(location_of(kv.first.Mark(), file), child_path, message);
  }
}

std::string Field::key(const YAML::Node& key_node) const {
  if (!key_node.IsScalar())
    throw ConfigError(location_of(key_node.Mark(), file), path,
                      std::string("a key must be a name, found ") + node_kind(key_node));
  return key_node.Scalar();
}

std::string Field::as_string() const {
  if (!node.IsScalar()) fail(std::string("expected a string, found ") + node_kind(node));
  return node.Scalar();
}

double Field::as_double() const {
  if (!node.IsScalar()) fail(std::string("expected a number, found ") + node_kind(node));
  const std::string& text = node.Scalar();
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  double value = 0.0;
  in >> value;
  if (in.fail() || !in.eof() || !std::isfinite(value)) {
    // Accept YAML's own spellings (e.g. 1e4 parses above; .inf is rejected on purpose: finite numbers only).
    fail("expected a finite number, found '" + text + "'");
  }
  return value;
}

long long Field::as_int() const {
  if (!node.IsScalar()) fail(std::string("expected an integer, found ") + node_kind(node));
  const std::string& text = node.Scalar();
  std::size_t used = 0;
  long long value = 0;
  try {
    value = std::stoll(text, &used, 10);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) fail("expected an integer, found '" + text + "'");
  return value;
}

std::uint64_t Field::as_uint64() const {
  const long long v = as_int();
  if (v < 0) fail("expected a non-negative integer, found " + std::to_string(v));
  return static_cast<std::uint64_t>(v);
}

bool Field::as_bool() const {
  if (node.IsScalar()) {
    const std::string& text = node.Scalar();
    if (text == "true" || text == "True" || text == "TRUE") return true;
    if (text == "false" || text == "False" || text == "FALSE") return false;
  }
  fail("expected true or false, found '" + (node.IsScalar() ? node.Scalar() : std::string(node_kind(node))) +
       "'");
}

Field load_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(SourceLocation{path, 0, 0}, "", "cannot open file");
  try {
    YAML::Node root = YAML::Load(in);
    if (!root.IsDefined() || root.IsNull())
      throw ConfigError(SourceLocation{path, 1, 1}, "", "the file is empty");
    return Field{root, path, ""};
  } catch (const YAML::Exception& e) {
    throw ConfigError(location_of(e.mark, path), "", "YAML syntax error: " + e.msg);
  }
}

std::string closest_match(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  // Close enough to be a typo: at most a third of the word, and at least one character.
  if (best_distance <= std::max<std::size_t>(1, word.size() / 3)) return best;
  return "";
}

std::string count_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, v < 1e15 ? "%.0f" : "%.3g", v);
  return text;
}

bool is_file(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

std::string resolve_path(const std::string& directory, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || directory.empty()) return p.lexically_normal().string();
  return (std::filesystem::path(directory) / p).lexically_normal().string();
}

Eigen::Vector3d read_vector3(const Field& f) {
  f.expect_sequence();
  if (f.node.size() != 3) f.fail("expected 3 numbers, found " + std::to_string(f.node.size()));
  return {f.element(0).as_double(), f.element(1).as_double(), f.element(2).as_double()};
}

Eigen::Vector2d read_vector2(const Field& f) {
  f.expect_sequence();
  if (f.node.size() != 2) f.fail("expected 2 numbers, found " + std::to_string(f.node.size()));
  return {f.element(0).as_double(), f.element(1).as_double()};
}

double read_positive(const Field& f, const char* what) {
  const double v = f.as_double();
  if (!(v > 0.0)) f.fail(std::string(what) + " must be > 0, found " + f.node.Scalar());
  return v;
}

}  // namespace emma::yaml
