// Why a run ended: one closed set, the names runs.csv, result.json and the Python infos give its
// members, and its two classes (run errors, truncations).
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace isim::sim {

enum class TerminationReason : int {
  kCompleted,          // "completed": the scenario's duration ran out
  kHit,                // "hit": contact with the target
  kTargetPassed,       // "target_passed": moving away from the target, 1 m past the closest approach
  kCollision,          // "collision": contact with an object of the scene
  kGroundCrash,        // "ground_crash": a touchdown faster than ground.crash_speed_mps
  kTargetLost,         // "target_lost": no detection for termination.target_lost_s
  kPolicyError,        // "policy_error": the policy threw, returned a non-finite action or
                       //   exceeded the limits (the policy's own failure: a miss)
  kIntegratorFailure,  // "integrator_failure": the integrator gave up (CVODE's error flag)
  kNonFiniteState,     // "non_finite_state": the plant state became NaN or infinite
  kRunError,           // "run_error": the run's sampled scenario is invalid, its set-up or a
                       //   sensor threw, or the process died during it
};

// The name of `reason` ("completed", "hit", ...).
const std::string& TerminationName(TerminationReason reason);
// Every reason's name, in enum order.
const std::vector<std::string>& TerminationNames();
// The reason of `name`, nullopt for a name that is none.
std::optional<TerminationReason> ParseTerminationReason(std::string_view name);

// The harness failed, not the policy: run_error, integrator_failure and non_finite_state. Such
// runs are not misses; a campaign's success rate is over the other runs.
constexpr bool IsRunError(TerminationReason r) {
  return r == TerminationReason::kRunError || r == TerminationReason::kIntegratorFailure ||
         r == TerminationReason::kNonFiniteState;
}
// The episode was cut short rather than ended by what the agent did: the time limit, or a run
// error (a Gymnasium environment's `truncated`, not `terminated`).
constexpr bool IsTruncation(TerminationReason r) {
  return r == TerminationReason::kCompleted || IsRunError(r);
}

inline std::ostream& operator<<(std::ostream& os, TerminationReason r) { return os << TerminationName(r); }

}  // namespace isim::sim
