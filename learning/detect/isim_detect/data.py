"""The dataset `interceptsim dataset` writes, read into memory letterboxed:

    DIR/dataset.yaml            train: images/train, val: images/val, nc: 1, names: [balloon]
    DIR/images/SPLIT/NNNNNN.png 8-bit RGB frames, all the same size
    DIR/labels/SPLIT/NNNNNN.txt one "0 cx cy w h" line per balloon, normalised by the image size

A Split holds the letterboxed uint8 images (N x H x W x 3) and per image an (M, 4) float array
of boxes (cx, cy, w, h) in input pixels. Missing or malformed files raise DataError naming the
file (and line)."""
import dataclasses
import pathlib

import numpy as np
from PIL import Image

from .letterbox import Letterbox, letterbox


class DataError(ValueError):
    """Bad or missing dataset files (user input)."""


@dataclasses.dataclass
class Split:
    images: np.ndarray  # N x H x W x 3 uint8, letterboxed network inputs
    boxes: list         # N arrays (M, 4): cx, cy, w, h, input px
    files: list         # N image paths
    image_size: tuple   # (w_img, h_img) of the source frames, px
    lb: Letterbox       # the letterbox of every frame

    def __len__(self):
        return len(self.files)


def _split_dirs(root, split):
    """The images and labels folders of a split, from dataset.yaml when it names them."""
    img_rel = f"images/{split}"
    yaml_path = root / "dataset.yaml"
    if yaml_path.is_file():
        import yaml
        try:
            doc = yaml.safe_load(yaml_path.read_text()) or {}
        except yaml.YAMLError as e:
            raise DataError(f"{yaml_path}: not valid YAML: {e}")
        if not isinstance(doc, dict):
            raise DataError(f"{yaml_path}: expected a mapping")
        if doc.get("nc", 1) != 1:
            raise DataError(f"{yaml_path}: nc is {doc.get('nc')}, this detector has one class")
        img_rel = str(doc.get(split, img_rel))
    img_dir = root / img_rel
    parts = list(pathlib.PurePosixPath(img_rel).parts)
    if "images" not in parts:
        raise DataError(f"{yaml_path}: {split}: {img_rel} has no 'images' folder to map to 'labels'")
    parts[len(parts) - 1 - parts[::-1].index("images")] = "labels"
    return img_dir, root.joinpath(*parts)


def read_labels(path, w_img, h_img):
    """(M, 4) image-pixel boxes of one YOLO label file; DataError on a malformed line."""
    boxes = []
    for n, line in enumerate(pathlib.Path(path).read_text().splitlines(), 1):
        if not line.strip():
            continue
        f = line.split()
        try:
            cls, vals = int(f[0]), [float(v) for v in f[1:]]
        except (ValueError, IndexError):
            raise DataError(f"{path}:{n}: expected '0 cx cy w h', got {line!r}")
        if len(vals) != 4 or cls != 0:
            raise DataError(f"{path}:{n}: expected '0 cx cy w h', got {line!r}")
        if not all(0.0 <= v <= 1.0 for v in vals) or vals[2] <= 0 or vals[3] <= 0:
            raise DataError(f"{path}:{n}: cx, cy in [0, 1] and w, h in (0, 1] expected, got {line!r}")
        boxes.append([vals[0] * w_img, vals[1] * h_img, vals[2] * w_img, vals[3] * h_img])
    return np.asarray(boxes, dtype=np.float64).reshape(-1, 4)


def load_split(root, split, w_in, h_in, limit=None):
    """Reads DIR's split ('train' or 'val') letterboxed to w_in x h_in; limit: first N frames.
    Raises DataError when the folder is missing or empty, a label is missing or malformed, or
    frames differ in size."""
    root = pathlib.Path(root)
    img_dir, lbl_dir = _split_dirs(root, split)
    files = sorted(img_dir.glob("*.png")) if img_dir.is_dir() else []
    if not files:
        raise DataError(f"{img_dir}: no .png frames for the {split} split")
    files = files[:limit] if limit else files
    images, boxes, size, lb = None, [], None, None
    for i, f in enumerate(files):
        try:
            with Image.open(f) as im:
                rgb = np.asarray(im.convert("RGB"))
        except OSError as e:
            raise DataError(f"{f}: cannot read the image: {e}")
        if size is None:
            size = (rgb.shape[1], rgb.shape[0])
            images = np.empty((len(files), h_in, w_in, 3), dtype=np.uint8)
        elif (rgb.shape[1], rgb.shape[0]) != size:
            raise DataError(f"{f}: {rgb.shape[1]}x{rgb.shape[0]} px, the split's first frame is {size[0]}x{size[1]}")
        images[i], lb = letterbox(rgb, w_in, h_in)
        label = lbl_dir / (f.stem + ".txt")
        if not label.is_file():
            raise DataError(f"{label}: label file missing for {f}")
        boxes.append(lb.boxes_to_input(read_labels(label, *size)))
    return Split(images, boxes, [str(f) for f in files], size, lb)


def concat_splits(roots, parts):
    """The splits `parts` (read from the folders `roots`) as one, in that order. Every folder's
    frames must have the size of the first's, so that one letterbox maps them all; otherwise
    DataError names both folders and sizes."""
    if not parts:
        raise DataError("no dataset folder given")
    first = parts[0]
    for root, p in zip(roots[1:], parts[1:]):
        if p.image_size != first.image_size:
            raise DataError(f"{root}: frames are {p.image_size[0]}x{p.image_size[1]} px, "
                            f"{roots[0]}'s are {first.image_size[0]}x{first.image_size[1]}; "
                            "mixed datasets must have one frame size")
    if len(parts) == 1:
        return first
    return Split(np.concatenate([p.images for p in parts]), [b for p in parts for b in p.boxes],
                 [f for p in parts for f in p.files], first.image_size, first.lb)
