// The policy kinds, in one table: each kind's name (a scenario's policy.type), its parameter
// struct (policy.params), its factory and the files it loads. Scenario loading and validation,
// campaign sampling, the closed loop and the Python module all go through it; adding a kind is
// adding an alternative to PolicyParams and its row in registry.cpp.
#pragma once

#include <memory>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "isim/policy/builtin.hpp"
#include "isim/policy/plugin_policy.hpp"
#include "isim/policy/policy.hpp"
#include "isim/policy/torchscript_policy.hpp"

namespace isim::policy {

// Kind "none": no policy, the scenario's scripted commands fly; it takes no params.
struct NoPolicyParams {
  template <class Archive>
  void Serialize(Archive*) {}
};

// The params of a scenario's policy; the alternative is its kind.
using PolicyParams = std::variant<NoPolicyParams, PaperNnParams, IbvsParams, PnParams, PursuitParams,
                                  PluginParams, TorchScriptParams>;

// Every kind's name, in table order: none, paper_nn, ibvs, pn, pursuit, plugin, torchscript.
const std::vector<std::string>& PolicyKindNames();
// The kind of `params`.
const std::string& PolicyKindName(const PolicyParams& params);
// The default params of the kind named `name`; throws InputError naming the kinds for another name.
PolicyParams DefaultPolicyParams(const std::string& name);
inline bool HasPolicy(const PolicyParams& params) { return !std::holds_alternative<NoPolicyParams>(params); }

// Calls f(&params_struct) with the chosen kind's params struct (not for kind "none"); returns
// f's result, or `none_result` for kind none. The const overload passes a const pointer.
template <class R, class Params, class F>
R VisitPolicyParams(Params* params, R none_result, F&& f) {
  static_assert(std::is_same_v<std::remove_const_t<Params>, PolicyParams>);
  return std::visit(
      [&](auto& p) -> R {
        if constexpr (std::is_same_v<std::decay_t<decltype(p)>, NoPolicyParams>) {
          return none_result;
        } else {
          return f(&p);
        }
      },
      *params);
}

// A file a policy loads: its key under policy.params, the name given, where it resolves to.
struct PolicyFileRef {
  std::string key;       // e.g. "policy_file", "path"
  std::string given;
  std::string resolved;
  std::string what;      // e.g. "network file (JSON)"
};
// The files the policy of `params` loads, relative names resolved against `base_dir` (the
// scenario's folder) as its factory resolves them.
std::vector<PolicyFileRef> PolicyFiles(const PolicyParams& params, const std::string& base_dir);

// The checks across the params' fields; throws FieldError keyed like params.
void ValidatePolicyParams(const PolicyParams& params);

// The policy of `params` (kind "none" has none: InvariantError). Throws InputError for bad
// parameters or files, as the kind's factory documents.
std::unique_ptr<Policy> MakePolicy(const PolicyParams& params, const std::string& base_dir);

}  // namespace isim::policy
