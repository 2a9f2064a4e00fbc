"""The dataset reader: YOLO labels land in input pixels through the letterbox; malformed or
missing files are reported with their path (and line)."""
import numpy as np
import pytest

import synthetic
from isim_detect.data import DataError, load_split


def test_labels_are_mapped_through_the_letterbox(tmp_path):
    root = synthetic.write_dataset(tmp_path / "d", 4, 2, (640, 360), seed=2, balloon_prob=1.0, outside_prob=0.0)
    split = load_split(root, "train", 512, 288)
    assert split.images.shape == (4, 288, 512, 3) and split.image_size == (640, 360)
    first = (root / "labels" / "train" / "000000.txt").read_text().split()
    cx, cy, w, h = map(float, first[1:5])
    np.testing.assert_allclose(split.boxes[0][0], [cx * 512, cy * 288, w * 512, h * 288], rtol=1e-9)


def test_malformed_label_names_file_and_line(tmp_path):
    root = synthetic.write_dataset(tmp_path / "d", 2, 1, (64, 64), seed=2)
    (root / "labels" / "val" / "000002.txt").write_text("0 0.5 0.5 0.1 0.1\n0 0.5 1.7 0.1 0.1\n")
    with pytest.raises(DataError, match=r"000002.txt:2: .*\[0, 1\]"):
        load_split(root, "val", 64, 64)


def test_missing_label_and_foreign_class_count_are_rejected(tmp_path):
    root = synthetic.write_dataset(tmp_path / "d", 2, 1, (64, 64), seed=2)
    (root / "labels" / "train" / "000001.txt").unlink()
    with pytest.raises(DataError, match="label file missing"):
        load_split(root, "train", 64, 64)
    (root / "dataset.yaml").write_text("train: images/train\nval: images/val\nnc: 3\n")
    with pytest.raises(DataError, match="nc is 3"):
        load_split(root, "val", 64, 64)


def test_mixed_folders_are_concatenated_in_order_and_must_share_a_frame_size(tmp_path):
    from isim_detect.data import concat_splits
    a = synthetic.write_dataset(tmp_path / "a", 3, 1, (640, 360), seed=3, balloon_prob=1.0, outside_prob=0.0)
    b = synthetic.write_dataset(tmp_path / "b", 2, 1, (640, 360), seed=4, balloon_prob=1.0, outside_prob=0.0)
    sa, sb = load_split(a, "train", 512, 288), load_split(b, "train", 512, 288)
    mixed = concat_splits([a, b], [sa, sb])
    assert len(mixed) == 5 and mixed.files == sa.files + sb.files
    np.testing.assert_array_equal(mixed.images[:3], sa.images)
    np.testing.assert_array_equal(mixed.images[3:], sb.images)
    for got, want in zip(mixed.boxes, sa.boxes + sb.boxes):
        np.testing.assert_array_equal(got, want)
    c = synthetic.write_dataset(tmp_path / "c", 2, 1, (320, 240), seed=5)
    with pytest.raises(DataError, match=r"c: frames are 320x240 px, .*a's are 640x360"):
        concat_splits([a, c], [sa, load_split(c, "train", 512, 288)])
