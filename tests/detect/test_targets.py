"""Label -> cell assignment -> decode recovers the boxes; the assignment rule; the in-graph
decode equals the numpy decode of the raw head."""
import numpy as np
import torch

from isim_detect.model import STRIDE, DecodedDetector, Detector, ModelConfig
from isim_detect.targets import assign, decode_numpy, targets_to_raw


def test_assignment_then_decode_recovers_every_box():
    rng = np.random.default_rng(3)
    gw, gh = 40, 24
    for _ in range(50):
        # Boxes in separate 80 px columns so no two compete for a cell
        boxes = np.array([[rng.uniform(80 * k + 12, 80 * k + 68), rng.uniform(0, gh * STRIDE),
                           np.exp(rng.uniform(np.log(0.5), np.log(300))), np.exp(rng.uniform(0, np.log(150)))]
                          for k in range(4)])
        obj, tgt = assign(boxes, gw, gh)
        det = decode_numpy(targets_to_raw(obj, tgt))
        pos = det[det[:, 4] > 0.5]
        assert 4 * 2 <= len(pos) <= 4 * 3
        # Every assigned cell decodes to one of the boxes, each box from its centre cell and >= 1 neighbour
        err = np.abs(pos[:, None, :4] - boxes[None]) / np.maximum(boxes[None], 1.0)
        owner = np.argmin(err.max(2), 1)
        assert np.all(err.max(2).min(1) < 1e-5)
        assert np.all(np.bincount(owner, minlength=4) >= 2)


def test_centre_cell_and_nearer_neighbours_are_assigned():
    # Centre (26, 46): cell (3, 5), fractions 0.25 and 0.75 -> neighbours (2, 5) and (3, 6)
    obj, tgt = assign([[26.0, 46.0, 10.0, 10.0]], 10, 10)
    assert sorted(zip(*np.nonzero(obj.T))) == [(2, 5), (3, 5), (3, 6)]
    np.testing.assert_allclose(tgt[:, 5, 3], [0.25, 0.75, np.log(10 / 8), np.log(10 / 8)], rtol=1e-6)
    np.testing.assert_allclose(tgt[:2, 5, 2], [1.25, 0.75], rtol=1e-6)


def test_smaller_box_wins_a_shared_centre_cell():
    obj, tgt = assign([[12.0, 12.0, 4.0, 4.0], [13.0, 13.0, 60.0, 60.0]], 8, 8)
    assert np.isclose(np.exp(tgt[2, 1, 1]) * STRIDE, 4.0)


def test_graph_decode_equals_numpy_decode_of_raw_head():
    torch.manual_seed(1)
    det = Detector(ModelConfig())
    # Dark left, bright right, noisy: the head varies across cells
    x = torch.rand(1, 3, 96, 160) * torch.linspace(0.0, 1.0, 160) ** 2
    # BatchNorm statistics of this input (momentum 1), so features are unit-scale in eval mode
    for m in det.modules():
        if isinstance(m, torch.nn.BatchNorm2d):
            m.momentum = 1.0
    with torch.no_grad():
        det(x)
        det.eval()
        det.head.weight.normal_(0.0, 0.5)
        graph = DecodedDetector(det, 160, 96)(x)[0].numpy()
        ref = decode_numpy(det(x)[0].numpy())
    assert graph.shape == (12 * 20, 6)
    assert np.ptp(ref[:, 4]) > 0.1 and np.ptp(ref[:, 2]) > 1.0
    np.testing.assert_allclose(graph, ref, rtol=1e-5, atol=1e-4)
