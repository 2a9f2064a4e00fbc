"""Proximal Policy Optimisation (PPO, clipped surrogate) over interceptsim.VectorInterceptEnv.

One update = a rollout of `rollout_steps` steps in each of `num_envs` environments, then
`update_epochs` passes over the batch in `minibatches` shuffled minibatches:

    loss = -mean(min(r A, clip(r, 1-eps, 1+eps) A))        clipped surrogate, r = pi/pi_old
           + value_coef * 0.5 * mean((V(s) - R)^2)          value loss against the GAE returns
           - entropy_coef * mean(entropy)                   entropy bonus

with A the GAE(lambda) advantages (normalised per minibatch when normalize_advantages), Adam
(separate learning rates for actor and critic) and the gradient's global norm clipped to
max_grad_norm. Everything is float64, as the environment's observations are.

The actor is isim_rl.actor.PaperActor (the paper's architecture, Gaussian with a learned
log-std); actions are sampled unclipped (their log-probabilities are those of the samples) and
clipped to the physical limits for the environment. The actor, its std and the log-probabilities
are in m/s (the exported policy.json flies as the paper's network does); the environments' action
space is normalised by default (action_space "normalized": rl.action.normalized true, the clipped
action divided by env.action_scale, which the environment multiplies back). That is an affine
change of variables: PPO's ratios, advantages and gradients are the same as with the physical
space, and so is the learning, to the rounding of a / scale * scale. The critic is a fresh tanh MLP (critic_hidden)
on observations normalised with fixed, known scales (`observation_scales`): p̄ / 0.5 (|p̄_x| <= 1
and |p̄_y| <= 0.56 on the 1280x720, f = 640 px camera), (v_z - 7.5) / 7.5 (v_z in [0, 15] m/s
on the paper's ramp), (c_z - 25) / 25 (the policy's c_z range [0.5, 50] m), and for the optional
observations box size / 100 px, detection age / 1 s, body rates / 1 rad/s; the result is clipped
to [-10, 10].

Episode ends follow the vector environment's same-step auto-reset: the step that ends an episode
returns the next episode's first observation, and infos["final_obs"][i] the last one. A
terminated episode (hit, passed, lost, crash) is not bootstrapped; a truncated one (duration
reached, run error) is bootstrapped by adding gamma * V(final observation) to its last reward;
either way the GAE recursion stops at the end (`gae`).

Keeping the initial policy (docs/rl.md, measured in docs/rl_experiment): by default the guard
(guard_every, guard_episodes, guard_tolerance: _Guard) rolls back any update after which the
mean policy's success on the guard's own campaign falls more than guard_tolerance below the best
accepted; off by default, the options the experiment ablates: a critic warm-up
(critic_warmup_updates), a KL penalty to the initial policy annealed to zero (kl_init_coef,
kl_init_anneal_steps), the initial std (init_std), early stopping at a target KL (target_kl) and
a learning-rate warm-up (lr_warmup_steps).

Seeding: torch.manual_seed(seed) (sampling, minibatch shuffles, the critic's init) and the
environments' reset seed seed * SEED_STRIDE (environment i gets seed * SEED_STRIDE + i), so that
training seeds never share an episode stream and stay clear of evaluate.EVAL_SEED. A run is a
function of (scenario, actor, config) and reproducible to the bit on one machine.
"""
import collections
import copy
import dataclasses
import math
import sys
import time
from typing import Optional, Tuple

import numpy as np
import torch
from torch import nn

import interceptsim

from . import lyapunov_constraint, native

SEED_STRIDE = 10_000  # environment reset seed = seed * SEED_STRIDE (+ environment index)


@dataclasses.dataclass
class PPOConfig:
    """PPO settings. Defaults are the usual continuous-control ones (CleanRL / SB3), with a
    small actor learning rate and initial std so that a good initial controller is refined
    rather than thrown away in the first updates."""
    total_steps: int = 200_000        # environment steps (all environments together), rounded up
                                      # to whole updates (steps_taken)
    num_envs: int = 8                 # environments stepped together
    rollout_steps: int = 128          # steps per environment per update (batch = num_envs x this)
    gamma: float = 0.99               # discount per policy tick (30 Hz)
    gae_lambda: float = 0.95          # GAE(lambda)
    clip_coef: float = 0.2            # PPO's epsilon
    update_epochs: int = 10           # passes over each batch
    minibatches: int = 4              # minibatches per pass
    actor_lr: float = 1e-4            # Adam learning rate of the actor (networks and log_std)
    critic_lr: float = 1e-3           # Adam learning rate of the critic
    value_coef: float = 0.5           # weight of the value loss
    entropy_coef: float = 0.0         # weight of the entropy bonus
    max_grad_norm: float = 0.5        # global gradient-norm clip
    normalize_advantages: bool = True  # per minibatch: (A - mean) / (std + 1e-8)
    init_std: float = 0.5             # initial action std (m/s), the same for v_x and v_y
    critic_hidden: Tuple[int, ...] = (64, 64)  # critic's tanh hidden layers
    critic_warmup_updates: int = 0    # first updates train only the critic (actor kept)
    seed: int = 1                     # torch seed; environment reset seed = seed * SEED_STRIDE
    env_threads: Optional[int] = None  # C++ worker threads (None: min(num_envs, CPUs))
    progress: bool = True             # one updating status line on stderr
    backend: str = "auto"             # the networks' arithmetic: "native" (isim_rl._native, C++),
                                      # "torch", or "auto" (native where built); the same
                                      # algorithm and random numbers either way
    torch_threads: int = 1            # PyTorch's intra-op threads while training (the
                                      # environments' worker threads use the cores)
    update_threads: Optional[int] = None  # native backend: threads of the update (1 or 2, the
                                      # same numbers either way; None: 2 with 2 CPUs or more)
    kl_init_coef: float = 0.0         # weight of the penalty KL(pi || pi_init) (the initial policy,
                                      # closed form for the Gaussians) in the actor's loss
    kl_init_anneal_steps: int = 0     # the weight falls linearly to 0 over these environment steps
                                      # (0: it stays)
    target_kl: float = 0.0            # > 0: stop an update's epochs after the first whose mean
                                      # approx_kl exceeds this (0: all epochs)
    lr_warmup_steps: int = 0          # the actor's learning rate rises linearly from 0 to
                                      # actor_lr over the first these environment steps of actor
                                      # updates (0: none)
    guard_every: int = 1              # > 0: every this many actor updates, the guard: the mean
                                      # policy flies guard_episodes episodes of its own campaign
                                      # (evaluate.GUARD_SEED, not the held-out one); an update
                                      # whose success falls more than guard_tolerance below the
                                      # best accepted is rolled back (0: off)
    guard_episodes: int = 100         # episodes of each guard check
    guard_tolerance: float = 0.02     # how far below the best accepted success a check may be
    action_space: str = "normalized"  # the environments' action space: "normalized" ([-1, 1],
                                      # rl.action.normalized true) or "physical" (m/s); the
                                      # same learning either way (see the module's doc)
    # The Lyapunov constraint (isim_rl.lyapunov_constraint): the method's dataset condition
    # D + eta W <= 0 over each axis problem's RoI, kept by a Lagrange multiplier per axis.
    lyapunov_constraint: bool = False  # on: penalty steps after every update's PPO epochs
    constraint_problem: Optional[str] = None  # policy file whose problem section defines D, W,
                                      # eta and the RoI (None: the shipped paper_ibvs.json)
    constraint_budget: float = 0.25   # budget = this x the initial policy's mean shortfall (the
                                      # experiment's constrained arm; 1: no worse than the start)
    constraint_states: int = 16384    # fixed uniform RoI states per axis (the measure g)
    constraint_batch: int = 4096      # of those, per penalty step
    constraint_counterexamples: int = 512  # per axis, from each refresh
    constraint_refresh_every: int = 5  # updates between counterexample refreshes
    constraint_ascent_steps: int = 10  # projected sign-gradient steps of each refresh
    constraint_dual_lr: float = 1.0   # lambda += this * (g / budget - 1), then max(0, .)
    constraint_lambda_init: float = 1.0  # the multipliers' start
    constraint_epsilon: float = 1.0 / 640  # excluded set |pbar| < this (certify's default)

    def steps_taken(self):
        """total_steps rounded up to a whole number of updates (rollouts of num_envs x
        rollout_steps steps): the environment steps train() takes."""
        batch = self.num_envs * self.rollout_steps
        return math.ceil(self.total_steps / batch) * batch

    def validate(self):
        positive = ("total_steps", "num_envs", "rollout_steps", "update_epochs", "minibatches")
        for name in positive:
            if getattr(self, name) < 1:
                raise ValueError(f"{name} must be >= 1, got {getattr(self, name)}")
        if not (0 <= self.gamma <= 1 and 0 <= self.gae_lambda <= 1):
            raise ValueError("gamma and gae_lambda must be in [0, 1]")
        for name in ("clip_coef", "actor_lr", "critic_lr", "max_grad_norm", "init_std"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0, got {getattr(self, name)}")
        if self.value_coef < 0 or self.entropy_coef < 0 or self.critic_warmup_updates < 0:
            raise ValueError("value_coef, entropy_coef and critic_warmup_updates must be >= 0")
        if self.minibatches > self.num_envs * self.rollout_steps:
            raise ValueError("minibatches exceeds the batch size num_envs * rollout_steps")
        if self.seed < 0:
            raise ValueError("seed must be >= 0")
        if self.backend not in ("auto", "native", "torch"):
            raise ValueError(f"backend must be auto, native or torch, got {self.backend!r}")
        if self.backend == "native" and not native.AVAILABLE:
            raise ValueError("backend native: isim_rl._native was not built (use backend torch or auto)")
        if self.torch_threads < 1:
            raise ValueError(f"torch_threads must be >= 1, got {self.torch_threads}")
        if self.update_threads is not None and self.update_threads not in (1, 2):
            raise ValueError(f"update_threads must be 1, 2 or None, got {self.update_threads}")
        if self.kl_init_coef < 0 or self.kl_init_anneal_steps < 0 or self.lr_warmup_steps < 0:
            raise ValueError("kl_init_coef, kl_init_anneal_steps and lr_warmup_steps must be >= 0")
        if self.guard_every < 0 or self.guard_episodes < 1 or not 0 <= self.guard_tolerance <= 1:
            raise ValueError("guard_every must be >= 0, guard_episodes >= 1 and guard_tolerance in [0, 1]")
        if not self.target_kl >= 0:
            raise ValueError(f"target_kl must be >= 0 (0: off), got {self.target_kl}")
        if self.action_space not in ("normalized", "physical"):
            raise ValueError(f"action_space must be normalized or physical, got {self.action_space!r}")
        if self.lyapunov_constraint:
            lyapunov_constraint.validate(self)

    def uses_native(self):
        return self.backend == "native" or (self.backend == "auto" and native.AVAILABLE)


def observation_scales(obs_dim, rl_observation=None):
    """(offset, scale) for the critic's inputs: the 4 paper inputs, then the optional entries
    in the environment's order (rl_observation: the scenario's rl.observation flags; without
    them, any extra entries get offset 0, scale 1)."""
    offset, scale = [0.0, 0.0, 7.5, 25.0], [0.5, 0.5, 7.5, 25.0]
    if rl_observation is not None:
        if rl_observation.get("box_size"):
            offset += [0.0, 0.0]
            scale += [100.0, 100.0]
        if rl_observation.get("detection_age"):
            offset.append(0.0)
            scale.append(1.0)
        if rl_observation.get("body_rates"):
            offset += [0.0] * 3
            scale += [1.0] * 3
    offset += [0.0] * (obs_dim - len(offset))
    scale += [1.0] * (obs_dim - len(scale))
    if len(offset) != obs_dim:
        raise ValueError(f"observation has {obs_dim} entries, the rl: section implies {len(offset)}")
    return offset, scale


class Critic(nn.Module):
    """V(s): fixed observation normalisation, tanh MLP, linear output (float64)."""

    def __init__(self, obs_dim, hidden=(64, 64), obs_offset=None, obs_scale=None):
        super().__init__()
        off, sc = observation_scales(obs_dim) if obs_offset is None else (obs_offset, obs_scale)
        self.register_buffer("obs_offset", torch.tensor(off, dtype=torch.float64))
        self.register_buffer("obs_scale", torch.tensor(sc, dtype=torch.float64))
        sizes = [obs_dim, *hidden, 1]
        layers = []
        for i in range(len(sizes) - 1):
            layers.append(nn.Linear(sizes[i], sizes[i + 1], dtype=torch.float64))
            if i + 2 < len(sizes):
                layers.append(nn.Tanh())
        self.body = nn.Sequential(*layers)

    def forward(self, obs):
        z = ((torch.as_tensor(obs, dtype=torch.float64) - self.obs_offset) / self.obs_scale).clamp(-10, 10)
        return self.body(z).squeeze(-1)


def gae(rewards, values, dones, last_values, gamma, lam):
    """GAE(lambda) over a rollout (arrays of shape (T, N)): dones[t] is true when the episode
    ended at step t (rewards[t] then already holds any truncation bootstrap), so nothing flows
    back across it; last_values (N,) is V of the observation after the last step. Returns
    (advantages, returns = advantages + values)."""
    rewards, values = np.asarray(rewards, dtype=np.float64), np.asarray(values, dtype=np.float64)
    notdone = 1.0 - np.asarray(dones, dtype=np.float64)
    adv = np.zeros_like(rewards)
    running = np.zeros_like(rewards[0])
    next_values = np.asarray(last_values, dtype=np.float64)
    for t in reversed(range(rewards.shape[0])):
        delta = rewards[t] + gamma * next_values * notdone[t] - values[t]
        running = delta + gamma * lam * notdone[t] * running
        adv[t] = running
        next_values = values[t]
    return adv, adv + values


def kl_init_weight(cfg, steps):
    """The weight of the KL penalty to the initial policy for an update that starts after `steps`
    environment steps: kl_init_coef, falling linearly to 0 at kl_init_anneal_steps (when > 0)."""
    if cfg.kl_init_anneal_steps <= 0:
        return cfg.kl_init_coef
    return cfg.kl_init_coef * max(0.0, 1.0 - steps / cfg.kl_init_anneal_steps)


def actor_lr_at(cfg, actor_steps):
    """The actor's learning rate for an update after which the actor has trained on `actor_steps`
    environment steps (its own updates only): linear warm-up to actor_lr over lr_warmup_steps."""
    if cfg.lr_warmup_steps <= 0:
        return cfg.actor_lr
    return cfg.actor_lr * min(1.0, actor_steps / cfg.lr_warmup_steps)


def gaussian_kl(mean, log_std, mean0, log_std0):
    """KL(N(mean, exp(log_std)) || N(mean0, exp(log_std0))) summed over the last axis (torch)."""
    var, var0 = torch.exp(2 * log_std), torch.exp(2 * log_std0)
    return (log_std0 - log_std + (var + (mean - mean0) ** 2) / (2 * var0) - 0.5).sum(-1)


def env_action(env):
    """The function from the actor's actions (m/s, unclipped) to `env`'s action space: clipped to
    the physical limits, then divided by env.action_scale when the space is normalised."""
    scale = np.asarray(env.action_scale, dtype=np.float64)
    low = -scale  # np.minimum/np.maximum: np.clip's wrappers cost ~25 µs a call
    if env.action_normalized:
        return lambda a: np.minimum(np.maximum(a, low), scale) / scale
    return lambda a: np.minimum(np.maximum(a, low), scale)


def bootstrap_truncated(reward, terminated, truncated, infos, values, gamma):
    """The rewards of one vector step with gamma * V(final observation) added for every
    environment whose episode was truncated (and not terminated) at this step; a copy. values:
    observations (rows, numpy) -> V (rows)."""
    reward = np.array(reward, dtype=np.float64)
    if "_final_obs" not in infos:
        return reward
    boot = np.nonzero(infos["_final_obs"] & np.asarray(truncated) & ~np.asarray(terminated))[0]
    if len(boot):
        final = np.stack([infos["final_obs"][i] for i in boot]).astype(np.float64)
        reward[boot] += gamma * np.asarray(values(final))
    return reward


def scenario_settings(scenario):
    """(paper_nn clamp ranges (v_z, c_z) or None, rl.observation flags) from the scenario's
    resolved YAML, so that the actor clamps as the scenario's paper_nn policy does."""
    import yaml  # Debian's python3-yaml
    doc = yaml.safe_load(interceptsim.load_scenario(scenario)["resolved_yaml"])
    pol = doc.get("policy", {})
    clamps = None
    if pol.get("type") == "paper_nn":
        p = pol.get("params", {})
        clamps = ((float(p["v_z_min_mps"]), float(p["v_z_max_mps"])), (float(p["c_z_min_m"]), float(p["c_z_max_m"])))
    return clamps, doc.get("rl", {}).get("observation", {})


class _Progress:
    def __init__(self, enabled, total):
        self.enabled, self.total, self.shown = enabled, total, False

    def show(self, steps, ret, success, rate):
        if not self.enabled:
            return
        r = "-" if ret is None else f"{ret:8.3f}"
        s = "-" if success is None else f"{success:5.3f}"
        sys.stderr.write(f"\r[ppo] steps {steps:>10,}/{self.total:,}  return {r}  success {s}  {rate:8,.0f} steps/s ")
        sys.stderr.flush()
        self.shown = True

    def close(self):
        if self.shown:
            sys.stderr.write("\n")
            sys.stderr.flush()


class _Rollout:
    """The rollout buffers of one update, allocated once (T steps x N environments)."""

    def __init__(self, T, N, obs_dim):
        self.obs = np.zeros((T, N, obs_dim))
        self.act = np.zeros((T, N, 2))
        self.logp = np.zeros((T, N))
        self.val = np.zeros((T, N))
        self.rew = np.zeros((T, N))
        self.done = np.zeros((T, N), dtype=bool)


class _Guard:
    """The guard (PPOConfig.guard_every): the mean policy's success on its own campaign
    (evaluate.GUARD_SEED, guard_episodes episodes) before training and after every guard_every
    actor updates; a check more than guard_tolerance below the best accepted success rejects the
    updates since the last accepted check, and the actor goes back to that policy (weights and
    log-std; its Adam moments start afresh). Its episodes are environment steps beyond the
    training budget: counted in guard_env_steps."""

    def __init__(self, scenario, actor, cfg):
        from .evaluate import GUARD_SEED, Evaluator
        self.tolerance = cfg.guard_tolerance
        self.evaluator = Evaluator(scenario, episodes=cfg.guard_episodes, seed=GUARD_SEED, threads=cfg.env_threads)
        self.env_steps = 0
        self.best = self._success(actor)
        self.last = self.best
        self.accepted = True
        self.rejections = 0
        self.snapshot = copy.deepcopy(actor.state_dict())

    def _success(self, actor):
        r = self.evaluator(actor)
        self.env_steps += r["env_steps"]
        return r["success_rate"]

    def check(self, actor):
        self.last = self._success(actor)
        self.accepted = self.last >= self.best - self.tolerance
        if self.accepted:
            self.best = max(self.best, self.last)
            self.snapshot = copy.deepcopy(actor.state_dict())
        else:
            self.rejections += 1
        return self.accepted

    def restore(self, actor):
        actor.load_state_dict(self.snapshot)

    def stats(self):
        return {"guard_success": self.last, "guard_best": self.best, "guard_accepted": self.accepted,
                "guard_rejections": self.rejections, "guard_env_steps": self.env_steps}

    def close(self):
        self.evaluator.close()


def _torch_update(actor, critic, optimizer, cfg, f_obs, f_act, f_logp, f_adv, f_ret, perms, train_actor,
                  init_mean=None, init_log_std=None, kl_coef=0.0, penalty=None):
    """The PPO epochs with PyTorch's autograd and Adam (backend "torch"); the means of the stats.
    init_mean (batch, 2), init_log_std, kl_coef: the KL penalty to the initial policy; penalty:
    the Lyapunov constraint's term (lyapunov_constraint.penalty_loss's terms), added to the loss."""
    anchored = init_mean is not None and kl_coef > 0
    batch = f_obs.shape[0]
    mb_size = batch // cfg.minibatches
    sums = collections.defaultdict(float)
    count = 0
    for perm in perms:
        for k in range(cfg.minibatches):
            idx = perm[k * mb_size:(k + 1) * mb_size]
            dist = actor.distribution(f_obs[idx])
            logp = dist.log_prob(f_act[idx]).sum(-1)
            log_ratio = logp - f_logp[idx]
            ratio = log_ratio.exp()
            a = f_adv[idx]
            if cfg.normalize_advantages and len(idx) > 1:
                a = (a - a.mean()) / (a.std() + 1e-8)
            policy_loss = torch.max(-a * ratio, -a * ratio.clamp(1 - cfg.clip_coef, 1 + cfg.clip_coef)).mean()
            value_loss = 0.5 * ((critic(f_obs[idx]) - f_ret[idx]) ** 2).mean()
            entropy = dist.entropy().sum(-1).mean()
            loss = cfg.value_coef * value_loss
            kl_init = gaussian_kl(dist.mean, actor.log_std, init_mean[idx], init_log_std).mean() if anchored else None
            if train_actor:
                loss = loss + policy_loss - cfg.entropy_coef * entropy
                if anchored:
                    loss = loss + kl_coef * kl_init
            pen = lyapunov_constraint.penalty_loss(actor, penalty) if penalty is not None and train_actor else None
            if pen is not None:
                loss = loss + pen
            optimizer.zero_grad()
            loss.backward()
            nn.utils.clip_grad_norm_(list(actor.parameters()) + list(critic.parameters()), cfg.max_grad_norm)
            optimizer.step()
            with torch.no_grad():
                sums["policy_loss"] += policy_loss.item()
                sums["value_loss"] += value_loss.item()
                sums["entropy"] += entropy.item()
                sums["approx_kl"] += ((ratio - 1) - log_ratio).mean().item()
                sums["clip_fraction"] += ((ratio - 1).abs() > cfg.clip_coef).double().mean().item()
                sums["kl_init"] += kl_init.item() if anchored else 0.0
                sums["constraint_penalty"] += pen.item() if pen is not None else 0.0
            count += 1
    return {k: v / count for k, v in sums.items()}


def train(scenario, actor, config, critic=None, on_update=None):
    """Trains `actor` (in place) with PPO on the scenario's VectorInterceptEnv. on_update(stats)
    is called after every update with a dict: update, env_steps, episodes (ended in this
    rollout), train_return_mean, train_success_rate (None when no episode ended), policy_loss,
    value_loss, entropy, approx_kl, clip_fraction, std_mean, steps_per_s and wall_s (training
    time: rollouts and updates, without the time spent in on_update), rollout_s (the rollouts'
    part of wall_s: environment steps and the policy's actions), kl_init (the mean
    KL(pi || pi_init) over the update's minibatch steps; 0 without the penalty), kl_init_coef
    (its weight in this update), epochs (run; fewer than update_epochs when target_kl stopped
    them), actor_lr (0 in a critic warm-up update), constraint_penalty (the Lyapunov constraint's
    term of the loss, mean over the minibatch steps; 0 without it), with the constraint
    constraint_g_<axis>, constraint_budget_<axis>, constraint_lambda_<axis>,
    constraint_counterexamples_<axis> and sampled_violation_<axis> (isim_rl.lyapunov_constraint),
    and after a guard check guard_success,
    guard_best, guard_accepted, guard_rejections, guard_env_steps; the actor and critic hold
    the update's weights then. Returns (actor, critic, list of those dicts).

    Backends (config.backend): the same rollout, random numbers (torch's generator: sampling,
    minibatch permutations, the critic's initialisation) and algorithm; "native" computes the
    networks, the loss, its gradients and Adam in C++ (isim_rl._native), "torch" with PyTorch's
    modules, autograd and torch.optim.Adam. Their results agree to rounding."""
    cfg = config
    cfg.validate()
    torch.manual_seed(cfg.seed)
    threads_before = torch.get_num_threads()
    torch.set_num_threads(cfg.torch_threads)
    env = interceptsim.VectorInterceptEnv(scenario, cfg.num_envs, threads=cfg.env_threads,
                                          action_normalized=cfg.action_space == "normalized")
    if env.single_action_space.shape != (2,):
        raise ValueError(f"{scenario}: the paper actor needs rl.action.mode lateral (2 actions), "
                         f"the environment has {env.single_action_space.shape[0]}")
    obs_dim = env.single_observation_space.shape[0]
    if critic is None:
        _, rl_obs = scenario_settings(scenario)
        off, sc = observation_scales(obs_dim, rl_obs)
        critic = Critic(obs_dim, cfg.critic_hidden, off, sc)
    use_native = cfg.uses_native()
    if use_native:
        learner = native.learner(actor, critic, cfg)
    else:
        optimizer = torch.optim.Adam([{"params": actor.parameters(), "lr": cfg.actor_lr},
                                      {"params": critic.parameters(), "lr": cfg.critic_lr}], eps=1e-5)
    to_env = env_action(env)
    N, T = cfg.num_envs, cfg.rollout_steps
    batch = N * T
    updates = cfg.steps_taken() // batch
    buf = _Rollout(T, N, obs_dim)

    # The initial policy, frozen, for the KL penalty: its mean on a batch's observations.
    init_log_std = actor.log_std.detach().numpy().copy()
    init_mean_of = native.mean_function(copy.deepcopy(actor))
    actor_updates = 0
    lr = cfg.actor_lr
    constraint = None
    if cfg.lyapunov_constraint:
        problem = cfg.constraint_problem or interceptsim.DATA_DIR + "/policy/networks/paper_ibvs.json"
        constraint = lyapunov_constraint.LyapunovConstraint(problem, actor, cfg)
    guard = _Guard(scenario, actor, cfg) if cfg.guard_every > 0 else None

    def values(o):
        if use_native:
            return learner.values(o)
        with torch.no_grad():
            return critic(torch.from_numpy(o)).numpy()

    obs, _ = env.reset(seed=cfg.seed * SEED_STRIDE)
    ep_return = np.zeros(N)
    recent = collections.deque(maxlen=100)  # (return, hit) of the last episodes, for the display
    progress = _Progress(cfg.progress, updates * batch)
    history = []
    start = time.perf_counter()
    steps = 0
    outside = 0.0  # time spent in on_update (e.g. evaluations), not counted as training time
    rollout_s = 0.0  # of the training time, the rollouts' (the rest: GAE and the updates)
    try:
        for update in range(1, updates + 1):
            ended = []
            t_rollout = time.perf_counter()
            for t in range(T):
                if use_native:
                    # The same draw, to the bit, as torch.distributions.Normal(mean, std).sample()
                    # (torch.normal: mean + std * randn, from the same generator), at a sixth of its cost.
                    mean = learner.actor_mean(obs)
                    log_std = learner.log_std
                    action = mean + np.exp(log_std) * torch.randn((N, 2), dtype=torch.float64).numpy()
                    buf.logp[t] = native.gaussian_log_prob(mean, log_std, action)
                    buf.val[t] = learner.values(obs)
                else:
                    with torch.no_grad():
                        o = torch.from_numpy(obs)
                        dist = actor.distribution(o)
                        action_t = dist.sample()
                        buf.logp[t] = dist.log_prob(action_t).sum(-1).numpy()
                        buf.val[t] = critic(o).numpy()
                    action = action_t.numpy()
                buf.obs[t], buf.act[t] = obs, action
                next_obs, reward, terminated, truncated, infos = env.step(to_env(action))
                ep_return += reward
                done = np.logical_or(terminated, truncated)
                reward = bootstrap_truncated(reward, terminated, truncated, infos, values, cfg.gamma)
                if "_final_obs" in infos:
                    for i in np.nonzero(infos["_final_obs"])[0]:
                        hit = bool(infos["final_info"]["hit"][i])
                        ended.append((ep_return[i], hit))
                        recent.append((ep_return[i], hit))
                        ep_return[i] = 0.0
                buf.rew[t], buf.done[t] = reward, done
                obs = next_obs
                steps += N
            rollout_s += time.perf_counter() - t_rollout
            adv, ret = gae(buf.rew, buf.val, buf.done, values(obs), cfg.gamma, cfg.gae_lambda)

            train_actor = update > cfg.critic_warmup_updates
            perms = [torch.randperm(batch) for _ in range(cfg.update_epochs)]
            f_obs, f_act = buf.obs.reshape(batch, obs_dim), buf.act.reshape(batch, 2)
            f_logp, f_adv, f_ret = buf.logp.reshape(batch), adv.reshape(batch), ret.reshape(batch)
            kl_coef = kl_init_weight(cfg, (update - 1) * batch) if train_actor else 0.0
            init_mean = init_mean_of(f_obs) if kl_coef > 0 else None
            if train_actor:
                actor_updates += 1
                lr = actor_lr_at(cfg, actor_updates * batch)
                if use_native:
                    learner.set_actor_lr(lr)
                else:
                    optimizer.param_groups[0]["lr"] = lr
            # All epochs in one call, or (target_kl) one at a time, stopping after the first whose
            # mean approx_kl exceeds target_kl (the same numbers as one call until then).
            penalty = constraint.begin_update() if constraint is not None and train_actor else None
            groups = [perms] if cfg.target_kl <= 0 or not train_actor else [[p] for p in perms]
            parts = []
            for group in groups:
                if use_native:
                    m = learner.update(f_obs, f_act, f_logp, f_adv, f_ret, torch.stack(group).numpy(),
                                       cfg.minibatches, train_actor, init_mean, init_log_std, kl_coef, penalty)
                    m.pop("count")
                else:
                    m = _torch_update(actor, critic, optimizer, cfg, torch.from_numpy(f_obs), torch.from_numpy(f_act),
                                      torch.from_numpy(f_logp), torch.from_numpy(f_adv), torch.from_numpy(f_ret),
                                      group, train_actor,
                                      None if init_mean is None else torch.from_numpy(init_mean),
                                      torch.from_numpy(init_log_std), kl_coef, penalty)
                parts.append(m)
                if cfg.target_kl > 0 and train_actor and m["approx_kl"] > cfg.target_kl:
                    break
            means = {k: float(np.mean([m[k] for m in parts])) for k in parts[0]}
            means.update(epochs=len(parts) * len(groups[0]), kl_init_coef=kl_coef,
                         actor_lr=lr if train_actor else 0.0)
            if use_native:
                native.load_actor(actor, learner.actor())
                native.load_critic(critic, learner.critic())
            if constraint is not None and train_actor:
                means.update(constraint.end_update())
            if guard is not None and train_actor and actor_updates % cfg.guard_every == 0:
                if not guard.check(actor):
                    guard.restore(actor)
                    if use_native:
                        learner.restore_actor(native.actor_dict(actor))
                    else:
                        for p in actor.parameters():
                            optimizer.state.pop(p, None)  # the actor's Adam moments start afresh
                means.update(guard.stats())
            wall = time.perf_counter() - start - outside
            stats = {"update": update, "env_steps": steps, "episodes": len(ended),
                     "train_return_mean": float(np.mean([e[0] for e in ended])) if ended else None,
                     "train_success_rate": float(np.mean([e[1] for e in ended])) if ended else None,
                     **means, "std_mean": float(actor.log_std.detach().exp().mean()),
                     "steps_per_s": steps / wall, "wall_s": wall, "rollout_s": rollout_s}
            history.append(stats)
            progress.show(steps, float(np.mean([e[0] for e in recent])) if recent else None,
                          float(np.mean([e[1] for e in recent])) if recent else None, steps / wall)
            if on_update is not None:
                t0 = time.perf_counter()
                on_update(stats)
                outside += time.perf_counter() - t0
    finally:
        progress.close()
        env.close()
        if guard is not None:
            guard.close()
        torch.set_num_threads(threads_before)
    return actor, critic, history
