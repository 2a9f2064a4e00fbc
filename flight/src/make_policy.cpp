#include "isim/flight/make_policy.hpp"

#include <filesystem>

#include "isim/base/errors.hpp"
#include "isim/policy/registry.hpp"

namespace isim::flight {

std::unique_ptr<policy::Policy> MakePolicy(const Scenario& s) {
  if (!s.policy.present()) throw InputError(s.source_path + ": key 'policy.type': 'none' is not a policy");
  return policy::MakePolicy(s.policy.params, std::filesystem::path(s.source_path).parent_path().string());
}

}  // namespace isim::flight
