// Validated parameter values handed to a plugin at creation. The kernel fills every key of the plugin's
// schema (defaults included, ranges checked), so a plugin's get() of a key in its own schema cannot fail.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace emma {

using ParamValue =
    std::variant<bool, long long, double, std::string, std::vector<double>, std::vector<std::string>>;

class ParameterSet {
 public:
  void set(const std::string& name, ParamValue value) { values_[name] = std::move(value); }
  bool contains(const std::string& name) const { return values_.count(name) != 0; }
  const std::map<std::string, ParamValue>& values() const { return values_; }

  // Throws std::out_of_range / std::bad_variant_access only on a programming error (key or type not in the
  // schema); call at creation time, never on a hot path.
  template <class T>
  const T& get(const std::string& name) const {
    return std::get<T>(values_.at(name));
  }
  double get_double(const std::string& name) const { return get<double>(name); }
  long long get_int(const std::string& name) const { return get<long long>(name); }
  bool get_bool(const std::string& name) const { return get<bool>(name); }
  const std::string& get_string(const std::string& name) const { return get<std::string>(name); }
  const std::vector<double>& get_vector(const std::string& name) const {
    return get<std::vector<double>>(name);
  }
  const std::vector<std::string>& get_strings(const std::string& name) const {
    return get<std::vector<std::string>>(name);
  }

 private:
  std::map<std::string, ParamValue> values_;
};

}  // namespace emma
