#include "cairn/core/factor_plugin.h"

#include <dlfcn.h>

#include <exception>
#include <utility>

#include <glog/logging.h>

#include "shared_object_check.h"

namespace cairn {
namespace {

std::string LastDlError() {
  const char* error = dlerror();
  return error == nullptr ? "unknown error" : error;
}

// Checks the plugin's info against this build's headers before any of its other code runs.
Status CheckInfo(const FactorPluginInfo* info) {
  if (info == nullptr)
    return Status::InvalidArgument(std::string(kFactorPluginEntryPoint) + " returned null");
  if (info->abi_version != kFactorPluginAbiVersion) {
    return Status::FailedPrecondition(
        "plugin ABI version " + std::to_string(info->abi_version) + ", this cairn has " +
        std::to_string(kFactorPluginAbiVersion) + ": rebuild the plugin against this cairn");
  }
  const FactorPluginInfo expected = internal::MakeFactorPluginInfo(nullptr, nullptr);
  const auto sizes = [](const FactorPluginInfo& i) {
    return std::to_string(i.factor_type_size) + "/" + std::to_string(i.factor_size) + "/" +
           std::to_string(i.status_size) + "/" + std::to_string(i.registry_size) + "/" +
           std::to_string(i.variable_type_size) + "/" + std::to_string(i.vertex_size);
  };
  if (sizes(*info) != sizes(expected)) {
    return Status::FailedPrecondition(
        "plugin built against different cairn headers (sizeof FactorType/Factor/Status/"
        "FactorRegistry/VariableType/Vertex " +
        sizes(*info) + ", here " + sizes(expected) + "): rebuild the plugin against this cairn");
  }
  if (info->name == nullptr || info->register_factors == nullptr) {
    return Status::InvalidArgument("plugin info has no name or no register function");
  }
  return Status::Ok();
}

// Everything after dlopen. The scratch registry holds std::functions whose code is the plugin's:
// it is gone when this returns, before the caller may dlclose the handle on failure.
Status RegisterFromHandle(void* handle, FactorRegistry* registry, std::vector<std::string>* tags) {
  dlerror();
  void* symbol = dlsym(handle, kFactorPluginEntryPoint);
  if (symbol == nullptr) {
    return Status::InvalidArgument(
        "not a cairn factor plugin: no entry point '" + std::string(kFactorPluginEntryPoint) +
        "' (define it with CAIRN_FACTOR_PLUGIN from cairn/core/factor_plugin.h)");
  }
  // POSIX guarantees that a dlsym'ed function's address converts to a function pointer.
  const auto entry_point = reinterpret_cast<FactorPluginEntryPoint>(symbol);
  const FactorPluginInfo* info = entry_point();
  CAIRN_RETURN_IF_ERROR(CheckInfo(info));
  const std::string name = info->name;

  FactorRegistry scratch;
  Status status;
  try {  // nothing throws across cairn's API, also not a plugin's exception
    status = info->register_factors(&scratch);
  } catch (const std::exception& e) {
    status = Status::Internal(std::string("threw ") + e.what());
  } catch (...) {
    status = Status::Internal("threw an exception that is not a std::exception");
  }
  if (!status.ok())
    return status.WithPrefix("plugin '" + name + "' failed to register its factors");
  std::vector<std::string> plugin_tags = scratch.VariableTags();
  for (const std::string& tag : scratch.Tags()) plugin_tags.push_back(tag);
  if (plugin_tags.empty()) {
    return Status::InvalidArgument("plugin '" + name +
                                   "' registered no factor type and no variable type");
  }
  CAIRN_RETURN_IF_ERROR(registry->MergeFrom(&scratch));
  std::string joined;
  for (const std::string& tag : plugin_tags) joined += (joined.empty() ? "" : " ") + tag;
  VLOG(1) << "factor plugin '" << name << "' registered " << joined;
  if (tags != nullptr) *tags = plugin_tags;
  return Status::Ok();
}

}  // namespace

Status LoadFactorPlugin(const std::string& path, FactorRegistry* registry,
                        std::vector<std::string>* tags) {
  if (path.empty()) return Status::InvalidArgument("empty plugin path");
  // dlopen searches the library path for a bare name; a plugin is always a file.
  const std::string file = path.find('/') == std::string::npos ? "./" + path : path;
  // A truncated or foreign file would crash the process inside dlopen (SIGBUS).
  CAIRN_RETURN_IF_ERROR(internal::CheckLoadableSharedObject(file).WithPrefix(path));
  dlerror();
  // RTLD_NOW: an unresolved symbol fails here, not at a later call. RTLD_LOCAL: the plugin's
  // symbols do not leak into other plugins (it reaches cairn through its own libcairn_core
  // dependency, the host's copy).
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) return Status::NotFound(path + ": cannot open plugin: " + LastDlError());
  const Status status = RegisterFromHandle(handle, registry, tags);
  if (!status.ok()) {
    // Nothing of the plugin is referenced any more. (Opened twice, the first load stays.)
    dlclose(handle);
    return status.WithPrefix(path);
  }
  // Never dlclose'd: the registry holds the plugin's std::functions and its costs' vtables.
  return Status::Ok();
}

Status LoadFactorPlugins(std::string_view comma_separated_paths, FactorRegistry* registry) {
  if (comma_separated_paths.empty()) return Status::Ok();
  // The whole list is checked before anything is loaded.
  std::vector<std::string> paths;
  size_t begin = 0;
  while (true) {
    const size_t end = comma_separated_paths.find(',', begin);
    paths.emplace_back(comma_separated_paths.substr(
        begin, end == std::string_view::npos ? std::string_view::npos : end - begin));
    if (paths.back().empty()) {
      return Status::InvalidArgument("empty plugin path in the list '" +
                                     std::string(comma_separated_paths) + "'");
    }
    if (end == std::string_view::npos) break;
    begin = end + 1;
  }
  for (const std::string& path : paths) CAIRN_RETURN_IF_ERROR(LoadFactorPlugin(path, registry));
  return Status::Ok();
}

}  // namespace cairn
