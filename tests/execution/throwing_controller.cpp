// A controller plugin built only for the tests: it forwards to another controller instance (`inner`) and,
// from `throw_at_s` on, throws out of tick() as a plugin with a bug would, to show that the execution loop
// catches it at the plugin boundary and brings the robot to rest.
#include <stdexcept>
#include <string>

#include "emma/controller.hpp"
#include "emma/param_spec.hpp"
#include "emma/plugin_export.hpp"

namespace {

const emma::ParamSpec kParams[] = {
    emma::string_param("inner", "f3b", "controller it forwards to"),
    emma::real_param("throw_at_s", "1.0", "s", "first tick that throws").at_least(0.0),
};

class ThrowingController final : public emma::Controller {
 public:
  explicit ThrowingController(const emma::PluginContext& c)
      : throw_at_(c.parameters().get_double("throw_at_s")) {
    inner_ = static_cast<const emma::Controller*>(
        c.find_instance(emma::PluginKind::kController, c.parameters().get_string("inner")));
    if (inner_ == nullptr)
      throw std::runtime_error("no controller '" + c.parameters().get_string("inner") + "'");
  }
  std::uint8_t channels() const noexcept override { return inner_->channels(); }
  std::unique_ptr<emma::Workspace> make_workspace() const override { return inner_->make_workspace(); }
  emma::Status reset(const emma::PathView& reference, emma::Workspace& ws) const override {
    return inner_->reset(reference, ws);
  }
  emma::Status tick(const emma::ControllerInput& in, emma::ControllerOutput& out,
                    emma::Workspace& ws) const override {
    if (in.t >= throw_at_)
      throw std::out_of_range("throwing_controller: index 7 past the end of a 6-joint arm");
    return inner_->tick(in, out, ws);
  }

 private:
  const emma::Controller* inner_ = nullptr;
  double throw_at_;
};

const emma::PluginDescriptor kPlugins[] = {emma::describe<ThrowingController>(
    "throwing_controller", "test: forwards to a controller, then throws", kParams)};

}  // namespace

EMMA_PLUGIN_LIBRARY("1.0.0-test", kPlugins)
