"""Metrics of a held-out learning curve: a list of {"steps": environment steps, "success": held-out
success rate} in increasing steps, the first at step 0 (the initial policy).

- first_touch(curve, level): the steps of the first evaluation at or above `level` (it may fall
  back below later), None if none is.
- stays_from(curve, level): the steps from which every evaluation is at or above `level`, to the
  curve's end; None if the last evaluation is below it.
- dip(curve): the worst success after the start (evaluations after step 0) and its steps (the
  first such evaluation on a tie); (None, None) for a curve with only its start.
- auc(curve): the area under success over steps by the trapezoid rule, divided by the steps
  spanned: the curve's mean success level in [0, 1] (1 for a policy at 1.0 throughout). None for
  a curve of one point.
"""


def _checked(curve):
    steps = [r["steps"] for r in curve]
    if not curve:
        raise ValueError("an empty curve")
    if any(b <= a for a, b in zip(steps, steps[1:])):
        raise ValueError("curve steps must increase")
    return curve


def first_touch(curve, level):
    for r in _checked(curve):
        if r["success"] >= level:
            return r["steps"]
    return None


def stays_from(curve, level):
    curve = _checked(curve)
    start = None
    for r in curve:
        if r["success"] >= level:
            if start is None:
                start = r["steps"]
        else:
            start = None
    return start


def dip(curve):
    after = [r for r in _checked(curve)[1:]]
    if not after:
        return None, None
    worst = min(after, key=lambda r: r["success"])  # min keeps the first of equal ones
    return worst["success"], worst["steps"]


def auc(curve):
    curve = _checked(curve)
    if len(curve) < 2:
        return None
    area = sum((b["steps"] - a["steps"]) * (a["success"] + b["success"]) / 2 for a, b in zip(curve, curve[1:]))
    return area / (curve[-1]["steps"] - curve[0]["steps"])
