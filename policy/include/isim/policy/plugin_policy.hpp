// Shared-library policy plug-ins: a Policy backed by a .so that implements the C ABI of
// isim/policy/plugin_abi.h (see policy/README-plugins.md).
#pragma once

#include <memory>
#include <string>

#include "isim/policy/plugin_abi.h"
#include "isim/policy/policy.hpp"

namespace isim::policy {

// Scenario parameters of `policy: {type: plugin, params: {...}}`.
struct PluginParams {
  std::string path;    // the .so file; a relative path is resolved against the scenario's folder
  std::string config;  // free text handed unchanged to isim_policy_create (the plug-in's syntax)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("path", &path);
    a->Visit("config", &config);
  }
};

// Loads the plug-in and creates one instance with seed 0 (so a bad config fails here, not
// mid-campaign). Reset(seed) destroys the instance and creates a new one with `seed`; Act calls
// isim_policy_act. name() is "plugin:<file name>".
// `base_dir` resolves a relative params.path (empty: the working directory).
// Throws isim::InputError naming the resolved file if: the path is empty or the file does not
// exist; dlopen fails (with dlerror's text); one of the four isim_policy_* symbols is missing
// (naming it); the ABI version differs (both numbers); isim_policy_create returns NULL (with the
// plug-in's message; also from Reset).
// Act throws std::runtime_error naming the file with the plug-in's message if act returns
// non-zero or throws a C++ exception, or if the action is not finite.
std::unique_ptr<Policy> MakePluginPolicy(const PluginParams& params, const std::string& base_dir);
// The shared library MakePluginPolicy opens: params.path, relative to `base_dir`, made absolute.
std::string PluginLibraryPath(const PluginParams& params, const std::string& base_dir);

// The C mirrors of the policy structs (field by field; NaN/inf pass through unchanged).
isim_observation ToC(const Observation& obs);
Action FromC(const isim_action& act);

}  // namespace isim::policy
