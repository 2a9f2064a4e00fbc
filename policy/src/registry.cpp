#include "isim/policy/registry.hpp"

#include <utility>

#include "isim/base/errors.hpp"

namespace isim::policy {
namespace {

// The table: one row per kind (the PolicyParams alternative): name, factory, files, checks.
template <class P>
struct Kind;

template <>
struct Kind<NoPolicyParams> {
  static constexpr const char* kName = "none";
  static std::unique_ptr<Policy> Make(const NoPolicyParams&, const std::string&) {
    ISIM_CHECK(false, "policy kind 'none' has no policy to make");
    return nullptr;
  }
  static std::vector<PolicyFileRef> Files(const NoPolicyParams&, const std::string&) { return {}; }
  static void Validate(const NoPolicyParams&) {}
};

template <>
struct Kind<PaperNnParams> {
  static constexpr const char* kName = "paper_nn";
  static std::unique_ptr<Policy> Make(const PaperNnParams& p, const std::string& base) { return MakePaperNnPolicy(p, base); }
  static std::vector<PolicyFileRef> Files(const PaperNnParams& p, const std::string& base) {
    return {{"policy_file", p.policy_file, PaperNnPolicyPath(p, base), "network file (JSON)"}};
  }
  static void Validate(const PaperNnParams& p) { ValidatePaperNnParams(p); }
};

template <>
struct Kind<IbvsParams> {
  static constexpr const char* kName = "ibvs";
  static std::unique_ptr<Policy> Make(const IbvsParams& p, const std::string&) { return MakeIbvsPolicy(p); }
  static std::vector<PolicyFileRef> Files(const IbvsParams&, const std::string&) { return {}; }
  static void Validate(const IbvsParams&) {}
};

template <>
struct Kind<PnParams> {
  static constexpr const char* kName = "pn";
  static std::unique_ptr<Policy> Make(const PnParams& p, const std::string&) { return MakePnPolicy(p); }
  static std::vector<PolicyFileRef> Files(const PnParams&, const std::string&) { return {}; }
  static void Validate(const PnParams&) {}
};

template <>
struct Kind<PursuitParams> {
  static constexpr const char* kName = "pursuit";
  static std::unique_ptr<Policy> Make(const PursuitParams& p, const std::string&) { return MakePursuitPolicy(p); }
  static std::vector<PolicyFileRef> Files(const PursuitParams&, const std::string&) { return {}; }
  static void Validate(const PursuitParams&) {}
};

template <>
struct Kind<PluginParams> {
  static constexpr const char* kName = "plugin";
  static std::unique_ptr<Policy> Make(const PluginParams& p, const std::string& base) { return MakePluginPolicy(p, base); }
  static std::vector<PolicyFileRef> Files(const PluginParams& p, const std::string& base) {
    return {{"path", p.path, PluginLibraryPath(p, base), "plug-in's shared library (.so)"}};
  }
  static void Validate(const PluginParams&) {}
};

template <>
struct Kind<TorchScriptParams> {
  static constexpr const char* kName = "torchscript";
  static std::unique_ptr<Policy> Make(const TorchScriptParams& p, const std::string& base) {
    return MakeTorchScriptPolicy(p, base);
  }
  static std::vector<PolicyFileRef> Files(const TorchScriptParams& p, const std::string& base) {
    return {{"path", p.path, TorchScriptModulePath(p, base), "TorchScript module (.pt)"}};
  }
  static void Validate(const TorchScriptParams&) {}
};

template <std::size_t... I>
std::vector<std::string> Names(std::index_sequence<I...>) {
  return {Kind<std::variant_alternative_t<I, PolicyParams>>::kName...};
}

template <std::size_t I = 0>
PolicyParams Default(const std::string& name) {
  if constexpr (I == std::variant_size_v<PolicyParams>) {
    std::string kinds;
    for (const auto& n : PolicyKindNames()) kinds += (kinds.empty() ? "" : ", ") + n;
    throw InputError("policy type '" + name + "' is not one of: " + kinds);
  } else {
    using P = std::variant_alternative_t<I, PolicyParams>;
    if (name == Kind<P>::kName) return P{};
    return Default<I + 1>(name);
  }
}

}  // namespace

const std::vector<std::string>& PolicyKindNames() {
  static const std::vector<std::string> names = Names(std::make_index_sequence<std::variant_size_v<PolicyParams>>());
  return names;
}

const std::string& PolicyKindName(const PolicyParams& params) { return PolicyKindNames().at(params.index()); }

PolicyParams DefaultPolicyParams(const std::string& name) { return Default(name); }

std::vector<PolicyFileRef> PolicyFiles(const PolicyParams& params, const std::string& base_dir) {
  return std::visit([&](const auto& p) { return Kind<std::decay_t<decltype(p)>>::Files(p, base_dir); }, params);
}

void ValidatePolicyParams(const PolicyParams& params) {
  std::visit([](const auto& p) { Kind<std::decay_t<decltype(p)>>::Validate(p); }, params);
}

std::unique_ptr<Policy> MakePolicy(const PolicyParams& params, const std::string& base_dir) {
  return std::visit([&](const auto& p) { return Kind<std::decay_t<decltype(p)>>::Make(p, base_dir); }, params);
}

}  // namespace isim::policy
