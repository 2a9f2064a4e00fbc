#include "isim/flight/make_policy.hpp"

#include <filesystem>

#include "isim/base/errors.hpp"
#include "isim/policy/builtin.hpp"
#include "isim/policy/plugin_policy.hpp"
#include "isim/policy/torchscript_policy.hpp"

namespace isim::flight {

std::unique_ptr<policy::Policy> MakePolicy(const Scenario& s) {
  const auto& p = s.policy;
  const std::string base = std::filesystem::path(s.source_path).parent_path().string();
  if (p.type == "paper_nn") return policy::MakePaperNnPolicy(p.paper_nn, base);
  if (p.type == "ibvs") return policy::MakeIbvsPolicy(p.ibvs);
  if (p.type == "pn") return policy::MakePnPolicy(p.pn);
  if (p.type == "pursuit") return policy::MakePursuitPolicy(p.pursuit);
  if (p.type == "plugin") return policy::MakePluginPolicy(p.plugin, base);
  if (p.type == "torchscript") return policy::MakeTorchScriptPolicy(p.torchscript, base);
  throw InputError(s.source_path + ": key 'policy.type': '" + p.type + "' is not a policy");
}

}  // namespace isim::flight
