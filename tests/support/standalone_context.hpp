// A PluginContext without a robot or world, for creating plugin instances directly through the loader.
#pragma once

#include <string>
#include <utility>

#include "emma/plugin.hpp"

namespace emma::test_support {

class StandaloneContext final : public PluginContext {
 public:
  explicit StandaloneContext(ParameterSet p, std::string name = "under_test")
      : name_(std::move(name)), params_(std::move(p)) {}
  const std::string& instance_name() const noexcept override { return name_; }
  const ParameterSet& parameters() const noexcept override { return params_; }
  const RobotModel* robot() const noexcept override { return nullptr; }
  const World* world() const noexcept override { return nullptr; }
  Plugin* find_instance(PluginKind, std::string_view) const noexcept override { return nullptr; }
  std::string resolve_path(std::string_view p) const override { return std::string(p); }

 private:
  std::string name_;
  ParameterSet params_;
};

}  // namespace emma::test_support
