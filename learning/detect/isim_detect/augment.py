"""Training augmentation of letterboxed frames, drawn from a numpy Generator passed in:
a random scale (zoom) and crop to the training crop size, biased towards crops holding a
balloon, horizontal flip, brightness and contrast jitter. Boxes are (cx, cy, w, h) in px."""
import dataclasses

import numpy as np

from .letterbox import PAD_VALUE, resize_bilinear


@dataclasses.dataclass(frozen=True)
class AugmentConfig:
    scale_range: tuple = (0.7, 1.4)       # zoom factor, crop px per source px
    balloon_crop_prob: float = 0.7        # crop placed around a random balloon when the frame has one
    flip_prob: float = 0.5
    brightness: float = 0.08              # additive shift, +- fraction of full scale
    contrast: float = 0.15                # gain 1 +- contrast
    min_visible: float = 0.3              # keep a cropped box holding at least this area fraction

    def validate(self):
        lo, hi = self.scale_range
        if not (0 < lo <= hi) or not all(0 <= p <= 1 for p in (self.balloon_crop_prob, self.flip_prob,
                                                                self.min_visible)):
            raise ValueError(f"AugmentConfig: bad values {self}")


def clip_boxes(boxes, w, h, min_visible):
    """Clips (M, 4) boxes to the w x h frame; drops those keeping less than min_visible of their
    area or less than 0.5 px in width or height."""
    b = np.asarray(boxes, dtype=np.float64).reshape(-1, 4)
    x0 = np.clip(b[:, 0] - b[:, 2] / 2, 0, w)
    x1 = np.clip(b[:, 0] + b[:, 2] / 2, 0, w)
    y0 = np.clip(b[:, 1] - b[:, 3] / 2, 0, h)
    y1 = np.clip(b[:, 1] + b[:, 3] / 2, 0, h)
    cw, ch = x1 - x0, y1 - y0
    keep = (cw >= 0.5) & (ch >= 0.5) & (cw * ch >= min_visible * b[:, 2] * b[:, 3])
    return np.stack([(x0 + x1) / 2, (y0 + y1) / 2, cw, ch], 1)[keep]


def augment(img, boxes, crop_w, crop_h, cfg, rng):
    """One training sample: (crop_h x crop_w x 3 uint8, (M, 4) boxes in crop px)."""
    h, w = img.shape[:2]
    lo, hi = cfg.scale_range
    s = float(np.exp(rng.uniform(np.log(lo), np.log(hi))))
    win_w, win_h = crop_w / s, crop_h / s  # source window, px
    boxes = np.asarray(boxes, dtype=np.float64).reshape(-1, 4)
    if len(boxes) and rng.uniform() < cfg.balloon_crop_prob:
        cx, cy = boxes[rng.integers(len(boxes)), :2]
        x0 = cx - rng.uniform(0.1, 0.9) * win_w
        y0 = cy - rng.uniform(0.1, 0.9) * win_h
    else:
        x0 = rng.uniform(min(0.0, w - win_w), max(0.0, w - win_w))
        y0 = rng.uniform(min(0.0, h - win_h), max(0.0, h - win_h))
    # Integer source window (padded where it leaves the frame), resized to the crop
    ix0, iy0 = int(np.floor(x0)), int(np.floor(y0))
    iw, ih = max(1, int(round(win_w))), max(1, int(round(win_h)))
    src = np.full((ih, iw, 3), PAD_VALUE, dtype=np.uint8)
    sx0, sy0 = max(ix0, 0), max(iy0, 0)
    sx1, sy1 = min(ix0 + iw, w), min(iy0 + ih, h)
    if sx1 > sx0 and sy1 > sy0:
        src[sy0 - iy0:sy1 - iy0, sx0 - ix0:sx1 - ix0] = img[sy0:sy1, sx0:sx1]
    out = resize_bilinear(src, crop_w, crop_h)
    kx, ky = crop_w / iw, crop_h / ih
    b = np.stack([(boxes[:, 0] - ix0) * kx, (boxes[:, 1] - iy0) * ky, boxes[:, 2] * kx, boxes[:, 3] * ky], 1)
    b = clip_boxes(b, crop_w, crop_h, cfg.min_visible)
    if rng.uniform() < cfg.flip_prob:
        out = out[:, ::-1]
        b[:, 0] = crop_w - b[:, 0]
    gain = 1.0 + rng.uniform(-cfg.contrast, cfg.contrast)
    shift = 255.0 * rng.uniform(-cfg.brightness, cfg.brightness)
    mean = out.mean()
    out = np.clip((out.astype(np.float32) - mean) * gain + mean + shift + 0.5, 0, 255).astype(np.uint8)
    return np.ascontiguousarray(out), b
