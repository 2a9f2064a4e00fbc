#include "isim/sim/termination.hpp"

namespace isim::sim {

// The one name table, in enum order.
const std::vector<std::string>& TerminationNames() {
  static const std::vector<std::string> names = {
      "completed",    "hit",          "target_passed",      "collision",        "ground_crash",
      "target_lost",  "policy_error", "integrator_failure", "non_finite_state", "run_error"};
  return names;
}

const std::string& TerminationName(TerminationReason reason) { return TerminationNames().at(static_cast<std::size_t>(reason)); }

std::optional<TerminationReason> ParseTerminationReason(std::string_view name) {
  const auto& names = TerminationNames();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<TerminationReason>(i);
  return std::nullopt;
}

}  // namespace isim::sim
