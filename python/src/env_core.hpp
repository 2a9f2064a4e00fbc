// The C++ side of the RL environments (interceptsim.InterceptEnv and VectorInterceptEnv): one
// environment = one scenario file; each episode is one run of the scenario's campaign, flown by
// the agent through flight::AgentRun, with the observation, action and reward of the scenario's
// `rl:` section (scenarios/rl_config.hpp). Everything here is plain C++ (no Python), so that
// the vector environment steps its environments on worker threads with the GIL released.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "isim/flight/agent_run.hpp"
#include "isim/scenarios/scenario_file.hpp"

namespace isim::python {

// What one step (or reset) tells besides the observation.
struct StepInfo {
  double reward = 0.0;
  bool terminated = false;  // the episode reached a terminal state (hit, passed, lost, crash, ...)
  bool truncated = false;   // cut short: duration reached, or a run error (the harness, not the agent)
  double t_s = 0.0;
  std::optional<sim::TerminationReason> termination;  // the run's termination once it ended
  std::string message;
  double miss_distance_m = 0.0;  // closest approach so far
  bool hit = false;
  int episode_index = 0;         // episode index since the last seeded reset (the info key
                                 // "episode" is Gymnasium's RecordEpisodeStatistics')
  int run_index = 0;             // the campaign run the episode flies (PlanRun index)
  std::uint64_t run_seed = 0;
  int cell = 0;

  // The info dict of a step or reset (reward, terminated and truncated are returned beside it):
  // termination, message and hit only once the episode ended.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("t_s", &t_s);
    a->Visit("episode_index", &episode_index);
    a->Visit("run_index", &run_index);
    a->Visit("run_seed", &run_seed);
    a->Visit("cell", &cell);
    a->Visit("miss_distance_m", &miss_distance_m);
    if (termination) {
      std::string reason = sim::TerminationName(*termination);
      a->VisitChoice("termination", &reason, sim::TerminationNames());
      termination = sim::ParseTerminationReason(reason);
      a->Visit("message", &message);
      a->Visit("hit", &hit);
    }
  }
};

// Episode plan: episode e after reset(seed) flies campaign run e of the scenario's campaign
// with its seed replaced by `seed` (the file's campaign seed when never seeded), exactly the
// run `interceptsim batch` flies as its row e. Past the campaign's last run, the runs repeat
// with a fresh seed per pass (DeriveSeed(seed, pass)), so samples never repeat.
class EnvCore {
 public:
  // action_normalized, when set, replaces the scenario's rl.action.normalized.
  explicit EnvCore(const std::string& scenario_path, std::optional<bool> action_normalized = std::nullopt);
  EnvCore(const scenarios::ScenarioFile& file, std::optional<bool> action_normalized = std::nullopt);

  int observation_size() const { return rl().observation.size(); }
  int action_size() const { return rl().action.size(); }
  std::vector<double> observation_low() const;
  std::vector<double> observation_high() const;
  std::vector<double> action_low() const;
  std::vector<double> action_high() const;
  // The physical half-range of each action component (v_x, v_y: max_lateral_mps; ω_y:
  // max_yaw_rate_degps in rad/s): the physical action space is [-scale, scale]; with
  // rl.action.normalized the action space is [-1, 1] and an action a flies a·scale.
  std::vector<double> action_scale() const;
  bool action_normalized() const { return rl().action.normalized; }

  // Starts an episode: with a seed, the episode stream restarts at episode 0 of that seed;
  // without, the next episode. Writes the first observation.
  StepInfo Reset(std::optional<std::uint64_t> seed, double* obs);
  // One agent tick: acts (the action is clipped to the action space), runs to the next agent
  // tick or the end. Throws std::logic_error when the episode has ended (reset first).
  StepInfo Step(const double* action, double* obs);

  bool episode_over() const { return !run_ || done_; }
  const scenarios::Scenario& base() const { return file_.scenario; }
  const scenarios::Scenario& episode_scenario() const { return episode_scenario_; }
  std::uint64_t episode_seed() const { return run_seed_; }
  flight::AgentRun* run() { return run_.get(); }
  const scenarios::RlConfig& rl() const { return file_.scenario.rl; }
  // The action the scenario's own policy (policy.type) takes at the current agent tick, in the
  // action space's terms (divided by action_scale() when normalised, unclipped); called at every
  // agent tick, it flies the episode as `fly` does (to the bit with the physical action space;
  // to the rounding of the division and the mapping's product when normalised).
  std::vector<double> ScenarioPolicyAction();
  // The scenario policy's action at the current agent tick, or zeros when the episode is not
  // running (over, or its run could not start); writes action_size() values.
  void ScenarioPolicyActionOrZeros(double* out);
  // The action the scenario's built-in mapping makes of an agent action (clipped to the action
  // space, then scaled when normalised), as flown.
  policy::Action MapAction(const double* action) const;

 private:
  double c_z_high() const;
  void Observe(double* obs) const;
  void FillEnd(StepInfo* info) const;

  scenarios::ScenarioFile file_;
  std::uint64_t seed_;
  int episode_ = -1;
  scenarios::Scenario episode_scenario_;
  std::uint64_t run_seed_ = 0;
  int run_index_ = 0, cell_ = 0;
  std::unique_ptr<flight::AgentRun> run_;
  std::unique_ptr<policy::Policy> scenario_policy_;  // made on first use in an episode
  bool done_ = false;
};

}  // namespace isim::python
