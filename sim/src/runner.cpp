#include "isim/sim/runner.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "isim/base/errors.hpp"

namespace isim::sim {

namespace {

bool Divides(std::int64_t tick, std::int64_t period) { return tick % period == 0; }

bool AllFinite(const double* x) {
  for (int i = 0; i < kStateSize; ++i)
    if (!std::isfinite(x[i])) return false;
  return true;
}

control::VehicleEstimate Estimate(const PlantState& s, bool landed) {
  control::VehicleEstimate e;
  e.v_W_mps = s.v_W_mps;
  e.q_WB = s.q_WB.normalized();
  e.w_B_radps = s.w_B_radps;
  e.landed = landed;
  return e;
}

// Puts a slow touchdown to rest on the ground: no sink, no motion, level with the same yaw.
void SettleOnGround(double ground_d, PlantState* s) {
  s->p_W_m.z() = ground_d;
  s->v_W_mps.setZero();
  s->w_B_radps.setZero();
  const double yaw = EulerRPY(s->q_WB).z();
  s->q_WB = QuatFromRPY(0, 0, yaw);
}

}  // namespace

std::int64_t BaseRateHz(const LoopRates& r, const std::vector<RunObserver*>& observers) {
  std::int64_t base = 1;
  auto add = [&base](std::int64_t hz, const char* what) {
    if (hz <= 0) throw InputError(std::string("rates.") + what + ": must be a positive integer");
    base = std::lcm(base, hz);
    if (base > 1000000)
      throw InputError("rates: the least common multiple of the loop rates exceeds 1 MHz; "
                       "choose rates with a smaller common multiple");
  };
  add(r.velocity_hz, "velocity_hz");
  add(r.attitude_hz, "attitude_hz");
  add(r.rate_hz, "rate_hz");
  add(r.command_hz, "command_hz");
  add(r.log_hz, "log_hz");
  for (auto* o : observers) add(o->rate_hz(), "observer rate_hz");
  return base;
}

PlantState HoverState(const VehicleParams& v, const Eigen::Vector3d& p_W_m, double yaw_rad) {
  PlantState s;
  s.p_W_m = p_W_m;
  s.q_WB = QuatFromRPY(0, 0, yaw_rad);
  s.rotor.fill(v.HoverCommand());
  return s;
}

RunResult RunClosedLoop(const VehicleParams& vehicle, const control::Px4Params& px4,
                        const RunConfig& cfg, const PlantState& x0, CommandSource* commands,
                        const std::vector<RunObserver*>& observers, TrajectorySink* sink) {
  const std::int64_t base = BaseRateHz(cfg.rates, observers);
  const std::int64_t p_vel = base / cfg.rates.velocity_hz, p_att = base / cfg.rates.attitude_hz,
                     p_rate = base / cfg.rates.rate_hz, p_cmd = base / cfg.rates.command_hz,
                     p_log = base / cfg.rates.log_hz;
  std::vector<std::int64_t> p_obs;
  for (auto* o : observers) p_obs.push_back(base / o->rate_hz());
  const std::int64_t n_ticks = static_cast<std::int64_t>(std::llround(cfg.duration_s * base));
  const double dt_vel = 1.0 / cfg.rates.velocity_hz, dt_rate = 1.0 / cfg.rates.rate_hz;
  const double ground_d = cfg.ground.enabled ? -cfg.ground.altitude_m
                                             : std::numeric_limits<double>::infinity();

  control::Px4Cascade ctrl(px4);
  auto integ = MakeIntegrator(cfg.integrator, vehicle);
  double x[kStateSize];
  x0.Pack(x);
  integ->Reset(0.0, x);
  if (commands) commands->Reset();

  PlantInput input;
  input.wind_W_mps = cfg.wind_W_mps;
  input.u = x0.rotor;
  bool landed = cfg.ground.enabled && x0.p_W_m.z() >= ground_d;
  RunResult res;
  PlantState state = x0;

  auto finish = [&](const std::string& reason, const std::string& msg, double t) {
    res.termination = reason;
    res.message = msg;
    res.t_end_s = t;
    res.final_state = state;
    res.rhs_evaluations = integ->rhs_evaluations();
    res.integrator_steps = integ->steps();
    return res;
  };

  for (std::int64_t k = 0;; ++k) {
    const double t = static_cast<double>(k) / base;
    state = PlantState::Unpack(integ->state());
    res.max_tilt_rad = std::max(res.max_tilt_rad, TiltAngle(state.q_WB));
    // Lift-off: the vehicle rose off the ground by its own thrust.
    if (landed && state.p_W_m.z() < ground_d - 1e-6) landed = false;
    TickContext ctx{k, t, &state, &ctrl, landed};

    // 1. Observers (sensors, collision, metrics), each at its rate.
    for (std::size_t i = 0; i < observers.size(); ++i) {
      if (!Divides(k, p_obs[i])) continue;
      if (auto stop = observers[i]->Tick(ctx)) return finish(stop->reason, stop->message, t);
    }

    // 2. Command source -> offboard setpoint.
    if (commands && Divides(k, p_cmd)) {
      std::optional<Termination> stop;
      const control::OffboardSetpoint sp = commands->Command(ctx, &stop);
      if (stop) return finish(stop->reason, stop->message, t);
      ctrl.SetOffboardSetpoint(sp);
    }
    // 3. Controller cascade.
    const control::VehicleEstimate est = Estimate(state, landed);
    if (Divides(k, p_vel)) ctrl.UpdateVelocity(est, dt_vel);
    if (Divides(k, p_att)) ctrl.UpdateAttitude(est);
    if (Divides(k, p_rate)) {
      input.u = ctrl.UpdateRate(est, dt_rate).u;
      ++res.rate_ticks;
    }
    // 4. Log (also the final state when the run completes).
    if (sink && (Divides(k, p_log) || k >= n_ticks)) {
      TrajectorySample s;
      s.t_s = t;
      s.state = state;
      s.rpy_rad = EulerRPY(state.q_WB);
      s.setpoint = ctrl.offboard_setpoint();
      s.u = input.u;
      s.rate_sp_radps = ctrl.rate_setpoint();
      s.thrust_sp = ctrl.attitude_setpoint().thrust_norm;
      s.landed = landed;
      sink->Append(s);
    }
    if (k >= n_ticks) return finish("completed", "", t);

    // 5. Integrate to the next tick of any loop, rotor commands held.
    std::int64_t next = n_ticks;
    auto consider = [&](std::int64_t period) { next = std::min(next, (k / period + 1) * period); };
    consider(p_vel);
    consider(p_att);
    consider(p_rate);
    consider(p_cmd);
    consider(p_log);
    for (auto p : p_obs) consider(p);
    const double t_next = static_cast<double>(next) / base;
    const PlantState before = state;
    if (cfg.wind_at) input.wind_W_mps = cfg.wind_at(t);
    while (integ->time() < t_next) {
      input.landed = landed;
      const AdvanceStatus st = integ->Advance(t_next, input, landed ? std::numeric_limits<double>::infinity() : ground_d);
      if (st == AdvanceStatus::kFailure) {
        state = PlantState::Unpack(integ->state());
        const bool finite = AllFinite(integ->state());
        return finish(finite ? "integrator_failure" : "non_finite_state", integ->last_error(),
                      integ->time());
      }
      if (st == AdvanceStatus::kGroundContact) {
        state = PlantState::Unpack(integ->state());
        const double speed = state.v_W_mps.norm();
        if (speed > cfg.ground.crash_speed_mps)
          return finish("ground_crash",
                        "touched the ground at " + std::to_string(speed) + " m/s", integ->time());
        SettleOnGround(ground_d, &state);
        double xs[kStateSize];
        state.Pack(xs);
        integ->Reset(integ->time(), xs);
        landed = true;
      }
    }
    if (!AllFinite(integ->state())) {
      state = PlantState::Unpack(integ->state());
      return finish("non_finite_state", "plant state became non-finite", integ->time());
    }
    const PlantState after = PlantState::Unpack(integ->state());
    for (auto* o : observers)
      if (auto stop = o->AfterInterval(t, before, t_next, after)) {
        state = after;
        return finish(stop->reason, stop->message, t_next);
      }
    k = next - 1;  // loop increment lands on `next`
  }
}

}  // namespace isim::sim
