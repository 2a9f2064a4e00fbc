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
clipped to the action space for the environment. The critic is a fresh tanh MLP (critic_hidden)
on observations normalised with fixed, known scales (`observation_scales`): p̄ / 0.5 (|p̄_x| <= 1
and |p̄_y| <= 0.56 on the 1280x720, f = 640 px camera), (v_z - 7.5) / 7.5 (v_z in [0, 15] m/s
on the paper's ramp), (c_z - 25) / 25 (the policy's c_z range [0.5, 50] m), and for the optional
observations box size / 100 px, detection age / 1 s, body rates / 1 rad/s; the result is clipped
to [-10, 10].

Episode ends follow the vector environment's same-step auto-reset: the step that ends an episode
returns the next episode's first observation, and infos["final_observation"][i] the last one. A
terminated episode (hit, passed, lost, crash) is not bootstrapped; a truncated one (duration
reached, run error) is bootstrapped by adding gamma * V(final observation) to its last reward;
either way the GAE recursion stops at the end (`gae`).

Seeding: torch.manual_seed(seed) (sampling, minibatch shuffles, the critic's init) and the
environments' reset seed seed * SEED_STRIDE (environment i gets seed * SEED_STRIDE + i), so that
training seeds never share an episode stream and stay clear of evaluate.EVAL_SEED. A run is a
function of (scenario, actor, config) and reproducible to the bit on one machine.
"""
import collections
import dataclasses
import math
import sys
import time
from typing import Optional, Tuple

import numpy as np
import torch
from torch import nn

import interceptsim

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


def bootstrap_truncated(reward, terminated, truncated, infos, critic, gamma):
    """The rewards of one vector step with gamma * V(final observation) added for every
    environment whose episode was truncated (and not terminated) at this step; a copy."""
    reward = np.array(reward, dtype=np.float64)
    if "_final_observation" not in infos:
        return reward
    boot = np.nonzero(infos["_final_observation"] & np.asarray(truncated) & ~np.asarray(terminated))[0]
    if len(boot):
        final = torch.from_numpy(np.stack([infos["final_observation"][i] for i in boot]).astype(np.float64))
        with torch.no_grad():
            reward[boot] += gamma * critic(final).numpy()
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


def train(scenario, actor, config, critic=None, on_update=None):
    """Trains `actor` (in place) with PPO on the scenario's VectorInterceptEnv. on_update(stats)
    is called after every update with a dict: update, env_steps, episodes (ended in this
    rollout), train_return_mean, train_success_rate (None when no episode ended), policy_loss,
    value_loss, entropy, approx_kl, clip_fraction, std_mean, steps_per_s and wall_s (training time: rollouts and updates, without
    the time spent in on_update). Returns
    (actor, critic, list of those dicts)."""
    cfg = config
    cfg.validate()
    torch.manual_seed(cfg.seed)
    env = interceptsim.VectorInterceptEnv(scenario, cfg.num_envs, threads=cfg.env_threads)
    if env.single_action_space.shape != (2,):
        raise ValueError(f"{scenario}: the paper actor needs rl.action.mode lateral (2 actions), "
                         f"the environment has {env.single_action_space.shape[0]}")
    obs_dim = env.single_observation_space.shape[0]
    if critic is None:
        _, rl_obs = scenario_settings(scenario)
        off, sc = observation_scales(obs_dim, rl_obs)
        critic = Critic(obs_dim, cfg.critic_hidden, off, sc)
    optimizer = torch.optim.Adam([{"params": actor.parameters(), "lr": cfg.actor_lr},
                                  {"params": critic.parameters(), "lr": cfg.critic_lr}], eps=1e-5)
    low = torch.as_tensor(env.single_action_space.low, dtype=torch.float64)
    high = torch.as_tensor(env.single_action_space.high, dtype=torch.float64)
    N, T = cfg.num_envs, cfg.rollout_steps
    batch = N * T
    mb_size = batch // cfg.minibatches
    updates = cfg.steps_taken() // batch

    obs_np, _ = env.reset(seed=cfg.seed * SEED_STRIDE)
    obs = torch.from_numpy(obs_np)
    ep_return = np.zeros(N)
    recent = collections.deque(maxlen=100)  # (return, hit) of the last episodes, for the display
    progress = _Progress(cfg.progress, updates * batch)
    history = []
    start = time.perf_counter()
    steps = 0
    outside = 0.0  # time spent in on_update (e.g. evaluations), not counted as training time
    try:
        for update in range(1, updates + 1):
            b_obs = torch.zeros((T, N, obs_dim), dtype=torch.float64)
            b_act = torch.zeros((T, N, 2), dtype=torch.float64)
            b_logp = torch.zeros((T, N), dtype=torch.float64)
            b_val = np.zeros((T, N))
            b_rew = np.zeros((T, N))
            b_done = np.zeros((T, N), dtype=bool)
            ended = []
            for t in range(T):
                with torch.no_grad():
                    dist = actor.distribution(obs)
                    action = dist.sample()
                    b_logp[t] = dist.log_prob(action).sum(-1)
                    b_val[t] = critic(obs).numpy()
                b_obs[t], b_act[t] = obs, action
                next_obs, reward, terminated, truncated, infos = env.step(
                    torch.clamp(action, low, high).numpy())
                ep_return += reward
                done = np.logical_or(terminated, truncated)
                reward = bootstrap_truncated(reward, terminated, truncated, infos, critic, cfg.gamma)
                if "_final_observation" in infos:
                    for i in np.nonzero(infos["_final_observation"])[0]:
                        hit = bool(infos["final_info"][i].get("hit", False))
                        ended.append((ep_return[i], hit))
                        recent.append((ep_return[i], hit))
                        ep_return[i] = 0.0
                b_rew[t], b_done[t] = reward, done
                obs = torch.from_numpy(next_obs)
                steps += N
            with torch.no_grad():
                last_val = critic(obs).numpy()
            adv, ret = gae(b_rew, b_val, b_done, last_val, cfg.gamma, cfg.gae_lambda)

            f_obs, f_act, f_logp = b_obs.reshape(batch, obs_dim), b_act.reshape(batch, 2), b_logp.reshape(batch)
            f_adv, f_ret = torch.from_numpy(adv.reshape(batch)), torch.from_numpy(ret.reshape(batch))
            train_actor = update > cfg.critic_warmup_updates
            sums = collections.defaultdict(float)
            count = 0
            for _ in range(cfg.update_epochs):
                perm = torch.randperm(batch)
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
                    if train_actor:
                        loss = loss + policy_loss - cfg.entropy_coef * entropy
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
                    count += 1
            wall = time.perf_counter() - start - outside
            stats = {"update": update, "env_steps": steps, "episodes": len(ended),
                     "train_return_mean": float(np.mean([e[0] for e in ended])) if ended else None,
                     "train_success_rate": float(np.mean([e[1] for e in ended])) if ended else None,
                     **{k: v / count for k, v in sums.items()},
                     "std_mean": float(actor.log_std.detach().exp().mean()),
                     "steps_per_s": steps / wall, "wall_s": wall}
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
    return actor, critic, history
