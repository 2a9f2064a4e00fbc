"""Shared set-up of the isim_detect tests (learning/detect): the package on sys.path,
one torch thread (the machine is shared), small synthetic datasets written once per session."""
import pathlib
import sys

import pytest
import torch

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1] / "learning" / "detect"))
sys.path.insert(0, str(HERE))
torch.set_num_threads(1)

import synthetic  # noqa: E402

# Small frames that are already a valid input size (multiples of 32): letterbox scale 1
SMALL = (160, 96)


@pytest.fixture(scope="session")
def easy_data(tmp_path_factory):
    """Big discs (12-36 px) on 160 x 96 frames: 96 training and 32 validation frames."""
    return synthetic.write_dataset(tmp_path_factory.mktemp("easy"), 96, 32, SMALL, seed=5,
                                   diameter_px=(12.0, 36.0), balloon_prob=0.9, outside_prob=0.1)
