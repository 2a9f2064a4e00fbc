"""The exported ONNX graph: [1, N, 6] output, only operators OpenCV 4.6 reads, small, and
byte-identical for the same seed; the CLI writes the model, checkpoint and metrics files and
exits 2 on bad input."""
import dataclasses
import json
import os
import subprocess
import sys

import pytest

import onnx_wire
import synthetic
from conftest import SMALL
from isim_detect.data import load_split
from isim_detect.model import DecodedDetector, Detector, parameter_count
from isim_detect.train import TrainConfig, export_onnx, train

SHORT = TrainConfig(input_size=SMALL, crop_size=(96, 64), batch=4, warmup_steps=5, threads=1)
CV_DNN_OPS = {"Constant", "Conv", "Relu", "LeakyRelu", "Sigmoid", "Mul", "Add", "Sub", "Div", "MaxPool", "Resize",
              "Upsample", "Concat", "Reshape", "Transpose", "Exp", "Slice", "BatchNormalization"}


@pytest.fixture(scope="module")
def train_split(easy_data):
    return load_split(easy_data, "train", *SMALL, limit=16)


def _trained_onnx(split, path, seed):
    model, _ = train(split, dataclasses.replace(SHORT, seed=seed), progress=False, steps=6)
    return export_onnx(model, path, SMALL)


def test_export_has_yolo_layout_and_cv_dnn_operators(train_split, tmp_path):
    path = tmp_path / "m.onnx"
    shape = _trained_onnx(train_split, path, 0)
    n = (SMALL[0] // 8) * (SMALL[1] // 8)
    assert shape == (1, n, 6)
    info = onnx_wire.summary(path)
    assert info["outputs"] == [("output", [1, n, 6])]
    assert set(info["ops"]) <= CV_DNN_OPS, set(info["ops"]) - CV_DNN_OPS
    assert "BatchNormalization" not in info["ops"]  # folded into the convolutions
    assert info["opsets"] == [12]


def test_default_model_is_compact():
    det = Detector()
    assert parameter_count(det) < 1_000_000
    assert DecodedDetector(det, 512, 288).n == 64 * 36


def test_export_is_deterministic_for_a_seed(train_split, tmp_path):
    for name, seed in (("a", 3), ("b", 3), ("c", 4)):
        _trained_onnx(train_split, tmp_path / f"{name}.onnx", seed)
    a, b, c = ((tmp_path / f"{n}.onnx").read_bytes() for n in "abc")
    assert a == b
    assert a != c
    assert len(a) < 4 * 2**20


def _cli(*args):
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    return subprocess.run([sys.executable, "-m", "isim_detect", *args], env=env, capture_output=True, text=True)


def test_cli_trains_exports_and_evaluates(easy_data, tmp_path):
    out = tmp_path / "det.onnx"
    r = _cli("train", "--data", str(easy_data), "--out", str(out), "--epochs", "1", "--input-size", *map(str, SMALL),
             "--crop", "96", "64", "--threads", "1", "--limit", "16", "--quiet")
    assert r.returncode == 0, r.stderr
    report = json.loads((tmp_path / "det.onnx.json").read_text())
    assert out.is_file() and (tmp_path / "det.pt").is_file()
    assert report["output_shape"] == [1, 240, 6] and report["train_images"] == 16 and report["val_images"] == 16
    assert report["settings"]["input_size"] == list(SMALL) and report["dataset"] == str(easy_data)
    for key in ("precision", "recall", "ap50"):
        assert 0.0 <= report["val"][key] <= 1.0
    r = _cli("eval", "--data", str(easy_data), "--model", str(out))
    assert r.returncode == 0, r.stderr
    ev = json.loads(r.stdout)
    assert ev["images"] == 32 and ev["ground_truth"] > 0


def test_cli_mixes_several_folders_and_records_each(easy_data, tmp_path):
    other = synthetic.write_dataset(tmp_path / "other", 8, 6, SMALL, seed=9, diameter_px=(12.0, 36.0))
    out = tmp_path / "mix.onnx"
    r = _cli("train", "--data", str(easy_data), str(other), "--out", str(out), "--epochs", "1",
             "--input-size", *map(str, SMALL), "--crop", "96", "64", "--threads", "1", "--limit", "10", "--quiet")
    assert r.returncode == 0, r.stderr
    report = json.loads((tmp_path / "mix.onnx.json").read_text())
    assert report["train_images"] == 10 + 8 and report["val_images"] == 10 + 6
    assert report["dataset"] == [str(easy_data), str(other)]
    assert [(d["path"], d["train_images"], d["val_images"]) for d in report["datasets"]] == \
        [(str(easy_data), 10, 10), (str(other), 8, 6)]
    # The whole val set's counts are the sum of the folders' (the same model, the same threshold)
    for key in ("ground_truth", "true_positives", "false_positives", "images"):
        assert report["val"][key] == sum(d["val"][key] for d in report["datasets"])
    wrong = synthetic.write_dataset(tmp_path / "wrong", 2, 2, (192, 96), seed=9)
    r = _cli("train", "--data", str(easy_data), str(wrong), "--out", str(tmp_path / "x.onnx"), "--epochs", "1",
             "--input-size", *map(str, SMALL), "--threads", "1", "--quiet")
    assert r.returncode == 2 and "one frame size" in r.stderr and not (tmp_path / "x.onnx").exists()


def test_cli_rejects_bad_input_with_status_2(easy_data, tmp_path):
    bad_size = _cli("train", "--data", str(easy_data), "--out", str(tmp_path / "x.onnx"), "--input-size", "100", "96")
    assert bad_size.returncode == 2 and "multiple of 32" in bad_size.stderr
    no_data = _cli("train", "--data", str(tmp_path / "missing"), "--out", str(tmp_path / "x.onnx"))
    assert no_data.returncode == 2 and "no .png frames" in no_data.stderr
    no_pt = _cli("eval", "--data", str(easy_data), "--model", str(tmp_path / "none.onnx"))
    assert no_pt.returncode == 2 and "checkpoint" in no_pt.stderr
    (tmp_path / "junk.pt").write_bytes(b"not a checkpoint")
    junk = _cli("eval", "--data", str(easy_data), "--model", str(tmp_path / "junk.onnx"))
    assert junk.returncode == 2 and "cannot load the checkpoint" in junk.stderr
