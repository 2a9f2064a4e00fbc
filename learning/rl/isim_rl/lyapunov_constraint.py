"""Fine-tuning that keeps the certificate: the method's dataset condition as a constraint on PPO.

The paper builds its network from states where the dataset condition (Eq. searchingdatacondition)

    D(x, pi(x)) + eta W(x) <= 0

holds, D the Lyapunov derivative of the axis problem and W = p̄². PPO's reward does not see the
states its trajectories do not visit, so plain fine-tuning lets the condition go there. With
`PPOConfig.lyapunov_constraint` on, every update is constrained by that condition over each axis
problem's whole region of interest (the problems of interceptsim.LyapunovProblem, read from the
initial policy file: D and W come from the method's C++ model, D = a(x) + b(x) u affine in u, so
the network's u(x) = pi(x) is differentiated by PyTorch):

- shortfall s(x) = max(0, D(x, pi(x)) / W(x) + eta): the condition divided by W > 0, i.e. how far
  (1/s) the decay rate -D/W of V at x falls short of eta. It weighs a violation alike at any
  distance from the equilibrium (the case study's y axis violates where the gain is too small at
  small p̄, where D itself is tiny) and is finite outside the excluded set;
- the constraint g_axis(theta) = mean of s over a fixed set of uniform RoI states outside the
  equilibrium's neighbourhood |p̄| < epsilon (`constraint_states` per axis; certify's excluded set),
  kept at or below budget_axis = constraint_budget * g_axis(initial policy);
- counterexamples: every `constraint_refresh_every` updates, the `constraint_counterexamples`
  states of a fresh uniform pool with the largest shortfall, then moved uphill by a projected
  (sign-)gradient ascent of s (finite differences: the model's a, b, W from C++, the network by
  PyTorch) within the RoI and outside the excluded set; those still short are kept;
- the Lagrangian: every minibatch step of the update minimises PPO's loss plus
  sum_axis lambda_axis * (mean s over `constraint_batch` of the fixed states, drawn per update,
  + mean s over the counterexamples) / budget_axis, in the same gradient (clipped together) and
  the same Adam step, so that lambda trades the constraint against PPO's objective (the native
  learner computes the term in C++, LyapunovPenalty; the PyTorch backend with penalty_loss);
- a Lagrange multiplier per axis, adapted by dual ascent after every update:
  lambda <- max(0, lambda + constraint_dual_lr * (g / budget - 1)), starting at
  constraint_lambda_init: it grows while the constraint is violated and decays once it holds.

`certify` (interceptsim certify) is the check of the result; it runs on the exported policy.
"""
import math

import numpy as np
import torch

import interceptsim

AXES = ("x", "y")


class AxisConstraint:
    """One axis problem's states, counterexamples, budget and multiplier."""

    def __init__(self, problem, net, rng, cfg):
        self.problem = problem
        self.net = net
        self.inputs = list(problem.policy_inputs)
        self.eq = list(problem.equilibrium_states)
        self.lo, self.hi = np.asarray(problem.roi_lo), np.asarray(problem.roi_hi)
        self.eta = problem.eta
        self.epsilon = cfg.constraint_epsilon
        self.rng = rng
        self.cfg = cfg
        self.fixed = self._terms(self.sample(cfg.constraint_states))
        self.counter = None  # (states, a, b, w) or None
        self.budget = None
        self.lam = cfg.constraint_lambda_init

    def sample(self, n):
        """n uniform RoI states outside the excluded set (rejection)."""
        out = []
        count = 0
        while count < n:
            x = self.rng.uniform(self.lo, self.hi, size=(2 * n, len(self.lo)))
            x = x[np.all(np.abs(x[:, self.eq]) >= self.epsilon, axis=1)]
            out.append(x)
            count += len(x)
        return np.concatenate(out)[:n]

    def _terms(self, x):
        a, b, w = self.problem.terms(x)
        return (torch.from_numpy(np.ascontiguousarray(x)), torch.from_numpy(a), torch.from_numpy(b),
                torch.from_numpy(w))

    def command(self, x, v_z_range, c_z_range):
        """The network's u at states x (torch, rows), clamped as PaperActor clamps."""
        z = x[:, self.inputs]
        z = torch.stack([z[:, 0], z[:, 1].clamp(*v_z_range), z[:, 2].clamp(*c_z_range)], dim=-1)
        return self.net(z).squeeze(-1)

    def shortfall(self, terms, v_z_range, c_z_range):
        x, a, b, w = terms
        u = self.command(x, v_z_range, c_z_range)
        return torch.relu((a + b * u) / w + self.eta)

    def violation(self, terms, v_z_range, c_z_range):
        """The fraction of the states where D(x, pi(x)) >= 0 (the sampled violation verify estimates)."""
        x, a, b, _ = terms
        with torch.no_grad():
            return float((a + b * self.command(x, v_z_range, c_z_range) >= 0).double().mean())

    def _project(self, x):
        x = np.clip(x, self.lo, self.hi)
        for k in self.eq:
            small = np.abs(x[:, k]) < self.epsilon
            x[small, k] = np.where(x[small, k] < 0, -self.epsilon, self.epsilon)
        return x

    def _shortfall_np(self, x, ranges):
        with torch.no_grad():
            return self.shortfall(self._terms(x), *ranges).numpy()

    def refresh(self, ranges):
        """New counterexamples: the worst of a fresh pool, climbed by projected sign-gradient ascent."""
        cfg = self.cfg
        k = cfg.constraint_counterexamples
        pool = self.sample(max(8 * k, 4096))
        s = self._shortfall_np(pool, ranges)
        x = pool[np.argsort(-s)[:k]].copy()
        span = self.hi - self.lo
        h = 1e-6 * span
        for _ in range(cfg.constraint_ascent_steps):
            grad = np.zeros_like(x)
            for j in range(x.shape[1]):
                xp, xm = x.copy(), x.copy()
                xp[:, j] += h[j]
                xm[:, j] -= h[j]
                grad[:, j] = (self._shortfall_np(self._project(xp), ranges) -
                              self._shortfall_np(self._project(xm), ranges)) / (2 * h[j])
            x = self._project(x + 0.01 * span * np.sign(grad))
        s = self._shortfall_np(x, ranges)
        keep = x[s > 0]
        self.counter = self._terms(keep) if len(keep) else None
        return len(keep)

    def penalty_terms(self, batch):
        """This update's term of the Lagrangian as arrays: the network inputs (rows, 3: p̄, v_z, c_z,
        unclamped), slope b/W, offset a/W + eta and weight per state, so that the term is
        sum weight * max(0, offset + slope * u): lambda * (mean shortfall over `batch` fixed
        states + mean over the counterexamples) / budget. None when lambda is 0."""
        if self.lam <= 0:
            return None
        idx = self.rng.choice(len(self.fixed[0]), size=min(batch, len(self.fixed[0])), replace=False)
        sets = [tuple(t.numpy()[idx] for t in self.fixed)]
        if self.counter is not None:
            sets.append(tuple(t.numpy() for t in self.counter))
        parts = {"inputs": [], "slope": [], "offset": [], "weight": []}
        for x, a, b, w in sets:
            parts["inputs"].append(x[:, self.inputs])
            parts["slope"].append(b / w)
            parts["offset"].append(a / w + self.eta)
            parts["weight"].append(np.full(len(x), self.lam / (self.budget * len(x))))
        return {k: np.ascontiguousarray(np.concatenate(v)) for k, v in parts.items()}


def penalty_loss(actor, terms):
    """The Lagrangian's term (a torch scalar) of `terms` ({axis: penalty_terms(...)}) for the
    PyTorch actor: what the native learner adds to each minibatch step's loss."""
    loss = torch.zeros((), dtype=torch.float64)
    for axis, net in (("x", actor.net_x), ("y", actor.net_y)):
        t = terms.get(axis)
        if t is None:
            continue
        z = torch.from_numpy(t["inputs"])
        z = torch.stack([z[:, 0], z[:, 1].clamp(*actor.v_z_range), z[:, 2].clamp(*actor.c_z_range)], dim=-1)
        u = net(z).squeeze(-1)
        loss = loss + (torch.from_numpy(t["weight"]) *
                       torch.relu(torch.from_numpy(t["offset"]) + torch.from_numpy(t["slope"]) * u)).sum()
    return loss


class LyapunovConstraint:
    """The constraint of both axes on a PaperActor (see the module's doc)."""

    def __init__(self, policy_path, actor, cfg):
        f = interceptsim.PolicyFile(str(policy_path))
        rng = np.random.default_rng(cfg.seed + 7_777)
        self.cfg = cfg
        self.actor = actor
        self.ranges = (actor.v_z_range, actor.c_z_range)
        self.axes = {axis: AxisConstraint(interceptsim.LyapunovProblem(f, axis), net, rng, cfg)
                     for axis, net in zip(AXES, (actor.net_x, actor.net_y))}
        self.counterexamples = {a: 0 for a in AXES}
        g = self.measure()
        for axis, c in self.axes.items():
            c.budget = max(cfg.constraint_budget * g[axis], 1e-9)
        self.initial = g
        self.initial_violation = self.violations()
        self.updates = 0

    def measure(self):
        """g per axis: the mean shortfall over the fixed states (1/s)."""
        with torch.no_grad():
            return {axis: float(c.shortfall(c.fixed, *self.ranges).mean()) for axis, c in self.axes.items()}

    def violations(self):
        return {axis: c.violation(c.fixed, *self.ranges) for axis, c in self.axes.items()}

    def begin_update(self):
        """Before an update's PPO epochs: a counterexample refresh when due, and the update's term
        of the Lagrangian ({axis: arrays}, the axes whose lambda is > 0; None if none)."""
        if self.updates % self.cfg.constraint_refresh_every == 0:
            self.counterexamples = {axis: c.refresh(self.ranges) for axis, c in self.axes.items()}
        self.updates += 1
        terms = {axis: c.penalty_terms(self.cfg.constraint_batch) for axis, c in self.axes.items()}
        terms = {a: t for a, t in terms.items() if t is not None}
        return terms or None

    def end_update(self):
        """After the update (the actor holds its weights): the dual ascent step per axis,
        lambda <- max(0, lambda + dual_lr (g / budget - 1)). Returns the stats."""
        g = self.measure()
        stats = {}
        for axis, c in self.axes.items():
            c.lam = max(0.0, c.lam + self.cfg.constraint_dual_lr * (g[axis] / c.budget - 1.0))
            stats[f"constraint_g_{axis}"] = g[axis]
            stats[f"constraint_budget_{axis}"] = c.budget
            stats[f"constraint_lambda_{axis}"] = c.lam
            stats[f"constraint_counterexamples_{axis}"] = self.counterexamples[axis]
        stats.update({f"sampled_violation_{a}": v for a, v in self.violations().items()})
        return stats


def validate(cfg):
    """Checks the constraint's options of a PPOConfig (ValueError naming the option)."""
    ints = ("constraint_states", "constraint_batch", "constraint_counterexamples", "constraint_refresh_every")
    for name in ints:
        if getattr(cfg, name) < 1:
            raise ValueError(f"{name} must be >= 1, got {getattr(cfg, name)}")
    if cfg.constraint_ascent_steps < 0:
        raise ValueError("constraint_ascent_steps must be >= 0")
    for name in ("constraint_budget", "constraint_dual_lr", "constraint_lambda_init"):
        v = getattr(cfg, name)
        if not (math.isfinite(v) and v >= 0):
            raise ValueError(f"{name} must be a finite number >= 0, got {v}")
    if not (math.isfinite(cfg.constraint_epsilon) and 0 < cfg.constraint_epsilon < 1):
        raise ValueError(f"constraint_epsilon must be in (0, 1): the shortfall divides by W = p̄², and the RoI's "
                         f"p̄ is [-1, 1]; got {cfg.constraint_epsilon}")
