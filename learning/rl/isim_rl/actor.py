"""The PPO actor with the paper network's architecture, and its policy-file round trip.

The paper's controller (policy/networks/paper_ibvs.json, read by the C++ paper_nn policy) is two
tanh MLPs: network "x" maps (pbar_x, v_z_mps, c_z_m) to v_x and network "y" maps (pbar_y,
v_z_mps, c_z_m) to v_y, each as (policy/include/isim/policy/method/mlp.hpp)

    z_0 = (x - input_offset) / input_scale
    z_l = tanh(W_l z_{l-1} + b_l)            hidden layers (weight rows = outputs, as the JSON)
    y   = output_offset + output_scale * (W_L z_{L-1} + b_L)

with v_z clamped to [v_z_min_mps, v_z_max_mps] = [0.1, 15] and c_z to [c_z_min_m, c_z_max_m] =
[0.5, 50] before the networks, as PaperNnPolicy::Act does (policy/src/builtin/
builtin_policies.cpp; the scenario's policy.params may change the ranges). `PaperActor` is that
map from the environment's observation (pbar_x, pbar_y, v_z, c_z, [extras ignored]) to the mean
of the environment's `lateral` action (v_x, v_y), in float64, plus a learned state-independent
log standard deviation: a diagonal Gaussian policy. Offsets and scales are fixed buffers; the
linear layers and log_std are trained.

- from_policy_json(path): the Lyapunov initialisation (the method's trained weights).
- random_init(like, seed): the same architecture and normalisation, PyTorch's default init.
- to_policy_json(actor, template_path, out_path): the actor's weights written into a copy of a
  policy file (problem and config kept, training annotated) that `interceptsim fly/batch/verify/
  report` read unchanged.
"""
import copy
import json
import math
import os

import torch
from torch import nn

POLICY_FORMAT = "interceptsim.mlp_policy"
POLICY_VERSION = 1
INPUT_NAMES = {"x": ["pbar_x", "v_z_mps", "c_z_m"], "y": ["pbar_y", "v_z_mps", "c_z_m"]}
V_Z_RANGE = (0.1, 15.0)  # PaperNnParams defaults (policy/include/isim/policy/builtin.hpp)
C_Z_RANGE = (0.5, 50.0)


def read_policy_json(path):
    """The policy document at `path`, checked to hold the case study's networks "x" and "y"
    (tanh hidden layers, identity output, the paper's input names, one output each). Raises
    FileNotFoundError or ValueError naming the file."""
    path = os.fspath(path)
    with open(path) as f:
        try:
            doc = json.load(f)
        except json.JSONDecodeError as e:
            raise ValueError(f"{path}: malformed JSON: {e}") from None
    if not isinstance(doc, dict) or doc.get("format") != POLICY_FORMAT or doc.get("version") != POLICY_VERSION:
        raise ValueError(f"{path}: not an InterceptSim policy file ({POLICY_FORMAT}, version {POLICY_VERSION})")
    nets = doc.get("networks")
    for axis, names in INPUT_NAMES.items():
        net = nets.get(axis) if isinstance(nets, dict) else None
        if net is None:
            raise ValueError(f"{path}: policy file has no network '{axis}'")
        if net.get("input_names") != names or len(net.get("output_offset", [])) != 1:
            raise ValueError(f"{path}: network '{axis}' must map ({', '.join(names)}) -> v_{axis}")
        if net.get("activation") != "tanh" or net.get("output_activation", "identity") != "identity":
            raise ValueError(f"{path}: network '{axis}' must have tanh hidden layers and a linear output")
    return doc


def _mlp(sizes):
    layers = []
    for i in range(len(sizes) - 1):
        layers.append(nn.Linear(sizes[i], sizes[i + 1], dtype=torch.float64))
        if i + 2 < len(sizes):
            layers.append(nn.Tanh())
    return nn.Sequential(*layers)


class AxisNet(nn.Module):
    """One of the paper's networks: 3 physical inputs -> 1 physical output."""

    def __init__(self, sizes, input_offset, input_scale, output_offset, output_scale):
        super().__init__()
        self.sizes = list(sizes)
        self.body = _mlp(self.sizes)
        f64 = dict(dtype=torch.float64)
        self.register_buffer("input_offset", torch.tensor(input_offset, **f64))
        self.register_buffer("input_scale", torch.tensor(input_scale, **f64))
        self.register_buffer("output_offset", torch.tensor(output_offset, **f64))
        self.register_buffer("output_scale", torch.tensor(output_scale, **f64))

    def linears(self):
        return [m for m in self.body if isinstance(m, nn.Linear)]

    def forward(self, x):
        z = (x - self.input_offset) / self.input_scale
        return self.output_offset + self.output_scale * self.body(z)

    @classmethod
    def from_spec(cls, spec, load_weights):
        layers = spec["layers"]
        sizes = [len(layers[0]["weight"][0])] + [len(L["bias"]) for L in layers]
        net = cls(sizes, spec["input_offset"], spec["input_scale"], spec["output_offset"], spec["output_scale"])
        if load_weights:
            with torch.no_grad():
                for lin, L in zip(net.linears(), layers):
                    lin.weight.copy_(torch.tensor(L["weight"], dtype=torch.float64))  # rows = outputs
                    lin.bias.copy_(torch.tensor(L["bias"], dtype=torch.float64))
        return net


class PaperActor(nn.Module):
    """Gaussian policy whose mean is the paper's controller: obs (..., >=4) -> action (..., 2)."""

    def __init__(self, net_x, net_y, log_std_init=math.log(0.5), v_z_range=V_Z_RANGE, c_z_range=C_Z_RANGE):
        super().__init__()
        if not (v_z_range[0] < v_z_range[1] and c_z_range[0] < c_z_range[1]):
            raise ValueError(f"clamp ranges must be increasing, got v_z {v_z_range}, c_z {c_z_range}")
        self.net_x, self.net_y = net_x, net_y
        self.v_z_range = tuple(float(v) for v in v_z_range)
        self.c_z_range = tuple(float(v) for v in c_z_range)
        self.log_std = nn.Parameter(torch.full((2,), float(log_std_init), dtype=torch.float64))

    def network_inputs(self, obs):
        """The two networks' inputs (..., 3) from observations, clamped as PaperNnPolicy does."""
        obs = torch.as_tensor(obs, dtype=torch.float64)
        if obs.shape[-1] < 4:
            raise ValueError(f"observations need at least 4 entries (pbar_x, pbar_y, v_z, c_z), got {obs.shape[-1]}")
        vz = obs[..., 2].clamp(*self.v_z_range)
        cz = obs[..., 3].clamp(*self.c_z_range)
        return (torch.stack([obs[..., 0], vz, cz], dim=-1), torch.stack([obs[..., 1], vz, cz], dim=-1))

    def forward(self, obs):
        """The mean action (v_x, v_y), m/s."""
        xin, yin = self.network_inputs(obs)
        return torch.cat([self.net_x(xin), self.net_y(yin)], dim=-1)

    def distribution(self, obs):
        mean = self.forward(obs)
        return torch.distributions.Normal(mean, self.log_std.exp().expand_as(mean))


def from_policy_json(path, log_std_init=math.log(0.5), v_z_range=V_Z_RANGE, c_z_range=C_Z_RANGE):
    """The actor initialised with the policy file's networks (the paper's Lyapunov-based init)."""
    doc = read_policy_json(path)
    nets = doc["networks"]
    return PaperActor(AxisNet.from_spec(nets["x"], True), AxisNet.from_spec(nets["y"], True),
                      log_std_init, v_z_range, c_z_range)


def random_init(like, seed, log_std_init=None):
    """An actor with `like`'s architecture, normalisation and clamps, its layers in PyTorch's
    default initialisation drawn from `seed` (the global torch RNG is left as it was).
    log_std starts at `like`'s unless log_std_init is given."""
    with torch.random.fork_rng(devices=[]):
        torch.manual_seed(int(seed))
        nets = []
        for old in (like.net_x, like.net_y):
            nets.append(AxisNet(old.sizes, old.input_offset.tolist(), old.input_scale.tolist(),
                                old.output_offset.tolist(), old.output_scale.tolist()))
    ls = float(like.log_std.detach()[0]) if log_std_init is None else float(log_std_init)
    return PaperActor(nets[0], nets[1], ls, like.v_z_range, like.c_z_range)


def to_policy_json(actor, template_path, out_path, training=None):
    """Writes the actor's networks into a copy of the policy file at `template_path` (same
    structure: layer sizes must match; "problem" and "config" kept) as `out_path`. The
    "training" section becomes {"method": "ppo_finetune", ...training, "template": path,
    "template_training": the template's section}. Returns the document written."""
    doc = read_policy_json(template_path)
    out = copy.deepcopy(doc)
    for axis, net in (("x", actor.net_x), ("y", actor.net_y)):
        spec = out["networks"][axis]
        if len(spec["layers"]) != len(net.linears()):
            raise ValueError(f"{template_path}: network '{axis}' has {len(spec['layers'])} layers, "
                             f"the actor {len(net.linears())}")
        for L, lin in zip(spec["layers"], net.linears()):
            w, b = lin.weight.detach(), lin.bias.detach()
            if [L["out"], L["in"]] != list(w.shape):
                raise ValueError(f"{template_path}: network '{axis}' layer is {L['out']}x{L['in']}, "
                                 f"the actor's {tuple(w.shape)}")
            if not (torch.isfinite(w).all() and torch.isfinite(b).all()):
                raise ValueError(f"network '{axis}' has non-finite weights; not written")
            L["weight"] = w.tolist()
            L["bias"] = b.tolist()
        for key in ("input_offset", "input_scale", "output_offset", "output_scale"):
            spec[key] = getattr(net, key).tolist()
    out["training"] = {"method": "ppo_finetune", **(training or {}),
                       "template": os.fspath(template_path), "template_training": doc.get("training", {})}
    text = json.dumps(out, indent=1, allow_nan=False) + "\n"
    tmp = os.fspath(out_path) + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, out_path)
    return out
