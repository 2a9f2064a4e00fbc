"""Campaign statistics recomputed from runs.csv, with the definitions that
campaign/src/campaign_summary.cpp and campaign/src/statistics.cpp uses for summary.json (so the two can be cross-checked).

  is_run_error  -- campaign_summary.cpp IsRunError: run_error, integrator_failure, non_finite_state
                   (the harness could not evaluate the run: not a miss, left out of the success
                   rate and the statistics; policy_error is the policy's failure, a valid miss)
  quantile      -- linear interpolation between order statistics at q (n - 1)
  wilson        -- Wilson score interval, z = 1.959963984540054 (95 %)
  describe      -- {mean, median, p95, max} of the finite values, None when there are none
"""

import math

import numpy as np

Z95 = 1.959963984540054

# Terminations that are run errors (campaign_summary.cpp IsRunError).
RUN_ERROR_TERMINATIONS = ("run_error", "integrator_failure", "non_finite_state")


def is_run_error(termination):
    """True for a run the harness could not evaluate (its termination is a run error)."""
    return termination in RUN_ERROR_TERMINATIONS


def quantile(values, q):
    """campaign_summary.cpp Quantile: sorted v, pos = q (n - 1), v[i] (1 - f) + v[i + 1] f."""
    v = np.sort(np.asarray(values, dtype=float))
    if v.size == 0:
        return None
    pos = q * (v.size - 1)
    i = int(math.floor(pos))
    f = pos - i
    return float(v[i] * (1 - f) + v[i + 1] * f) if i + 1 < v.size else float(v[i])


def wilson(k, n, z=Z95):
    """Wilson score interval (lo, hi) of k successes in n trials, clipped to [0, 1]."""
    if n == 0:
        return 0.0, 1.0
    p = k / n
    den = 1 + z * z / n
    centre = (p + z * z / (2.0 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4.0 * n * n)) / den
    return max(0.0, centre - half), min(1.0, centre + half)


def describe(values):
    """{mean, median, p95, max, count} of the finite entries of `values`."""
    v = np.asarray([x for x in values if x is not None and math.isfinite(x)], dtype=float)
    if v.size == 0:
        return {"mean": None, "median": None, "p95": None, "max": None, "count": 0}
    return {"mean": float(v.mean()), "median": quantile(v, 0.5), "p95": quantile(v, 0.95),
            "max": float(v.max()), "count": int(v.size)}


def close(a, b, rel=1e-9, abs_tol=1e-12):
    """Equality of two summary numbers (None matches None only)."""
    if a is None or b is None:
        return a is None and b is None
    return math.isclose(float(a), float(b), rel_tol=rel, abs_tol=abs_tol)
