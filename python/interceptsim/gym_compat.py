"""The bases of InterceptEnv and VectorInterceptEnv: gymnasium.Env and gymnasium.vector.VectorEnv
when Gymnasium 1.x is importable, otherwise stand-ins with the same attributes, so that code
written against Gymnasium finds what it looks for either way:

- Env (gymnasium/core.py): metadata, render_mode, spec (None), unwrapped (the env itself),
  np_random (a numpy Generator, made on first use, seeded by reset(seed=...)), np_random_seed
  (the seed of np_random; -1 when np_random was assigned directly), close(), the with-statement,
  get/has/set_wrapper_attr.
- VectorEnv (gymnasium/vector/vector_env.py): the same, plus closed (False until close(); close()
  calls close_extras() once and then does nothing) and close() on garbage collection.

AutoresetMode is gymnasium.vector.AutoresetMode where Gymnasium has it (1.1 on), else an Enum
with the same names and values (Gymnasium 1.0 has no such enum and reads no autoreset mode).
Gymnasium 0.x's VectorEnv has another API (step_async/step_wait, final_observation): with it the
vector environment keeps the stand-in base.
"""
import enum

import numpy as np

from .spaces import HAVE_GYMNASIUM, _gym


def _major(version):
    try:
        return int(str(version).split(".")[0])
    except ValueError:  # pragma: no cover
        return 0


HAVE_GYMNASIUM_1 = HAVE_GYMNASIUM and _major(getattr(_gym, "__version__", "0")) >= 1

if HAVE_GYMNASIUM and hasattr(getattr(_gym, "vector", None), "AutoresetMode"):  # pragma: no cover
    AutoresetMode = _gym.vector.AutoresetMode
else:
    class AutoresetMode(enum.Enum):
        """When a vector environment resets an environment whose episode ended (Gymnasium's
        names and values)."""

        NEXT_STEP = "NextStep"
        SAME_STEP = "SameStep"
        DISABLED = "Disabled"


def np_random(seed=None):
    """(Generator, seed) as gymnasium.utils.seeding.np_random makes them: PCG64 on a
    SeedSequence of `seed` (fresh entropy when None); the seed returned is the sequence's
    entropy. A seed must be a non-negative int."""
    if seed is not None and not (isinstance(seed, int) and seed >= 0):
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    seq = np.random.SeedSequence(seed)
    return np.random.Generator(np.random.PCG64(seq)), int(seq.entropy)


class _Seeded:
    """np_random and np_random_seed as Gymnasium's Env and VectorEnv have them."""

    _np_random = None
    _np_random_seed = None

    @property
    def np_random(self):
        if self._np_random is None:
            self._np_random, self._np_random_seed = np_random()
        return self._np_random

    @np_random.setter
    def np_random(self, value):
        self._np_random = value
        self._np_random_seed = -1

    @property
    def np_random_seed(self):
        if self._np_random_seed is None:
            self._np_random, self._np_random_seed = np_random()
        return self._np_random_seed

    @property
    def unwrapped(self):
        return self

    def _seed(self, seed):
        if seed is not None:
            self._np_random, self._np_random_seed = np_random(seed)


class Env(_Seeded):
    """Stand-in for gymnasium.Env (used when Gymnasium is not importable)."""

    metadata = {"render_modes": []}
    render_mode = None
    spec = None

    def reset(self, *, seed=None, options=None):
        self._seed(seed)

    def step(self, action):
        raise NotImplementedError

    def render(self):
        raise NotImplementedError

    def close(self):
        pass

    # Gymnasium 1.x's Env reads an attribute through its wrappers with these; unwrapped, itself.
    def get_wrapper_attr(self, name):
        return getattr(self, name)

    def has_wrapper_attr(self, name):
        return hasattr(self, name)

    def set_wrapper_attr(self, name, value, *, force=True):
        setattr(self, name, value)

    def __str__(self):
        return f"<{type(self).__name__} instance>"

    def __enter__(self):
        return self

    def __exit__(self, *args):
        self.close()
        return False


class VectorEnv(_Seeded):
    """Stand-in for gymnasium.vector.VectorEnv (used without Gymnasium 1.x)."""

    metadata = {}
    spec = None
    render_mode = None
    closed = False

    def reset(self, *, seed=None, options=None):
        self._seed(seed)

    def step(self, actions):
        raise NotImplementedError

    def render(self):
        raise NotImplementedError(f"{self} render function is not implemented.")

    def close(self, **kwargs):
        if self.closed:
            return
        self.close_extras(**kwargs)
        self.closed = True

    def close_extras(self, **kwargs):
        pass

    def __del__(self):
        if not getattr(self, "closed", True):
            self.close()

    def __repr__(self):
        return f"{type(self).__name__}(num_envs={self.num_envs})"


EnvBase = _gym.Env if HAVE_GYMNASIUM else Env
VectorEnvBase = _gym.vector.VectorEnv if HAVE_GYMNASIUM_1 else VectorEnv
