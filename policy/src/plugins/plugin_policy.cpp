// Shared-library policy plug-ins: dlopen, symbol and version checks, and the Policy adapter.
#include "isim/policy/plugin_policy.hpp"

#include "isim/base/paths.hpp"

#include <dlfcn.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

#include "isim/base/errors.hpp"

namespace isim::policy {

static_assert(ISIM_CZ_SOURCE_NONE == static_cast<int>(DistanceSource::kNone));
static_assert(ISIM_CZ_SOURCE_TRUE == static_cast<int>(DistanceSource::kTrue));
static_assert(ISIM_CZ_SOURCE_FIXED == static_cast<int>(DistanceSource::kFixed));
static_assert(ISIM_CZ_SOURCE_BOX_SIZE == static_cast<int>(DistanceSource::kBoxSize));

isim_observation ToC(const Observation& o) {
  isim_observation c{};
  c.t_s = o.t_s;
  c.target_valid = o.target_valid ? 1 : 0;
  c.target_age_s = o.target_age_s;
  for (int i = 0; i < 2; ++i) {
    c.p_bar[i] = o.p_bar[i];
    c.p_px[i] = o.p_px[i];
    c.box_size_px[i] = o.box_size_px[i];
  }
  c.focal_px = o.focal_px;
  c.q_WB[0] = o.q_WB.w();
  c.q_WB[1] = o.q_WB.x();
  c.q_WB[2] = o.q_WB.y();
  c.q_WB[3] = o.q_WB.z();
  c.yaw_rad = o.yaw_rad;
  for (int i = 0; i < 3; ++i) {
    c.v_W_mps[i] = o.v_W_mps[i];
    c.v_G_mps[i] = o.v_G_mps[i];
    c.w_B_radps[i] = o.w_B_radps[i];
  }
  c.forward_speed_cmd_mps = o.forward_speed_cmd_mps;
  c.c_z_m = o.c_z_m;
  c.c_z_source = static_cast<int32_t>(o.c_z_source);
  return c;
}

Action FromC(const isim_action& c) {
  Action a;
  a.v_G_mps = Eigen::Vector3d(c.v_G_mps[0], c.v_G_mps[1], c.v_G_mps[2]);
  a.yaw_rate_radps = c.yaw_rate_radps;
  return a;
}

namespace {

// Room for a plug-in's error message, NUL included.
constexpr size_t kErrLen = 1024;

// The loaded library and its entry points; shared by every instance created from it.
struct Library {
  std::string file;  // resolved path, for messages
  void* handle = nullptr;
  isim_policy_create_fn create = nullptr;
  isim_policy_act_fn act = nullptr;
  isim_policy_destroy_fn destroy = nullptr;

  Library() = default;
  Library(const Library&) = delete;
  Library& operator=(const Library&) = delete;
  ~Library() {
    if (handle) dlclose(handle);
  }

  std::string Prefix() const { return "policy plug-in '" + file + "': "; }

  // dlsym with a clear error naming the symbol.
  void* Symbol(const char* name) const {
    dlerror();
    void* sym = dlsym(handle, name);
    if (!sym) {
      const char* e = dlerror();
      throw InputError(Prefix() + "missing symbol '" + name + "'" +
                       (e ? std::string(" (") + e + ")" : std::string()) +
                       "; a plug-in must define isim_policy_abi_version, isim_policy_create, "
                       "isim_policy_act and isim_policy_destroy with C linkage");
    }
    return sym;
  }
};

std::string Terminated(char* err) {
  err[kErrLen - 1] = '\0';
  return err[0] ? std::string(err) : std::string("(no message)");
}

std::shared_ptr<Library> Open(const PluginParams& params, const std::string& base_dir) {
  namespace fs = std::filesystem;
  if (params.path.empty()) throw InputError("policy plug-in: params.path is empty");
  // An absolute path: dlopen must not search LD_LIBRARY_PATH for a bare file name.
  const fs::path p = PluginLibraryPath(params, base_dir);
  std::error_code ec;
  auto lib = std::make_shared<Library>();
  lib->file = p.string();
  if (!fs::is_regular_file(p, ec)) {
    throw InputError(lib->Prefix() + "file not found (params.path '" + params.path + "'" +
                     (base_dir.empty() ? std::string() : " relative to '" + base_dir + "'") + ")");
  }
  dlerror();
  lib->handle = dlopen(lib->file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!lib->handle) {
    const char* e = dlerror();
    throw InputError(lib->Prefix() + "dlopen failed: " + (e ? e : "unknown error"));
  }
  // Version first: a plug-in of another ABI may lack or mean other things by the rest.
  auto version =
      reinterpret_cast<isim_policy_abi_version_fn>(lib->Symbol("isim_policy_abi_version"));
  const int v = version();
  if (v != ISIM_POLICY_ABI_VERSION) {
    throw InputError(lib->Prefix() + "ABI version mismatch: the plug-in was built for version " +
                     std::to_string(v) + ", this simulator implements version " +
                     std::to_string(ISIM_POLICY_ABI_VERSION) +
                     " (rebuild it against plugin_abi.h)");
  }
  lib->create = reinterpret_cast<isim_policy_create_fn>(lib->Symbol("isim_policy_create"));
  lib->act = reinterpret_cast<isim_policy_act_fn>(lib->Symbol("isim_policy_act"));
  lib->destroy = reinterpret_cast<isim_policy_destroy_fn>(lib->Symbol("isim_policy_destroy"));
  return lib;
}

class PluginPolicy final : public Policy {
 public:
  PluginPolicy(std::shared_ptr<Library> lib, std::string config)
      : lib_(std::move(lib)), config_(std::move(config)) {
    name_ = "plugin:" + std::filesystem::path(lib_->file).filename().string();
    Create(0);
  }
  ~PluginPolicy() override { Destroy(); }
  PluginPolicy(const PluginPolicy&) = delete;
  PluginPolicy& operator=(const PluginPolicy&) = delete;

  void Reset(std::uint64_t seed) override {
    Destroy();
    Create(seed);
  }

  Action Act(const Observation& obs) override {
    const isim_observation c_obs = ToC(obs);
    isim_action c_act{};
    char err[kErrLen] = {0};
    int rc = 0;
    try {
      rc = lib_->act(self_, &c_obs, &c_act, err, kErrLen);
    } catch (const std::exception& e) {
      throw std::runtime_error(lib_->Prefix() + "act threw: " + e.what());
    } catch (...) {
      throw std::runtime_error(lib_->Prefix() + "act threw an unknown exception");
    }
    if (rc != 0) {
      throw std::runtime_error(lib_->Prefix() + "act failed (code " + std::to_string(rc) +
                               "): " + Terminated(err));
    }
    Action a = FromC(c_act);
    if (!a.v_G_mps.allFinite() || !std::isfinite(a.yaw_rate_radps)) {
      throw std::runtime_error(lib_->Prefix() + "act returned a non-finite action");
    }
    return a;
  }

  std::string name() const override { return name_; }

 private:
  void Create(std::uint64_t seed) {
    char err[kErrLen] = {0};
    void* self = nullptr;
    try {
      self = lib_->create(config_.c_str(), seed, err, kErrLen);
    } catch (const std::exception& e) {
      throw InputError(lib_->Prefix() + "create threw: " + e.what());
    } catch (...) {
      throw InputError(lib_->Prefix() + "create threw an unknown exception");
    }
    if (!self) {
      throw InputError(lib_->Prefix() + "create failed (config '" + config_ +
                       "'): " + Terminated(err));
    }
    self_ = self;
  }

  void Destroy() {
    if (self_) lib_->destroy(self_);
    self_ = nullptr;
  }

  std::shared_ptr<Library> lib_;  // outlives self_: the instance's code lives in the library
  std::string config_;
  std::string name_;
  void* self_ = nullptr;
};

}  // namespace

std::string PluginLibraryPath(const PluginParams& params, const std::string& base_dir) {
  return ResolveAgainst(params.path, base_dir);
}

std::unique_ptr<Policy> MakePluginPolicy(const PluginParams& params, const std::string& base_dir) {
  return std::make_unique<PluginPolicy>(Open(params, base_dir), params.config);
}

}  // namespace isim::policy
