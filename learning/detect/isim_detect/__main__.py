"""Command line of isim_detect: train the balloon detector and export it, or evaluate it.

    build/venv/bin/python -m isim_detect train --data DIR [DIR ...] \
        --out MODEL.onnx [--epochs E] [--input-size W H] [--seed S] [--threads T] [--batch B]
        [--lr LR] [--crop W H] [--limit N]
    build/venv/bin/python -m isim_detect eval --data DIR \
        --model MODEL.onnx [--conf C] [--iou I]

(build/venv: the build tree's venv, cmake/Venv.cmake. Installed by `cmake --install`:
python3 -m isim_detect; installed by pip (learning/detect/pyproject.toml): also isim-detect.)

train writes MODEL.onnx (1 x 3 x H x W letterboxed RGB in [0, 1] -> 1 x N x 6: cx, cy, w, h in
input px, objectness, class score), MODEL.pt (the PyTorch state beside it) and MODEL.onnx.json
(val precision and recall at --conf 0.25 and IoU 0.5, AP@0.5, the training settings, the dataset
paths and sizes, training time). Several --data folders are mixed: their train splits are
concatenated (frames of one size), and the record holds the val metrics of all and of each
folder ("datasets"). eval re-loads MODEL.pt and prints the same metrics as JSON.
Bad arguments and missing or malformed files exit with status 2.
"""
import argparse
import dataclasses
import json
import os
import pathlib
import sys
import time


class UsageError(Exception):
    pass


def _parser():
    p = argparse.ArgumentParser(prog="python3 -m isim_detect", description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="command", required=True)
    t = sub.add_parser("train", help="train on DIR's train split, evaluate on val, export ONNX")
    t.add_argument("--data", required=True, nargs="+", metavar="DIR",
                   help="dataset folder(s) (interceptsim dataset); several are mixed, in this order")
    t.add_argument("--out", required=True, help="MODEL.onnx to write (MODEL.pt and MODEL.onnx.json beside it)")
    t.add_argument("--epochs", type=int, default=8)
    t.add_argument("--input-size", type=int, nargs=2, default=(512, 288), metavar=("W", "H"))
    t.add_argument("--crop", type=int, nargs=2, default=None, metavar=("W", "H"),
                   help="training crop (default 256 160, at most the input size)")
    t.add_argument("--seed", type=int, default=0)
    t.add_argument("--threads", type=int, default=2)
    t.add_argument("--batch", type=int, default=16)
    t.add_argument("--lr", type=float, default=3e-3)
    t.add_argument("--limit", type=int, default=None, help="use only the first N frames of each split of each folder")
    t.add_argument("--quiet", action="store_true", help="no per-epoch lines on stderr")
    e = sub.add_parser("eval", help="precision, recall and AP@0.5 on DIR's val split")
    e.add_argument("--data", required=True)
    e.add_argument("--model", required=True, help="MODEL.onnx (its MODEL.pt is loaded)")
    e.add_argument("--conf", type=float, default=0.25)
    e.add_argument("--iou", type=float, default=0.5)
    return p


def cmd_train(args):
    import torch
    from .data import concat_splits, load_split
    from .model import parameter_count
    from .train import TrainConfig, checkpoint_path, evaluate, export_onnx, save_checkpoint, train

    w, h = args.input_size
    crop = tuple(args.crop) if args.crop else (min(256, w), min(160, h))
    cfg = TrainConfig(input_size=(w, h), crop_size=crop, epochs=args.epochs, batch=args.batch, lr=args.lr,
                      seed=args.seed, threads=args.threads)
    try:
        cfg.validate()
    except ValueError as err:
        raise UsageError(str(err))
    if args.limit is not None and args.limit < 1:
        raise UsageError("--limit must be >= 1")
    torch.set_num_threads(cfg.threads)
    t0 = time.time()
    trs = [load_split(d, "train", w, h, args.limit) for d in args.data]
    vas = [load_split(d, "val", w, h, args.limit) for d in args.data]
    n_train = [len(t) for t in trs]
    tr, va = concat_splits(args.data, trs), concat_splits(args.data, vas)
    del trs
    t_load = time.time() - t0
    if not args.quiet:
        print(f"loaded {len(tr)} train and {len(va)} val frames in {t_load:.0f} s", file=sys.stderr, flush=True)
    model, history = train(tr, cfg, progress=not args.quiet)
    t_train = time.time() - t0 - t_load
    out = pathlib.Path(args.out)
    shape = export_onnx(model, out, cfg.input_size)
    save_checkpoint(model, cfg, checkpoint_path(out))
    metrics = evaluate(model, va)
    sources = [{"path": os.path.abspath(d), "train_images": n, "val_images": len(v),
                "val": metrics if len(vas) == 1 else evaluate(model, v)} for d, n, v in zip(args.data, n_train, vas)]
    report = {"model": str(out), "checkpoint": str(checkpoint_path(out)), "output_shape": list(shape),
              "parameters": parameter_count(model), "onnx_bytes": out.stat().st_size, "val": metrics,
              "dataset": os.path.abspath(args.data[0]) if len(args.data) == 1 else [s["path"] for s in sources],
              "datasets": sources, "image_size": list(tr.image_size),
              "train_images": len(tr), "train_boxes": int(sum(len(b) for b in tr.boxes)),
              "val_images": len(va), "settings": dataclasses.asdict(cfg), "history": history,
              "load_s": t_load, "train_s": t_train}
    out.with_name(out.name + ".json").write_text(json.dumps(report, indent=1) + "\n")
    print(json.dumps({k: report[k] for k in ("model", "output_shape", "parameters", "onnx_bytes", "train_s", "val")}))
    return 0


def cmd_eval(args):
    from .data import load_split
    from .train import checkpoint_path, evaluate, load_checkpoint

    pt = checkpoint_path(args.model)
    if not pt.is_file():
        raise UsageError(f"{pt}: checkpoint beside {args.model} not found")
    if not (0 <= args.conf <= 1 and 0 < args.iou <= 1):
        raise UsageError("--conf must be in [0, 1] and --iou in (0, 1]")
    try:
        model, (w, h) = load_checkpoint(pt)
    except Exception as err:  # torch.load of a foreign file raises pickle's, zipfile's, ... errors
        raise UsageError(f"{pt}: cannot load the checkpoint: {err}")
    va = load_split(args.data, "val", w, h)
    print(json.dumps(evaluate(model, va, args.conf, args.iou)))
    return 0


def main(argv=None):
    args = _parser().parse_args(argv)  # exits 2 on bad usage
    from .data import DataError
    try:
        return {"train": cmd_train, "eval": cmd_eval}[args.command](args)
    except (UsageError, DataError, FileNotFoundError) as err:
        print(f"isim_detect: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
