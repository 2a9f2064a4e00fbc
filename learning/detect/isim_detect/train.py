"""Training, evaluation and export of the detector.

train(split, cfg) trains a Detector on a letterboxed Split (data.load_split) with AdamW and a
warm-up + cosine learning rate, on augmented crops (augment.py) drawn from a numpy Generator
seeded with cfg.seed; torch is seeded with it too and runs on cfg.threads threads, so the same
data, settings and thread count give the same weights. evaluate() runs the model over a split
and returns metrics.detection_metrics (boxes in input px). export_onnx() writes the
DecodedDetector at batch 1 (opset 12, fixed shapes); save_checkpoint()/load_checkpoint() keep
the PyTorch state beside it."""
import dataclasses
import math
import os
import pathlib
import sys
import tempfile
import time

import numpy as np
import torch

from .augment import AugmentConfig, augment
from .loss import detection_loss
from .metrics import detection_metrics, nms
from .model import STRIDE, DecodedDetector, Detector, ModelConfig
from .targets import assign, decode_numpy

OPSET = 12


@dataclasses.dataclass(frozen=True)
class TrainConfig:
    input_size: tuple = (512, 288)  # network input W x H, px (multiples of 32)
    crop_size: tuple = (256, 160)   # training crop W x H, px (multiples of 32, <= input)
    epochs: int = 8                 # passes over the training frames (one crop per frame each)
    batch: int = 16
    lr: float = 3e-3                # peak AdamW learning rate
    weight_decay: float = 5e-4
    warmup_steps: int = 100
    box_weight: float = 5.0
    seed: int = 0
    threads: int = 2                # torch intra-op threads
    model: ModelConfig = ModelConfig()
    augment: AugmentConfig = AugmentConfig()

    def validate(self):
        """Raises ValueError naming the bad setting."""
        (w, h), (cw, ch) = self.input_size, self.crop_size
        for name, v in (("input width", w), ("input height", h), ("crop width", cw), ("crop height", ch)):
            if v <= 0 or v % 32:
                raise ValueError(f"{name} {v}: must be a positive multiple of 32")
        if cw > w or ch > h:
            raise ValueError(f"crop {cw}x{ch} is larger than the input {w}x{h}")
        if self.epochs < 1 or self.batch < 1 or self.threads < 1 or self.warmup_steps < 0:
            raise ValueError("epochs, batch and threads must be >= 1, warmup_steps >= 0")
        if not (self.lr > 0 and self.weight_decay >= 0 and self.box_weight >= 0) or self.seed < 0:
            raise ValueError("lr must be > 0, weight_decay, box_weight and seed >= 0")
        self.model.validate()
        self.augment.validate()


def to_tensor(images_u8):
    """N x H x W x 3 uint8 -> N x 3 x H x W float in [0, 1]."""
    return torch.from_numpy(np.ascontiguousarray(images_u8)).permute(0, 3, 1, 2).float().div_(255.0)


def _batch(split, idx, cfg, rng):
    cw, ch = cfg.crop_size
    imgs = np.empty((len(idx), ch, cw, 3), dtype=np.uint8)
    obj = np.empty((len(idx), ch // STRIDE, cw // STRIDE), dtype=np.float32)
    tgt = np.empty((len(idx), 4, ch // STRIDE, cw // STRIDE), dtype=np.float32)
    for n, k in enumerate(idx):
        imgs[n], boxes = augment(split.images[k], split.boxes[k], cw, ch, cfg.augment, rng)
        obj[n], tgt[n] = assign(boxes, cw // STRIDE, ch // STRIDE)
    return to_tensor(imgs), torch.from_numpy(obj), torch.from_numpy(tgt)


def _lr_at(step, total, cfg):
    if step < cfg.warmup_steps:
        return cfg.lr * (step + 1) / cfg.warmup_steps
    p = (step - cfg.warmup_steps) / max(1, total - cfg.warmup_steps)
    return cfg.lr * (0.05 + 0.95 * 0.5 * (1 + math.cos(math.pi * min(1.0, p))))


def train(split, cfg, progress=True, steps=None):
    """Trains a new Detector; returns (model in eval mode, history: one dict per epoch with
    loss, obj, box means and wall_s). steps: stop after this many optimiser steps instead of
    cfg.epochs (for short tests). Raises ValueError for a bad cfg or an empty split."""
    cfg.validate()
    if len(split) == 0:
        raise ValueError("training split is empty")
    torch.manual_seed(cfg.seed)
    torch.set_num_threads(cfg.threads)
    rng = np.random.default_rng(cfg.seed)
    model = Detector(cfg.model)
    opt = torch.optim.AdamW(model.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
    per_epoch = math.ceil(len(split) / cfg.batch)
    total = steps if steps is not None else cfg.epochs * per_epoch
    history, step, t0 = [], 0, time.time()
    model.train()
    while step < total:
        order = rng.permutation(len(split))
        sums = np.zeros(3)
        n = 0
        for b in range(per_epoch):
            if step >= total:
                break
            x, obj, tgt = _batch(split, order[b * cfg.batch:(b + 1) * cfg.batch], cfg, rng)
            for g in opt.param_groups:
                g["lr"] = _lr_at(step, total, cfg)
            loss, l_obj, l_box = detection_loss(model(x), obj, tgt, cfg.box_weight)
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
            sums += (loss.item(), l_obj.item(), l_box.item())
            n += 1
            step += 1
        history.append({"epoch": len(history) + 1, "steps": step, "loss": sums[0] / n, "obj": sums[1] / n,
                        "box": sums[2] / n, "wall_s": time.time() - t0})
        if progress:
            h = history[-1]
            print(f"epoch {h['epoch']}: loss {h['loss']:.4f} (obj {h['obj']:.4f}, box {h['box']:.4f}), "
                  f"{h['steps']} steps, {h['wall_s']:.0f} s", file=sys.stderr, flush=True)
    return model.eval(), history


def predict(model, images_u8, conf_min=0.001, iou_nms=0.45, batch=16):
    """Per image (boxes (K, 4) cx, cy, w, h in input px, scores (K,)) after NMS."""
    model.eval()
    out = []
    with torch.no_grad():
        for s in range(0, len(images_u8), batch):
            raw = model(to_tensor(images_u8[s:s + batch])).numpy()
            for r in raw:
                det = decode_numpy(r)
                score = det[:, 4] * det[:, 5]
                det, score = det[score >= conf_min], score[score >= conf_min]
                keep = nms(det[:, :4], score, iou_nms)
                out.append((det[keep, :4], score[keep]))
    return out


def evaluate(model, split, conf_threshold=0.25, iou_threshold=0.5):
    """detection_metrics of the model over a split, plus the frame count."""
    preds = predict(model, split.images)
    m = detection_metrics([(d, s, g) for (d, s), g in zip(preds, split.boxes)], conf_threshold, iou_threshold)
    m["images"] = len(split)
    return m


def _atomic_target(path):
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name + ".", suffix=".tmp")
    os.close(fd)
    os.chmod(tmp, 0o644)  # mkstemp's 0600 would hide the model from the other users of the tree
    return path, pathlib.Path(tmp)


def export_onnx(model, path, input_size):
    """Writes the DecodedDetector of model for a fixed 1 x 3 x H x W input (input_size = (W, H))
    to path (atomically); input 'images', output 'output' [1, N, 6]. Returns the output shape
    traced from the torch module."""
    w, h = input_size
    dec = DecodedDetector(model, w, h).eval()
    dummy = torch.zeros(1, 3, h, w)
    with torch.no_grad():
        shape = tuple(dec(dummy).shape)
    path, tmp = _atomic_target(path)
    try:
        torch.onnx.export(dec, dummy, str(tmp), opset_version=OPSET, input_names=["images"],
                          output_names=["output"], do_constant_folding=True, training=torch.onnx.TrainingMode.EVAL)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return shape


def checkpoint_path(onnx_path):
    """The PyTorch state dict kept beside MODEL.onnx: MODEL.pt."""
    return pathlib.Path(onnx_path).with_suffix(".pt")


def save_checkpoint(model, cfg, path):
    path, tmp = _atomic_target(path)
    torch.save({"state_dict": model.state_dict(), "model_config": dataclasses.asdict(cfg.model),
                "train_config": dataclasses.asdict(cfg)}, tmp)
    os.replace(tmp, path)


def load_checkpoint(path):
    """(Detector in eval mode, input size (W, H)) from a save_checkpoint file; raises
    FileNotFoundError or ValueError for a missing or foreign file."""
    saved = torch.load(path)
    if not isinstance(saved, dict) or "state_dict" not in saved or "model_config" not in saved:
        raise ValueError(f"{path}: not an isim_detect checkpoint")
    mc = saved["model_config"]
    model = Detector(ModelConfig(tuple(mc["widths"]), tuple(mc["neck"])))
    model.load_state_dict(saved["state_dict"])
    return model.eval(), tuple(saved["train_config"]["input_size"])

