#include "isim/sim/runner.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "isim/base/errors.hpp"

namespace isim::sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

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

// A loop that runs every `period` base ticks; `next` is its next tick (a counter, no modulo).
struct Loop {
  std::int64_t period = 1;
  std::int64_t next = 0;
  bool Due(std::int64_t k) const { return k == next; }
  void Done() { next += period; }
};

// The whole run's state, so that one tick of work reads top to bottom (conventions #3).
class ClosedLoop {
 public:
  ClosedLoop(const VehicleParams& vehicle, const control::Px4Params& px4, const RunConfig& cfg,
             const PlantState& x0, CommandSource* commands, const std::vector<RunObserver*>& observers,
             TrajectorySink* sink)
      : cfg_(cfg),
        commands_(commands),
        observers_(observers),
        sink_(sink),
        base_(BaseRateHz(cfg.rates, observers)),
        ctrl_(px4, control::LoopPeriods{1.0 / cfg.rates.velocity_hz, 1.0 / cfg.rates.rate_hz}),
        integ_(MakeIntegrator(cfg.integrator, vehicle, 1.0 / cfg.rates.rate_hz)),
        n_ticks_(static_cast<std::int64_t>(std::llround(cfg.duration_s * base_))),
        ground_d_(cfg.ground.enabled ? -cfg.ground.altitude_m : kInf),
        dt_vel_(1.0 / cfg.rates.velocity_hz),
        dt_rate_(1.0 / cfg.rates.rate_hz) {
    vel_.period = base_ / cfg.rates.velocity_hz;
    att_.period = base_ / cfg.rates.attitude_hz;
    rate_.period = base_ / cfg.rates.rate_hz;
    cmd_.period = base_ / cfg.rates.command_hz;
    log_.period = base_ / cfg.rates.log_hz;
    for (auto* o : observers) obs_.push_back(Loop{base_ / o->rate_hz(), 0});
    x0.Pack(x_);
    integ_->Reset(0.0, x_);
    state_ = x0;
    input_.wind_W_mps = cfg.wind_W_mps;
    input_.u = x0.rotor;
    landed_ = cfg.ground.enabled && x0.p_W_m.z() >= ground_d_;
    if (commands_) commands_->Reset();
  }

  RunResult Run() {
    std::int64_t k = 0;
    NoteTilt(state_);
    for (;;) {
      if (auto stop = Tick(k, state_)) {
        End(stop->reason, stop->message, Time(k), state_);
        return res_;
      }
      if (k >= n_ticks_) return Finish("completed", "", Time(k));
      // The input grid: the next rate tick (or the end). Everything between reads the state
      // from the integrator's dense output; nothing there changes the integration.
      const std::int64_t k1 = std::min(rate_.next, n_ticks_);
      if (Integrate(k, k1)) return res_;
      k = k1;
    }
  }

 private:
  double Time(std::int64_t k) const { return static_cast<double>(k) / base_; }

  // The work of base tick k at state x, top to bottom; a reason to end the run there.
  std::optional<Termination> Tick(std::int64_t k, const PlantState& x) {
    const double t = Time(k);
    TickContext ctx{k, t, &x, &ctrl_, landed_};
    // 1. Observers (sensors, collision, metrics), each at its rate.
    for (std::size_t i = 0; i < observers_.size(); ++i) {
      if (!obs_[i].Due(k)) continue;
      obs_[i].Done();
      if (auto stop = observers_[i]->Tick(ctx)) return stop;
    }
    // 2. Command source -> offboard setpoint.
    if (cmd_.Due(k)) {
      cmd_.Done();
      if (commands_) {
        std::optional<Termination> stop;
        const control::OffboardSetpoint sp = commands_->Command(ctx, &stop);
        if (stop) return stop;
        ctrl_.SetOffboardSetpoint(sp);
      }
    }
    // 3. Controller cascade; the rate loop (and so the rotor commands) runs on the input grid.
    const bool vel = vel_.Due(k), att = att_.Due(k), rate = rate_.Due(k);
    if (vel || att || rate) {
      const control::VehicleEstimate est = Estimate(x, landed_);
      if (vel) {
        vel_.Done();
        ctrl_.UpdateVelocity(est, dt_vel_);
      }
      if (att) {
        att_.Done();
        ctrl_.UpdateAttitude(est);
      }
      if (rate) {
        rate_.Done();
        input_.u = ctrl_.UpdateRate(est, dt_rate_).u;
        ++res_.rate_ticks;
      }
    }
    // 4. Log (also the final state when the run completes).
    const bool log = log_.Due(k);
    if (log) log_.Done();
    if (sink_ && (log || k >= n_ticks_)) {
      TrajectorySample s;
      s.t_s = t;
      s.state = x;
      s.rpy_rad = EulerRPY(x.q_WB);
      s.setpoint = ctrl_.offboard_setpoint();
      s.u = input_.u;
      s.rate_sp_radps = ctrl_.rate_setpoint();
      s.thrust_sp = ctrl_.attitude_setpoint().thrust_norm;
      s.landed = landed_;
      sink_->Append(s);
    }
    return std::nullopt;
  }

  // Integrates from base tick k0 (the state there is state_) to k1 with the rotor commands and
  // the wind held, running the ticks of the other loops that fall inside on the dense output,
  // and the observers' interval checks at the end. True when the run ended.
  bool Integrate(std::int64_t k0, std::int64_t k1) {
    const double t0 = Time(k0), t1 = Time(k1);
    if (cfg_.wind_at) input_.wind_W_mps = cfg_.wind_at(t0);
    // The other loops' ticks strictly inside (k0, k1), in time order (none in most intervals).
    inner_k_.clear();
    auto add = [&](const Loop& l) {
      for (std::int64_t kk = l.next; kk < k1; kk += l.period) inner_k_.push_back(kk);
    };
    add(vel_);
    add(att_);
    add(cmd_);
    add(log_);
    for (const auto& o : obs_) add(o);
    if (inner_k_.size() > 1) {
      std::sort(inner_k_.begin(), inner_k_.end());
      inner_k_.erase(std::unique(inner_k_.begin(), inner_k_.end()), inner_k_.end());
    }
    inner_t_.resize(inner_k_.size());
    inner_x_.resize(inner_k_.size() * kStateSize);
    for (std::size_t i = 0; i < inner_k_.size(); ++i) inner_t_[i] = Time(inner_k_[i]);

    const PlantState before = state_;
    std::size_t done = 0;  // inner ticks run so far
    while (integ_->time() < t1) {
      input_.landed = landed_;
      int filled = 0;
      const DenseRequest dense{inner_t_.data() + done, static_cast<int>(inner_t_.size() - done),
                               inner_x_.data() + done * kStateSize, &filled};
      const AdvanceStatus st = integ_->Advance(t1, input_, landed_ ? kInf : ground_d_, dense);
      if (st == AdvanceStatus::kFailure) {
        const bool finite = AllFinite(integ_->state());
        return End(finite ? "integrator_failure" : "non_finite_state", integ_->last_error(), integ_->time(),
                   PlantState::Unpack(integ_->state()));
      }
      // The inner ticks the interval reached, in order; any of them may end the run. Then the
      // observers' checks of the interval up to that tick come first (a hit before a policy
      // error is a hit).
      for (int i = 0; i < filled; ++i, ++done) {
        const PlantState x = PlantState::Unpack(inner_x_.data() + done * kStateSize);
        if (auto stop = Tick(inner_k_[done], x)) {
          const double tk = Time(inner_k_[done]);
          for (auto* o : observers_)
            if (auto first = o->AfterInterval(t0, before, tk, x)) return End(first->reason, first->message, tk, x);
          return End(stop->reason, stop->message, tk, x);
        }
      }
      if (st == AdvanceStatus::kGroundContact) {
        PlantState c = PlantState::Unpack(integ_->state());
        const double speed = c.v_W_mps.norm();
        if (speed > cfg_.ground.crash_speed_mps)
          return End("ground_crash", "touched the ground at " + std::to_string(speed) + " m/s", integ_->time(), c);
        SettleOnGround(ground_d_, &c);
        c.Pack(x_);
        integ_->Reset(integ_->time(), x_);
        landed_ = true;
      }
    }
    if (!AllFinite(integ_->state()))
      return End("non_finite_state", "plant state became non-finite", integ_->time(),
                 PlantState::Unpack(integ_->state()));
    state_ = PlantState::Unpack(integ_->state());
    NoteTilt(state_);
    // Lift-off: the vehicle rose off the ground by its own thrust. The right-hand side changes
    // form there (the landed clamps go), so the integrator restarts (CVODE drops its history).
    if (landed_ && state_.p_W_m.z() < ground_d_ - 1e-6) {
      landed_ = false;
      state_.Pack(x_);
      integ_->Reset(t1, x_);
    }
    for (auto* o : observers_)
      if (auto stop = o->AfterInterval(t0, before, t1, state_)) return End(stop->reason, stop->message, t1, state_);
    return false;
  }

  // The largest tilt on the input grid, as its cosine (no acos per tick).
  void NoteTilt(const PlantState& x) { min_cos_tilt_ = std::min(min_cos_tilt_, CosTilt(x.q_WB)); }

  bool End(const std::string& reason, const std::string& msg, double t, const PlantState& x) {
    state_ = x;
    NoteTilt(x);
    Finish(reason, msg, t);
    return true;
  }

  const RunResult& Finish(const std::string& reason, const std::string& msg, double t) {
    res_.termination = reason;
    res_.message = msg;
    res_.t_end_s = t;
    res_.final_state = state_;
    res_.rhs_evaluations = integ_->rhs_evaluations();
    res_.integrator_steps = integ_->steps();
    res_.max_tilt_rad = std::acos(std::clamp(min_cos_tilt_, -1.0, 1.0));
    return res_;
  }

  const RunConfig& cfg_;
  CommandSource* commands_;
  const std::vector<RunObserver*>& observers_;
  TrajectorySink* sink_;
  const std::int64_t base_;
  control::Px4Cascade ctrl_;
  std::unique_ptr<Integrator> integ_;
  const std::int64_t n_ticks_;
  const double ground_d_, dt_vel_, dt_rate_;
  Loop vel_, att_, rate_, cmd_, log_;
  std::vector<Loop> obs_;
  double x_[kStateSize];
  PlantState state_;
  PlantInput input_;
  bool landed_ = false;
  double min_cos_tilt_ = 1.0;
  RunResult res_;
  // Inner ticks of the current interval: base ticks, times, dense states.
  std::vector<std::int64_t> inner_k_;
  std::vector<double> inner_t_, inner_x_;
};

}  // namespace

std::int64_t BaseRateHz(const LoopRates& r, const std::vector<int>& observer_rates_hz) {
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
  for (int hz : observer_rates_hz) add(hz, "observer rate_hz");
  return base;
}

std::int64_t BaseRateHz(const LoopRates& r, const std::vector<RunObserver*>& observers) {
  std::vector<int> rates;
  for (auto* o : observers) rates.push_back(o->rate_hz());
  return BaseRateHz(r, rates);
}

PlantState HoverState(const VehicleParams& v, const Eigen::Vector3d& p_W_m, double yaw_rad) {
  PlantState s;
  s.p_W_m = p_W_m;
  s.q_WB = QuatFromRPY(0, 0, yaw_rad);
  s.rotor.fill(v.HoverCommand());
  return s;
}

RunResult RunClosedLoop(const VehicleParams& vehicle, const control::Px4Params& px4, const RunConfig& cfg,
                        const PlantState& x0, CommandSource* commands, const std::vector<RunObserver*>& observers,
                        TrajectorySink* sink) {
  return ClosedLoop(vehicle, px4, cfg, x0, commands, observers, sink).Run();
}

}  // namespace isim::sim
