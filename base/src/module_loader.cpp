#include "isim/base/module_loader.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>

#include "object_paths.hpp"

// Set by base/CMakeLists.txt: the build tree's module folder, the configured install module
// folder and the paths to it from the install's bin folder and from its Python package.
#ifndef ISIM_BUILD_MODULE_DIR
#error "ISIM_BUILD_MODULE_DIR must be defined"
#endif
#ifndef ISIM_INSTALL_MODULE_DIR
#error "ISIM_INSTALL_MODULE_DIR must be defined"
#endif
#ifndef ISIM_MODULE_DIR_FROM_BINDIR
#error "ISIM_MODULE_DIR_FROM_BINDIR must be defined"
#endif
#ifndef ISIM_MODULE_DIR_FROM_PYTHONDIR
#error "ISIM_MODULE_DIR_FROM_PYTHONDIR must be defined"
#endif

namespace isim {

const char* const kModuleAbi = "interceptsim-modules-1";

namespace fs = std::filesystem;
using internal::IsRegularFile;
using internal::OwnObjectDir;

std::vector<std::string> ModuleCandidates(const std::string& name) {
  const std::string file = "lib" + name + ".so";
  if (const char* env = std::getenv("ISIM_MODULE_DIR"); env && *env) return {(fs::path(env) / file).string()};
  std::vector<std::string> out;
  if (const fs::path own = OwnObjectDir(); !own.empty()) {
    // An installed <prefix>/bin/interceptsim, or the installed Python package's _core module.
    out.push_back((own / ISIM_MODULE_DIR_FROM_BINDIR / file).lexically_normal().string());
    out.push_back((own / ISIM_MODULE_DIR_FROM_PYTHONDIR / file).lexically_normal().string());
  }
  out.push_back((fs::path(ISIM_BUILD_MODULE_DIR) / file).string());
  out.push_back((fs::path(ISIM_INSTALL_MODULE_DIR) / file).string());
  return out;
}

const void* LoadModule(const std::string& name, const std::string& needed_for) {
  static std::mutex mu;
  static std::map<std::string, const void*> loaded;
  std::lock_guard<std::mutex> lock(mu);
  if (auto it = loaded.find(name); it != loaded.end()) return it->second;
  std::string tried;
  for (const std::string& path : ModuleCandidates(name)) {
    if (!IsRegularFile(path)) {
      tried += "\n  " + path + ": no such file";
      continue;
    }
    // RTLD_LOCAL: the module's own copies of our libraries stay its own.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* err = dlerror();
      tried += "\n  " + path + ": " + (err ? err : "dlopen failed");
      continue;
    }
    const std::string symbol = "isim_module_" + name;
    using EntryFn = const void* (*)(const char*);
    const auto entry = reinterpret_cast<EntryFn>(dlsym(handle, symbol.c_str()));
    if (entry == nullptr) {
      tried += "\n  " + path + ": no symbol " + symbol + " (not an InterceptSim module)";
      continue;
    }
    const void* api = entry(kModuleAbi);
    if (api == nullptr) {
      tried += "\n  " + path + ": built for another InterceptSim (module interface is not " +
               std::string(kModuleAbi) + ")";
      continue;
    }
    loaded[name] = api;
    return api;
  }
  throw std::runtime_error("cannot load the module " + name + " (needed for " + needed_for +
                           "); tried:" + tried +
                           "\n  (build it with the project, or set ISIM_MODULE_DIR to the folder that holds lib" +
                           name + ".so)");
}

}  // namespace isim
