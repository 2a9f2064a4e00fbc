"""Observation and action spaces: gymnasium.spaces.Box when Gymnasium is importable, otherwise
a small Box with the same constructor and the attributes and methods RL code uses (shape, dtype,
low, high, sample, contains, seed, is_bounded)."""
import numpy as np

try:  # pragma: no cover - depends on what is installed
    import gymnasium as _gym
    from gymnasium.spaces import Box
    HAVE_GYMNASIUM = True
except ImportError:
    _gym = None
    HAVE_GYMNASIUM = False

    class Box:
        """A box in R^n: low <= x <= high elementwise (bounds may be infinite)."""

        def __init__(self, low, high, shape=None, dtype=np.float64, seed=None):
            self.dtype = np.dtype(dtype)
            low = np.asarray(low, dtype=self.dtype)
            high = np.asarray(high, dtype=self.dtype)
            if shape is None:
                shape = np.broadcast_shapes(low.shape, high.shape)
            self.shape = tuple(int(s) for s in shape)
            self.low = np.broadcast_to(low, self.shape).copy()
            self.high = np.broadcast_to(high, self.shape).copy()
            if np.any(self.low > self.high):
                raise ValueError("Box: low must not exceed high")
            self._rng = np.random.default_rng(seed)

        def seed(self, seed=None):
            self._rng = np.random.default_rng(seed)
            return [seed]

        def is_bounded(self, manner="both"):
            below = bool(np.all(np.isfinite(self.low)))
            above = bool(np.all(np.isfinite(self.high)))
            return {"both": below and above, "below": below, "above": above}[manner]

        def sample(self):
            """Uniform where bounded on both sides, exponential where on one, normal where on none
            (as Gymnasium's Box samples)."""
            lo, hi = self.low, self.high
            x = np.empty(self.shape, dtype=np.float64)
            both = np.isfinite(lo) & np.isfinite(hi)
            only_lo = np.isfinite(lo) & ~np.isfinite(hi)
            only_hi = ~np.isfinite(lo) & np.isfinite(hi)
            none = ~np.isfinite(lo) & ~np.isfinite(hi)
            x[both] = self._rng.uniform(lo[both], hi[both])
            x[only_lo] = lo[only_lo] + self._rng.exponential(size=only_lo.sum())
            x[only_hi] = hi[only_hi] - self._rng.exponential(size=only_hi.sum())
            x[none] = self._rng.normal(size=none.sum())
            return x.astype(self.dtype)

        def contains(self, x):
            x = np.asarray(x)
            return (x.shape == self.shape and np.can_cast(x.dtype, self.dtype)
                    and bool(np.all(x >= self.low)) and bool(np.all(x <= self.high)))

        __contains__ = contains

        def __repr__(self):
            return f"Box({self.low}, {self.high}, {self.shape}, {self.dtype})"

        def __eq__(self, other):
            return (isinstance(other, Box) and self.shape == other.shape and self.dtype == other.dtype
                    and np.array_equal(self.low, other.low) and np.array_equal(self.high, other.high))
