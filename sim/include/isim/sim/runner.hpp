// The deterministic multi-rate closed loop (conventions #3): at every tick of an integer base
// rate (the least common multiple of all loop rates) it runs, top to bottom,
//   observers (sense, collision, metrics) -> command source (script or policy)
//   -> velocity loop -> attitude loop -> rate loop + allocation -> log,
// then integrates the plant to the next tick with the rotor commands held. Results depend only
// on the inputs, never on wall time.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "isim/sim/termination.hpp"
#include "isim/control/px4_cascade.hpp"
#include "isim/sim/integrator.hpp"
#include "isim/sim/plant.hpp"
#include "isim/base/serialize.hpp"

namespace isim::sim {

// Loop rates in whole hertz, so every tick is an integer count of the base rate.
struct LoopRates {
  int velocity_hz = 100;
  int attitude_hz = 200;
  int rate_hz = 800;     // rate control + allocation; rotor commands change only here
  int command_hz = 30;   // command source (scripted setpoints, the onboard policy)
  int log_hz = 100;      // trajectory samples

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("velocity_hz", &velocity_hz, Bounds::Closed(1, 10000));
    a->Visit("attitude_hz", &attitude_hz, Bounds::Closed(1, 10000));
    a->Visit("rate_hz", &rate_hz, Bounds::Closed(1, 10000));
    a->Visit("command_hz", &command_hz, Bounds::Closed(1, 10000));
    a->Visit("log_hz", &log_hz, Bounds::Closed(1, 10000));
  }
};

struct GroundConfig {
  bool enabled = true;
  double altitude_m = 0.0;        // ground height; NED down coordinate of the ground = -altitude
  double crash_speed_mps = 2.0;   // touching the ground faster than this is a crash

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("enabled", &enabled);
    a->Visit("altitude_m", &altitude_m, Bounds::Position());
    a->Visit("crash_speed_mps", &crash_speed_mps, Bounds::Positive());
  }
};

struct RunConfig {
  double duration_s = 20.0;
  LoopRates rates;
  IntegratorConfig integrator;
  Eigen::Vector3d wind_W_mps = Eigen::Vector3d::Zero();  // constant wind, NED
  // Time-varying wind (gusts), sampled at every rate tick and held until the next; when set it
  // replaces wind_W_mps.
  std::function<Eigen::Vector3d(double)> wind_at;
  GroundConfig ground;
};

// What every participant sees at its tick.
struct TickContext {
  std::int64_t tick = 0;  // base-rate tick count
  double t_s = 0.0;
  const PlantState* truth = nullptr;
  const control::Px4Cascade* controller = nullptr;
  bool landed = false;
};

// A reason to end the run early, raised by an observer or the command source.
struct Termination {
  TerminationReason reason = TerminationReason::kCompleted;
  std::string message;  // human-readable detail
};

// Produces the offboard setpoint (NED velocity + yaw rate) at LoopRates::command_hz.
class CommandSource {
 public:
  virtual ~CommandSource() = default;
  virtual void Reset() {}
  // May set *stop to end the run (e.g. a policy error).
  virtual control::OffboardSetpoint Command(const TickContext& ctx, std::optional<Termination>* stop) = 0;
  // At a command tick, after the observers and before Command(): true pauses the loop there
  // (SteppedClosedLoop::Resume returns), so that an outside agent can decide the command.
  // RunClosedLoop never pauses: it resumes at once. Default: no pause.
  virtual bool PauseBeforeCommand(const TickContext& /*ctx*/) { return false; }
};

// Runs at its own rate before the command source: sensors, collision checks, metrics.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual int rate_hz() const = 0;
  virtual std::optional<Termination> Tick(const TickContext& ctx) = 0;
  // Called once after every integration interval with the states at its ends (for continuous
  // checks such as closest approach between ticks). Default: nothing.
  virtual std::optional<Termination> AfterInterval(double /*t0_s*/, const PlantState& /*x0*/,
                                                   double /*t1_s*/, const PlantState& /*x1*/) {
    return std::nullopt;
  }
};

// One logged row.
struct TrajectorySample {
  double t_s = 0.0;
  PlantState state;
  Eigen::Vector3d rpy_rad = Eigen::Vector3d::Zero();
  control::OffboardSetpoint setpoint;                     // after the controller's sanitising
  std::array<double, 4> u{};                              // rotor commands being applied
  Eigen::Vector3d rate_sp_radps = Eigen::Vector3d::Zero();
  double thrust_sp = 0.0;                                 // normalised collective thrust
  bool landed = false;
};

class TrajectorySink {
 public:
  virtual ~TrajectorySink() = default;
  virtual void Append(const TrajectorySample& sample) = 0;
};

struct RunResult {
  TerminationReason termination = TerminationReason::kCompleted;
  std::string message;
  double t_end_s = 0.0;
  PlantState final_state;
  std::int64_t rate_ticks = 0;      // rate-loop (allocation) updates
  long long rhs_evaluations = 0;
  long long integrator_steps = 0;
  double max_tilt_rad = 0.0;

  // As result.json holds it: the termination by name, the tilt in degrees, the final position
  // and velocity (the rest of the final state is not written).
  template <class Archive>
  void Serialize(Archive* a) {
    std::string reason = TerminationName(termination);
    a->VisitChoice("termination", &reason, TerminationNames());
    termination = *ParseTerminationReason(reason);
    a->Visit("message", &message);
    a->Visit("t_end_s", &t_end_s);
    double max_tilt_deg = max_tilt_rad * 180.0 / M_PI;
    a->Visit("max_tilt_deg", &max_tilt_deg);
    max_tilt_rad = max_tilt_deg * M_PI / 180.0;
    a->Visit("final_position_ned_m", &final_state.p_W_m);
    a->Visit("final_velocity_ned_mps", &final_state.v_W_mps);
    a->Visit("rate_ticks", &rate_ticks);
    a->Visit("integrator_steps", &integrator_steps);
    a->Visit("rhs_evaluations", &rhs_evaluations);
  }
};

// Least common multiple of all loop rates and observer rates (throws InputError if > 1 MHz).
std::int64_t BaseRateHz(const LoopRates& rates, const std::vector<RunObserver*>& observers);
// The same for observers running at `observer_rates_hz` (e.g. a camera's frame rate).
std::int64_t BaseRateHz(const LoopRates& rates, const std::vector<int>& observer_rates_hz);

// Flies one closed-loop run from `x0`. `observers` and `sink` may be empty / null.
RunResult RunClosedLoop(const VehicleParams& vehicle, const control::Px4Params& px4,
                        const RunConfig& config, const PlantState& x0, CommandSource* commands,
                        const std::vector<RunObserver*>& observers, TrajectorySink* sink);

// The same closed loop, driven from outside: Resume() runs it until the command source asks
// for a pause (CommandSource::PauseBeforeCommand) or the run ends. A run paused and resumed any
// number of times gives the result RunClosedLoop gives. `config`, `observers` and everything
// they point to must outlive the loop.
class SteppedClosedLoop {
 public:
  SteppedClosedLoop(const VehicleParams& vehicle, const control::Px4Params& px4, const RunConfig& config,
                    const PlantState& x0, CommandSource* commands, const std::vector<RunObserver*>& observers,
                    TrajectorySink* sink);
  ~SteppedClosedLoop();
  SteppedClosedLoop(const SteppedClosedLoop&) = delete;
  SteppedClosedLoop& operator=(const SteppedClosedLoop&) = delete;
  // True: paused before a command (call again to go on); false: the run has ended.
  bool Resume();
  bool ended() const;
  const RunResult& result() const;  // complete once ended()

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A hover state at `p_W_m` with heading `yaw_rad`: rotors at the hover command, at rest.
PlantState HoverState(const VehicleParams& vehicle, const Eigen::Vector3d& p_W_m, double yaw_rad);

}  // namespace isim::sim
