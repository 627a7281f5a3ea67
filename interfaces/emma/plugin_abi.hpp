// The plugin ABI: the one symbol every plugin library exports, and the descriptor it returns.
//
// A plugin library is a shared object exporting exactly
//     extern "C" const emma::LibraryDescriptor* emma_plugin_library() noexcept;
// The returned descriptor lists the library's plugins (one library may carry several, e.g. all EMMa costs).
// The kernel dlopens the library, resolves that symbol, and checks before touching anything else:
//   abi_version == kPluginAbiVersion, the sizeof/alignof of both descriptor structs match the kernel's,
//   cxx_abi == kCxxAbiTag (plugins and kernel share C++ types, so the standard library ABI must match),
//   and, when an instance is made, that the plugin's kind is the kind the manifest asked for.
// Instances come from create() and go back through destroy() of the same library, before it is closed.
// Nothing may throw across these functions (they are noexcept); create() reports failure through `error`.
// Plugins do not register themselves from static constructors: the descriptor is the whole contract, so the
// same entry point also serves a static build with an explicit table of descriptors.
#pragma once

#include <cstddef>
#include <cstdint>

#define EMMA_PLUGIN_ENTRY_SYMBOL "emma_plugin_library"

#if defined(_WIN32)
#define EMMA_PLUGIN_EXPORT __declspec(dllexport)
#else
#define EMMA_PLUGIN_EXPORT __attribute__((visibility("default")))
#endif

namespace emma {

class Plugin;
class PluginContext;

// Bumped whenever LibraryDescriptor, PluginDescriptor, ParamSpec, PluginContext or any interface class
// changes layout or meaning.
// 2: PlantMeasurement carries a twist. 3: InterpolationReport counts segments_sliding.
// 4: Controller::switch_reference.
inline constexpr std::uint32_t kPluginAbiVersion = 5;

// Encodes the C++ standard library ABI the library was built against (libstdc++ dual ABI switch).
#if defined(_GLIBCXX_USE_CXX11_ABI)
inline constexpr std::uint32_t kCxxAbiTag = 0x4C530000u + _GLIBCXX_USE_CXX11_ABI;  // "LS" + flag
#else
inline constexpr std::uint32_t kCxxAbiTag = 0x4F540000u;  // "OT": other standard library
#endif

enum class PluginKind : std::uint32_t {
  kCost = 1,               // residual terms of the path problem, Eq. (1)
  kConstraint = 2,         // hard constraints, Eq. (12)-(13)
  kIkSolver = 3,           // analytic or iterative inverse kinematics
  kCollisionEnvelope = 4,  // sample points along the robot, Fig. 4
  kDistanceField = 5,      // ESDF distance and gradient
  kController = 6,         // base MPC, F3B, baselines
  kSolver = 7,             // nonlinear least-squares backends
  kPlant = 8,              // simulated robot
  kInterpolator = 9,       // joint-configuration interpolation, Algorithm 2
};

// Stable lowercase names, used in manifests and messages. Returns nullptr for an unknown value.
inline const char* kind_name(PluginKind k) noexcept {
  switch (k) {
    case PluginKind::kCost:
      return "cost";
    case PluginKind::kConstraint:
      return "constraint";
    case PluginKind::kIkSolver:
      return "ik_solver";
    case PluginKind::kCollisionEnvelope:
      return "collision_envelope";
    case PluginKind::kDistanceField:
      return "distance_field";
    case PluginKind::kController:
      return "controller";
    case PluginKind::kSolver:
      return "solver";
    case PluginKind::kPlant:
      return "plant";
    case PluginKind::kInterpolator:
      return "interpolator";
  }
  return nullptr;
}

enum class ParamType : std::uint32_t {
  kBool = 1,
  kInt = 2,
  kDouble = 3,
  kString = 4,
  kVector = 5,      // list of doubles
  kStringList = 6,  // list of strings (choices, when given, apply to each)
};

// One entry of a plugin's parameter schema. Plain data, so a library can define its schema as a static array.
struct ParamSpec {
  const char* name;  // snake_case key in the manifest
  ParamType type;
  const char*
      default_value;  // YAML text ("0.05", "true", "[1, 2, 3]", "ur5e"); nullptr: the value is required
  double min;         // inclusive range for int/double and for each vector element (use -HUGE_VAL /
  double max;         //   HUGE_VAL for unbounded)
  std::uint32_t vector_size;   // required length of a vector or string list, 0 = any length
  const char* const* choices;  // allowed strings (nullptr-terminated), nullptr = any string
  const char* unit;            // "m", "rad/s", "" for none
  const char* doc;             // one line
};

struct PluginCreateError {
  char message[512];  // filled by create() on failure, NUL-terminated
};

struct PluginDescriptor {
  PluginKind kind;
  const char* name;         // unique among all loaded libraries, e.g. "ur_ik"
  const char* description;  // one line
  const ParamSpec* params;
  std::size_t param_count;
  // Returns an instance (an object of the interface class of `kind`, seen through its Plugin base) or
  // nullptr, with a reason in `error`.
  Plugin* (*create)(const PluginContext& context, PluginCreateError& error) noexcept;
  void (*destroy)(Plugin* instance) noexcept;
};

struct LibraryDescriptor {
  std::uint32_t abi_version;
  std::uint32_t library_descriptor_size;
  std::uint32_t library_descriptor_align;
  std::uint32_t plugin_descriptor_size;
  std::uint32_t plugin_descriptor_align;
  std::uint32_t cxx_abi;
  const char* version;  // the library's own version, free text
  const PluginDescriptor* plugins;
  std::size_t plugin_count;
};

using PluginEntryFunction = const LibraryDescriptor* (*)() noexcept;

}  // namespace emma
