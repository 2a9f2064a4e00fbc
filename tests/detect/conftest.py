"""Shared set-up of the isim_detect tests (learning/detect, installed in the build venv): one
torch thread (the machine is shared), small synthetic datasets written once per session.
synthetic.py (beside this file) imports because pytest puts this folder on sys.path ("prepend"
import mode)."""
import pytest
import torch

torch.set_num_threads(1)

import synthetic  # noqa: E402

# Small frames that are already a valid input size (multiples of 32): letterbox scale 1
SMALL = (160, 96)


@pytest.fixture(scope="session")
def easy_data(tmp_path_factory):
    """Big discs (12-36 px) on 160 x 96 frames: 96 training and 32 validation frames."""
    return synthetic.write_dataset(tmp_path_factory.mktemp("easy"), 96, 32, SMALL, seed=5,
                                   diameter_px=(12.0, 36.0), balloon_prob=0.9, outside_prob=0.1)
