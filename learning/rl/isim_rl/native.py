"""The native PPO kernels (isim_rl._native, C++: learning/rl/native/) and the conversion of the
PyTorch networks to and from them. The kernels compute what the PyTorch modules and the PPO loss
of isim_rl.ppo compute (float64, the same formulas and gradients), without PyTorch's per-call
overhead; the trainer's random numbers stay PyTorch's. AVAILABLE is False where the module was
not built (e.g. a pip install from the source folder): the trainer then uses PyTorch alone.
"""
import os

import numpy as np
import torch
from torch import nn

try:
    from . import _native
    AVAILABLE = True
except ImportError:  # pragma: no cover - depends on the build
    _native = None
    AVAILABLE = False


def _mlp_dict(body):
    linears = [m for m in body if isinstance(m, nn.Linear)]
    return {"weights": [lin.weight.detach().numpy().copy() for lin in linears],
            "biases": [lin.bias.detach().numpy().copy() for lin in linears]}


def actor_dict(actor):
    """The PaperActor's networks, normalisation, clamps and log-std as the kernels take them."""
    out = {}
    for axis, net in (("x", actor.net_x), ("y", actor.net_y)):
        d = _mlp_dict(net.body)
        d.update(input_offset=net.input_offset.numpy().copy(), input_scale=net.input_scale.numpy().copy(),
                 output_offset=float(net.output_offset), output_scale=float(net.output_scale))
        out[axis] = d
    out["log_std"] = actor.log_std.detach().numpy().copy()
    out["v_z_range"], out["c_z_range"] = actor.v_z_range, actor.c_z_range
    return out


def critic_dict(critic):
    d = _mlp_dict(critic.body)
    d.update(obs_offset=critic.obs_offset.numpy().copy(), obs_scale=critic.obs_scale.numpy().copy())
    return d


def _load_mlp(body, d):
    linears = [m for m in body if isinstance(m, nn.Linear)]
    with torch.no_grad():
        for lin, w, b in zip(linears, d["weights"], d["biases"]):
            lin.weight.copy_(torch.from_numpy(np.asarray(w)))
            lin.bias.copy_(torch.from_numpy(np.asarray(b)))


def load_actor(actor, d):
    """Copies the kernels' actor `d` into the PyTorch PaperActor (in place)."""
    _load_mlp(actor.net_x.body, d["x"])
    _load_mlp(actor.net_y.body, d["y"])
    with torch.no_grad():
        actor.log_std.copy_(torch.from_numpy(np.asarray(d["log_std"])))


def load_critic(critic, d):
    _load_mlp(critic.body, d)


def actor_mean(actor, obs):
    """The actor's mean action (rows, 2) on observations (rows, entries), by the kernels."""
    return _native.actor_mean(actor_dict(actor), np.asarray(obs, dtype=np.float64))


def mean_function(actor):
    """obs (rows, entries) -> the actor's mean action (rows, 2): the kernels' copy of the actor's
    weights as they are now where built, else the PyTorch actor itself."""
    if AVAILABLE:
        return _native.Actor(actor_dict(actor)).mean

    def mean(obs):
        with torch.no_grad():
            return actor(torch.from_numpy(np.asarray(obs, dtype=np.float64))).numpy()
    return mean


def gaussian_log_prob(mean, log_std, act):
    """Sum over the components of Normal(mean, exp(log_std)).log_prob(act), per row."""
    return _native.gaussian_log_prob(mean, log_std, act)


def learner(actor, critic, config):
    """A native PPO learner started from the PyTorch actor and critic, with config's settings."""
    settings = {k: getattr(config, k) for k in ("clip_coef", "value_coef", "entropy_coef", "max_grad_norm",
                                                 "normalize_advantages", "actor_lr", "critic_lr")}
    settings["adam_eps"] = 1e-5
    threads = config.update_threads
    if threads is None:
        threads = 2 if len(os.sched_getaffinity(0)) >= 2 else 1
    settings["threads"] = threads
    return _native.Learner(actor_dict(actor), critic_dict(critic), settings)


def gaussian_kl(mean, log_std, mean0, log_std0):
    """KL(N(mean, exp(log_std)) || N(mean0, exp(log_std0))) summed over the components, per row."""
    return _native.gaussian_kl(mean, log_std, mean0, log_std0)
