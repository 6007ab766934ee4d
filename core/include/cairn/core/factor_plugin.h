#ifndef CAIRN_CORE_FACTOR_PLUGIN_H_
#define CAIRN_CORE_FACTOR_PLUGIN_H_

#include <string>
#include <string_view>
#include <vector>

#include "cairn/core/factor.h"
#include "cairn/core/factor_registry.h"
#include "cairn/core/status.h"
#include "cairn/core/variable_type.h"
#include "cairn/core/vertex.h"

// Factor plugins: a shared library that registers factor types and variable types, loaded at run
// time (`cairn_optimize --plugins=a.so,b.so`, or LoadFactorPlugin in code). A plugin exports one C
// symbol, the entry point kFactorPluginEntryPoint, which returns a FactorPluginInfo; write it with
// the macro at the end of this file:
//
//   cairn::Status RegisterMyFactors(cairn::FactorRegistry* registry) {
//     CAIRN_RETURN_IF_ERROR(registry->Register(MyVariableType()));  // optional
//     return registry->Register(MyFactorType());
//   }
//   CAIRN_FACTOR_PLUGIN("my_factors", RegisterMyFactors)
//
// and build it as a MODULE library linked to cairn::core (a shared library, CAIRN_SHARED_LIBS), so
// that the plugin calls the same cairn code as the program loading it. See examples/custom_factor/.
//
// The boundary is C++ (FactorRegistry, FactorType's and VariableType's std::functions, Status): a
// plugin must be built against the headers of the cairn it is loaded into, with an ABI-compatible
// compiler and standard library (in practice: the same toolchain). The ABI version and the type
// sizes in FactorPluginInfo reject a plugin built against other headers before any of its code but
// the entry point runs.

namespace cairn {

// Bumped whenever what a plugin sees changes incompatibly: FactorPluginInfo, the entry point,
// or the layout or meaning of FactorType, Factor, VariableType, Vertex, Status or
// FactorRegistry.
// 2: FactorType::predict_absolute. 3: variable types (VariableType, Vertex::tag,
// FactorType::vertex_types / relative_pose / carries_se3_offset).
inline constexpr int kFactorPluginAbiVersion = 3;

// The entry point's name. Its signature: extern "C" const cairn::FactorPluginInfo* (void).
inline constexpr char kFactorPluginEntryPoint[] = "cairn_factor_plugin";

// What the entry point returns, in static storage. abi_version stays the first member forever,
// so that any host can read any plugin's version.
struct FactorPluginInfo {
  int abi_version;  // kFactorPluginAbiVersion of the headers the plugin was built with
  // sizeof of the types crossing the boundary, as the plugin's compiler saw them: a mismatch
  // means different headers even where abi_version agrees (a member added without a bump).
  int factor_type_size;
  int factor_size;
  int status_size;
  int registry_size;
  int variable_type_size;
  int vertex_size;
  const char* name;  // human-readable, e.g. "planar_motion"
  // Registers the plugin's factor and variable types into `registry`, which is empty (see
  // LoadFactorPlugin).
  Status (*register_factors)(FactorRegistry* registry);
};

using FactorPluginEntryPoint = const FactorPluginInfo* (*)();

// Loads the plugin at `path` (dlopen) and registers its factor and variable types into
// `registry`. A path without '/' is relative to the working directory (never searched for on the
// library path). Either every type of the plugin is registered or none is: the plugin registers
// into an empty registry, which is merged only when no tag clashes with `registry`'s. Errors,
// each starting with "path: ": the file cannot be opened (dlerror's reason), it has no entry
// point, its ABI version or type sizes differ from this cairn's, its registration fails (or
// throws), it registers nothing, or a tag is already registered ("tag 'X' is already
// registered"). A loaded plugin stays loaded until the process exits (the registry and the
// graphs' costs and manifolds hold its code), also when `registry` goes away. `tags`, if given,
// receives its tags: its variable tags, then its factor tags, each sorted.
Status LoadFactorPlugin(const std::string& path, FactorRegistry* registry,
                        std::vector<std::string>* tags = nullptr);

// Loads each plugin of a comma-separated list ("a.so,b.so"; empty: none) in order, stopping at
// the first failure; plugins loaded before it stay registered. A list with an empty item
// ("a.so,,b.so") is an error before anything is loaded.
Status LoadFactorPlugins(std::string_view comma_separated_paths, FactorRegistry* registry);

namespace internal {

// The FactorPluginInfo of a plugin compiled with these headers (used by CAIRN_FACTOR_PLUGIN).
inline FactorPluginInfo MakeFactorPluginInfo(const char* name,
                                             Status (*register_factors)(FactorRegistry*)) {
  return {kFactorPluginAbiVersion,
          static_cast<int>(sizeof(FactorType)),
          static_cast<int>(sizeof(Factor)),
          static_cast<int>(sizeof(Status)),
          static_cast<int>(sizeof(FactorRegistry)),
          static_cast<int>(sizeof(VariableType)),
          static_cast<int>(sizeof(Vertex)),
          name,
          register_factors};
}

}  // namespace internal
}  // namespace cairn

// Defines a plugin's entry point. `name` is a string literal, `register_function` a
// cairn::Status(cairn::FactorRegistry*) function. Use it once, at namespace scope, in one source
// file of the plugin.
#define CAIRN_FACTOR_PLUGIN(name, register_function)                                 \
  extern "C" __attribute__((visibility("default"))) const ::cairn::FactorPluginInfo* \
  cairn_factor_plugin() {                                                            \
    static const ::cairn::FactorPluginInfo info =                                    \
        ::cairn::internal::MakeFactorPluginInfo(name, register_function);            \
    return &info;                                                                    \
  }

#endif  // CAIRN_CORE_FACTOR_PLUGIN_H_
