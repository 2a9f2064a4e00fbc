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
    NoteTilt(state_);
  }

  // Runs until the command source asks for a pause (CommandSource::PauseBeforeCommand) or the
  // run ends; true while paused. Calling it again goes on from exactly where it paused, so a
  // run paused any number of times does the same arithmetic as one never paused.
  bool Resume() {
    if (ended_) return false;
    for (;;) {
      if (!in_interval_) {
        std::optional<Termination> stop;
        const TickStatus ts = Tick(k_, state_, &stop);
        if (ts == TickStatus::kPause) return true;
        if (ts == TickStatus::kStop) return !End(stop->reason, stop->message, Time(k_), state_);
        if (k_ >= n_ticks_) {
          Finish(TerminationReason::kCompleted, "", Time(k_));
          return false;
        }
        // The input grid: the next rate tick (or the end). Everything between reads the state
        // from the integrator's dense output; nothing there changes the integration.
        BeginInterval(k_, std::min(rate_.next, n_ticks_));
      }
      const IntervalStatus is = ContinueInterval();
      if (is == IntervalStatus::kPaused) return true;
      if (is == IntervalStatus::kEnded) return false;
      in_interval_ = false;
      k_ = k1_;
    }
  }

  const RunResult& result() const { return res_; }
  bool ended() const { return ended_; }

 private:
  enum class TickStatus { kDone, kStop, kPause };
  enum class IntervalStatus { kDone, kEnded, kPaused };

  double Time(std::int64_t k) const { return static_cast<double>(k) / base_; }

  // The work of base tick k at state x, top to bottom. kStop with *stop set: a reason to end
  // the run there. kPause: the observers have run and the command source asked to pause before
  // its command; the next call for the same tick goes on from the command.
  TickStatus Tick(std::int64_t k, const PlantState& x, std::optional<Termination>* stop) {
    const double t = Time(k);
    TickContext ctx{k, t, &x, &ctrl_, landed_};
    if (!tick_paused_) {
      // 1. Observers (sensors, collision, metrics), each at its rate.
      for (std::size_t i = 0; i < observers_.size(); ++i) {
        if (!obs_[i].Due(k)) continue;
        obs_[i].Done();
        if ((*stop = observers_[i]->Tick(ctx))) return TickStatus::kStop;
      }
      if (cmd_.Due(k) && commands_ && commands_->PauseBeforeCommand(ctx)) {
        tick_paused_ = true;
        return TickStatus::kPause;
      }
    }
    tick_paused_ = false;
    // 2. Command source -> offboard setpoint.
    if (cmd_.Due(k)) {
      cmd_.Done();
      if (commands_) {
        const control::OffboardSetpoint sp = commands_->Command(ctx, stop);
        if (*stop) return TickStatus::kStop;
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
    return TickStatus::kDone;
  }

  // Starts the integration from base tick k0 (the state there is state_) to k1 with the rotor
  // commands and the wind held: lists the other loops' ticks that fall inside.
  void BeginInterval(std::int64_t k0, std::int64_t k1) {
    in_interval_ = true;
    k1_ = k1;
    t0_ = Time(k0);
    t1_ = Time(k1);
    if (cfg_.wind_at) input_.wind_W_mps = cfg_.wind_at(t0_);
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
    before_ = state_;
    done_ = 0;
    filled_ = 0;
    next_filled_ = 0;
    advanced_ = false;
  }

  // Integrates the interval begun by BeginInterval, running the ticks of the other loops that
  // fall inside on the dense output, and the observers' interval checks at the end.
  IntervalStatus ContinueInterval() {
    for (;;) {
      if (!advanced_) {
        if (!(integ_->time() < t1_)) break;
        input_.landed = landed_;
        filled_ = 0;
        next_filled_ = 0;
        const DenseRequest dense{inner_t_.data() + done_, static_cast<int>(inner_t_.size() - done_),
                                 inner_x_.data() + done_ * kStateSize, &filled_};
        status_ = integ_->Advance(t1_, input_, landed_ ? kInf : ground_d_, dense);
        if (status_ == AdvanceStatus::kFailure) {
          const bool finite = AllFinite(integ_->state());
          End(finite ? TerminationReason::kIntegratorFailure : TerminationReason::kNonFiniteState, integ_->last_error(), integ_->time(),
              PlantState::Unpack(integ_->state()));
          return IntervalStatus::kEnded;
        }
        advanced_ = true;
      }
      // The inner ticks the interval reached, in order; any of them may end the run. Then the
      // observers' checks of the interval up to that tick come first (a hit before a policy
      // error is a hit).
      for (; next_filled_ < filled_; ++next_filled_, ++done_) {
        const PlantState x = PlantState::Unpack(inner_x_.data() + done_ * kStateSize);
        std::optional<Termination> stop;
        const TickStatus ts = Tick(inner_k_[done_], x, &stop);
        if (ts == TickStatus::kPause) return IntervalStatus::kPaused;
        if (ts == TickStatus::kStop) {
          const double tk = Time(inner_k_[done_]);
          for (auto* o : observers_)
            if (auto first = o->AfterInterval(t0_, before_, tk, x)) {
              End(first->reason, first->message, tk, x);
              return IntervalStatus::kEnded;
            }
          End(stop->reason, stop->message, tk, x);
          return IntervalStatus::kEnded;
        }
      }
      advanced_ = false;
      if (status_ == AdvanceStatus::kGroundContact) {
        PlantState c = PlantState::Unpack(integ_->state());
        const double speed = c.v_W_mps.norm();
        if (speed > cfg_.ground.crash_speed_mps) {
          End(TerminationReason::kGroundCrash, "touched the ground at " + std::to_string(speed) + " m/s", integ_->time(), c);
          return IntervalStatus::kEnded;
        }
        SettleOnGround(ground_d_, &c);
        c.Pack(x_);
        integ_->Reset(integ_->time(), x_);
        landed_ = true;
      }
    }
    if (!AllFinite(integ_->state())) {
      End(TerminationReason::kNonFiniteState, "plant state became non-finite", integ_->time(), PlantState::Unpack(integ_->state()));
      return IntervalStatus::kEnded;
    }
    state_ = PlantState::Unpack(integ_->state());
    NoteTilt(state_);
    // Lift-off: the vehicle rose off the ground by its own thrust. The right-hand side changes
    // form there (the landed clamps go), so the integrator restarts (CVODE drops its history).
    if (landed_ && state_.p_W_m.z() < ground_d_ - 1e-6) {
      landed_ = false;
      state_.Pack(x_);
      integ_->Reset(t1_, x_);
    }
    for (auto* o : observers_)
      if (auto stop = o->AfterInterval(t0_, before_, t1_, state_)) {
        End(stop->reason, stop->message, t1_, state_);
        return IntervalStatus::kEnded;
      }
    return IntervalStatus::kDone;
  }

  // The largest tilt on the input grid, as its cosine (no acos per tick).
  void NoteTilt(const PlantState& x) { min_cos_tilt_ = std::min(min_cos_tilt_, CosTilt(x.q_WB)); }

  bool End(TerminationReason reason, const std::string& msg, double t, const PlantState& x) {
    state_ = x;
    NoteTilt(x);
    Finish(reason, msg, t);
    return true;
  }

  const RunResult& Finish(TerminationReason reason, const std::string& msg, double t) {
    ended_ = true;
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
  // Where the run is: at base tick k_ (on the input grid), or inside the interval to k1_.
  std::int64_t k_ = 0, k1_ = 0;
  bool in_interval_ = false, tick_paused_ = false, ended_ = false;
  // The current interval: its ends, the state at its start, the inner ticks (base ticks, times,
  // dense states), how many of them have run (done_), and those the last Advance reached.
  double t0_ = 0.0, t1_ = 0.0;
  PlantState before_;
  std::vector<std::int64_t> inner_k_;
  std::vector<double> inner_t_, inner_x_;
  std::size_t done_ = 0;
  int filled_ = 0, next_filled_ = 0;
  bool advanced_ = false;
  AdvanceStatus status_ = AdvanceStatus::kOk;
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
  ClosedLoop loop(vehicle, px4, cfg, x0, commands, observers, sink);
  while (loop.Resume()) {
  }
  return loop.result();
}

struct SteppedClosedLoop::Impl {
  ClosedLoop loop;
};

SteppedClosedLoop::SteppedClosedLoop(const VehicleParams& vehicle, const control::Px4Params& px4,
                                     const RunConfig& config, const PlantState& x0, CommandSource* commands,
                                     const std::vector<RunObserver*>& observers, TrajectorySink* sink)
    : impl_(new Impl{ClosedLoop(vehicle, px4, config, x0, commands, observers, sink)}) {}
SteppedClosedLoop::~SteppedClosedLoop() = default;
bool SteppedClosedLoop::Resume() { return impl_->loop.Resume(); }
bool SteppedClosedLoop::ended() const { return impl_->loop.ended(); }
const RunResult& SteppedClosedLoop::result() const { return impl_->loop.result(); }

}  // namespace isim::sim
