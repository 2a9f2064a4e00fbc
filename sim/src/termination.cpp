#include "isim/sim/termination.hpp"

#include <array>

namespace isim::sim {
namespace {

// The one name table, in enum order.
const std::array<std::string, 10>& Names() {
  static const std::array<std::string, 10> names = {
      "completed",    "hit",          "target_passed",      "collision",        "ground_crash",
      "target_lost",  "policy_error", "integrator_failure", "non_finite_state", "run_error"};
  return names;
}

}  // namespace

const std::string& TerminationName(TerminationReason reason) { return Names().at(static_cast<std::size_t>(reason)); }

std::optional<TerminationReason> ParseTerminationReason(std::string_view name) {
  const auto& names = Names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<TerminationReason>(i);
  return std::nullopt;
}

}  // namespace isim::sim
