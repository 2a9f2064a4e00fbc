"""A short training run lowers the loss and finds the big discs of an easy validation set;
the metrics behind that bar, checked on hand-made detections."""
import numpy as np
import pytest

from conftest import SMALL
from isim_detect.data import load_split
from isim_detect.metrics import average_precision, detection_metrics
from isim_detect.model import Detector
from isim_detect.train import TrainConfig, evaluate, train

EASY = TrainConfig(input_size=SMALL, crop_size=(128, 64), batch=8, lr=4e-3, warmup_steps=30, seed=1, threads=1)


@pytest.fixture(scope="module")
def easy_splits(easy_data):
    return load_split(easy_data, "train", *SMALL), load_split(easy_data, "val", *SMALL)


def test_short_training_lowers_loss_and_finds_big_discs(easy_splits):
    tr, va = easy_splits
    before = evaluate(Detector(EASY.model).eval(), va)
    model, history = train(tr, EASY, progress=False, steps=300)
    after = evaluate(model, va)
    assert history[-1]["steps"] == 300
    assert history[-1]["loss"] < 0.5 * history[0]["loss"]
    # An untrained head (1 % objectness prior) finds nothing; the trained one most discs (the
    # reddish rectangles of the synthetic frames still fool it at times: a looser precision bar)
    assert before["recall"] < 0.1
    assert after["recall"] > 0.8 and after["ap50"] > 0.7 and after["precision"] > 0.5, after


def test_perfect_detections_score_one_and_misses_count():
    gts = np.array([[20.0, 20.0, 10.0, 10.0], [60.0, 40.0, 8.0, 8.0]])
    m = detection_metrics([(gts.copy(), np.array([0.9, 0.8]), gts)])
    assert (m["precision"], m["recall"], m["ap50"]) == (1.0, 1.0, 1.0)
    # One box shifted by half its width (IoU 1/3), one false alarm on an empty frame
    shifted = gts + [[5.0, 0, 0, 0], [0, 0, 0, 0]]
    m = detection_metrics([(shifted, np.array([0.9, 0.8]), gts),
                           (np.array([[5.0, 5.0, 4.0, 4.0]]), np.array([0.95]), np.zeros((0, 4)))])
    assert (m["true_positives"], m["false_positives"], m["ground_truth"]) == (1, 2, 2)
    assert m["precision"] == pytest.approx(1 / 3) and m["recall"] == 0.5
    # Both ground truths (10 and 8 px) fall in the 4-16 px bin, the 8 px one found
    assert [b["ground_truth"] for b in m["recall_by_size"]] == [0, 2, 0, 0]
    assert m["recall_by_size"][1]["recall"] == 0.5 and m["recall_by_size"][0]["recall"] is None


def test_average_precision_is_area_under_the_precision_envelope():
    # Ranked TP, FP, TP against 2 ground truths: recall 0.5 at precision 1, recall 1 at 2/3
    assert average_precision([0.9, 0.8, 0.7], [True, False, True], 2) == pytest.approx(0.5 + 0.5 * 2 / 3)
    assert average_precision([0.9], [False], 1) == 0.0
