"""Label -> training target assignment on the stride-8 grid, and a numpy decode of the raw head
(the reference for the in-graph decode of model.DecodedDetector).

A box (cx, cy, w, h) in input px is assigned to the cell containing its centre and to the
horizontal and vertical neighbours nearer the centre (YOLOv5's rule), whose decoded offsets
(-0.5 .. 1.5 cells) can still reach it. Targets per cell: offset of the centre from the cell
corner in cells, log(size / 8) and objectness 1. Where boxes compete for a cell, a centre cell
beats a neighbour cell, then the smaller box wins."""
import numpy as np

from .model import LOG_SIZE_RANGE, STRIDE


def assign(boxes, grid_w, grid_h):
    """boxes: (M, 4) cx, cy, w, h in input px -> (obj (gh, gw) float32 in {0, 1},
    box (4, gh, gw) float32: dx, dy in cells and log(w / 8), log(h / 8), valid where obj is 1).
    Boxes whose centre lies outside the grid are ignored."""
    obj = np.zeros((grid_h, grid_w), dtype=np.float32)
    tgt = np.zeros((4, grid_h, grid_w), dtype=np.float32)
    boxes = np.asarray(boxes, dtype=np.float64).reshape(-1, 4)
    order = np.argsort(-(boxes[:, 2] * boxes[:, 3]), kind="stable")  # large first: small ones overwrite
    lim = LOG_SIZE_RANGE - 1e-3
    for centre_pass in (False, True):
        for k in order:
            cx, cy, w, h = boxes[k]
            gx, gy = cx / STRIDE, cy / STRIDE
            i, j = int(np.floor(gx)), int(np.floor(gy))
            if not (0 <= i < grid_w and 0 <= j < grid_h) or w <= 0 or h <= 0:
                continue
            if centre_pass:
                cells = [(i, j)]
            else:
                ni = i - 1 if gx - i < 0.5 else i + 1
                nj = j - 1 if gy - j < 0.5 else j + 1
                cells = [(c, r) for c, r in ((ni, j), (i, nj)) if 0 <= c < grid_w and 0 <= r < grid_h]
            for c, r in cells:
                obj[r, c] = 1.0
                tgt[:, r, c] = (gx - c, gy - r, np.clip(np.log(w / STRIDE), -lim, lim),
                                np.clip(np.log(h / STRIDE), -lim, lim))
    return obj, tgt


def _sigmoid(x):
    return 1.0 / (1.0 + np.exp(-x))


def head_to_offsets(raw):
    """Raw head (..., 4+) -> decoded (dx, dy, log w/8, log h/8) per cell, numpy; the inverse of
    the targets' parametrisation."""
    s = _sigmoid(np.asarray(raw, dtype=np.float64))
    return np.stack([2 * s[..., 0] - 0.5, 2 * s[..., 1] - 0.5,
                     LOG_SIZE_RANGE * (2 * s[..., 2] - 1), LOG_SIZE_RANGE * (2 * s[..., 3] - 1)], -1)


def decode_numpy(raw):
    """Raw head 5 x gh x gw (numpy) -> N x 6 detections (cx, cy, w, h in input px, objectness,
    class score 1), cells in row-major order: the decode DecodedDetector does in the graph."""
    raw = np.asarray(raw, dtype=np.float64)
    _, gh, gw = raw.shape
    t = raw.reshape(5, gh * gw).T
    j, i = np.divmod(np.arange(gh * gw), gw)
    off = head_to_offsets(t)
    out = np.empty((gh * gw, 6))
    out[:, 0] = (off[:, 0] + i) * STRIDE
    out[:, 1] = (off[:, 1] + j) * STRIDE
    out[:, 2:4] = np.exp(off[:, 2:4]) * STRIDE
    out[:, 4] = _sigmoid(t[:, 4])
    out[:, 5] = 1.0
    return out


def targets_to_raw(obj, tgt, off_logit=-12.0):
    """The raw head that decodes exactly to assigned targets (inverse sigmoid of each target;
    objectness logit +12 / off_logit); for tests of the assignment round trip."""
    def logit(p):
        p = np.clip(p, 1e-9, 1 - 1e-9)
        return np.log(p / (1 - p))
    raw = np.zeros((5,) + obj.shape)
    raw[0] = logit((tgt[0] + 0.5) / 2)
    raw[1] = logit((tgt[1] + 0.5) / 2)
    raw[2] = logit((tgt[2] / LOG_SIZE_RANGE + 1) / 2)
    raw[3] = logit((tgt[3] / LOG_SIZE_RANGE + 1) / 2)
    raw[4] = np.where(obj > 0, 12.0, off_logit)
    return raw
