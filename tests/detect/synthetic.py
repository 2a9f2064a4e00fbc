"""A small synthetic stand-in for `interceptsim dataset`, in its exact format: sky-to-ground
gradient frames with random-coloured rectangles (some reddish), and red shaded discs (balloons)
of a given diameter range, some partly outside the frame; frames with no balloon. Labels are the
visible part of each disc's box. Also runnable:
    /usr/bin/python3 tests/detect/synthetic.py OUT_DIR --train 2400 --val 600 [--size 640 360]"""
import argparse
import csv
import pathlib

import numpy as np
from PIL import Image


def _background(w, h, rng):
    horizon = int(h * rng.uniform(0.35, 0.75))
    sky_top, sky_low = rng.uniform([60, 110, 170], [120, 170, 230]), rng.uniform([150, 180, 210], [210, 225, 245])
    ground_near, ground_far = rng.uniform([30, 70, 20], [80, 130, 60]), rng.uniform([70, 110, 50], [120, 160, 90])
    img = np.empty((h, w, 3), dtype=np.float64)
    t = np.linspace(0, 1, horizon)[:, None]
    img[:horizon] = (sky_top * (1 - t) + sky_low * t)[:, None, :]
    t = np.linspace(0, 1, h - horizon)[:, None]
    img[horizon:] = (ground_far * (1 - t) + ground_near * t)[:, None, :]
    # Rectangles: trees, poles, buildings, reddish distractors
    for _ in range(rng.integers(0, 7)):
        rw, rh = int(rng.uniform(2, w / 5)), int(rng.uniform(2, h / 3))
        x0, y0 = int(rng.uniform(-rw / 2, w)), int(rng.uniform(h * 0.2, h))
        colour = rng.uniform([150, 40, 30], [230, 110, 90]) if rng.uniform() < 0.25 else rng.uniform(20, 200, 3)
        img[max(y0 - rh, 0):max(y0, 0), max(x0, 0):max(x0 + rw, 0)] = colour
    return img


def _disc(img, cx, cy, d, rng):
    """Draws an anti-aliased shaded red disc; returns its visible box (cx, cy, w, h) or None."""
    h, w = img.shape[:2]
    r = d / 2
    x0, x1 = max(int(np.floor(cx - r - 1)), 0), min(int(np.ceil(cx + r + 1)), w)
    y0, y1 = max(int(np.floor(cy - r - 1)), 0), min(int(np.ceil(cy + r + 1)), h)
    if x1 <= x0 or y1 <= y0:
        return None
    yy, xx = np.mgrid[y0:y1, x0:x1] + 0.5
    dist = np.hypot(xx - cx, yy - cy)
    cover = np.clip(r + 0.5 - dist, 0, 1)[..., None] if d >= 1 else np.clip(d - dist, 0, 1)[..., None] * d
    light = 1 - 0.45 * np.clip(((xx - cx) + (yy - cy)) / max(r, 0.5) / 2 + 0.5, 0, 1)
    base = rng.uniform([185, 10, 10], [235, 45, 40])
    img[y0:y1, x0:x1] = img[y0:y1, x0:x1] * (1 - cover) + (base * light[..., None]) * cover
    bx0, bx1 = max(cx - r, 0.0), min(cx + r, float(w))
    by0, by1 = max(cy - r, 0.0), min(cy + r, float(h))
    if bx1 - bx0 < 0.5 or by1 - by0 < 0.5:
        return None
    return ((bx0 + bx1) / 2, (by0 + by1) / 2, bx1 - bx0, by1 - by0)


def frame(w, h, rng, diameter_px=(1.0, 80.0), balloon_prob=0.85, max_balloons=2, outside_prob=0.15):
    """One (H x W x 3 uint8 image, list of visible boxes in px, nominal diameter or 0)."""
    img = _background(w, h, rng)
    boxes, diameter = [], 0.0
    if rng.uniform() < balloon_prob:
        for _ in range(rng.integers(1, max_balloons + 1)):
            lo, hi = diameter_px
            d = float(np.exp(rng.uniform(np.log(lo), np.log(hi))))
            if rng.uniform() < outside_prob:  # centre near an edge: partly outside
                cx, cy = (rng.choice([0.0, w]) + rng.uniform(-d / 3, d / 3), rng.uniform(0, h)) \
                    if rng.uniform() < 0.5 else (rng.uniform(0, w), rng.choice([0.0, h]) + rng.uniform(-d / 3, d / 3))
            else:
                cx, cy = rng.uniform(d / 2, w - d / 2), rng.uniform(d / 2, h - d / 2)
            box = _disc(img, cx, cy, d, rng)
            if box is not None:
                boxes.append(box)
                diameter = max(diameter, d)
    img += rng.normal(0, 2.0, img.shape)  # sensor noise
    return np.clip(img + 0.5, 0, 255).astype(np.uint8), boxes, diameter


def write_dataset(root, n_train, n_val, size=(640, 360), seed=0, **frame_kw):
    """Writes the dataset format of `interceptsim dataset` to root; returns root."""
    root = pathlib.Path(root)
    rng = np.random.default_rng(seed)
    w, h = size
    rows = []
    for split, n in (("train", n_train), ("val", n_val)):
        (root / "images" / split).mkdir(parents=True, exist_ok=True)
        (root / "labels" / split).mkdir(parents=True, exist_ok=True)
        for _ in range(n):
            idx = len(rows)
            img, boxes, d = frame(w, h, rng, **frame_kw)
            name = f"{idx:06d}"
            Image.fromarray(img).save(root / "images" / split / f"{name}.png")
            (root / "labels" / split / f"{name}.txt").write_text(
                "".join(f"0 {cx / w:.6f} {cy / h:.6f} {bw / w:.6f} {bh / h:.6f}\n" for cx, cy, bw, bh in boxes))
            rows.append((idx, split, f"images/{split}/{name}.png", int(bool(boxes)), f"{d:.3f}"))
    (root / "dataset.yaml").write_text(f"path: {root.resolve()}\ntrain: images/train\nval: images/val\n"
                                       "nc: 1\nnames: [balloon]\n")
    with open(root / "frames.csv", "w", newline="") as f:
        wr = csv.writer(f)
        wr.writerow(["index", "split", "file", "balloon_visible", "diameter_px"])
        wr.writerows(rows)
    return root


if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("out")
    p.add_argument("--train", type=int, default=2400)
    p.add_argument("--val", type=int, default=600)
    p.add_argument("--size", type=int, nargs=2, default=(640, 360))
    p.add_argument("--seed", type=int, default=0)
    a = p.parse_args()
    write_dataset(a.out, a.train, a.val, tuple(a.size), a.seed)
