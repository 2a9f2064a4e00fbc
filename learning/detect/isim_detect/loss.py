"""Training loss on the raw head: objectness BCE over every cell plus L1 on the assigned cells'
decoded offsets and log sizes, both normalised by the number of assigned cells."""
import torch
import torch.nn.functional as F

from .model import LOG_SIZE_RANGE


def detection_loss(raw, obj, tgt, box_weight=5.0):
    """raw: B x 5 x gh x gw head; obj: B x gh x gw targets in {0, 1}; tgt: B x 4 x gh x gw
    (dx, dy in cells, log(w / 8), log(h / 8)). Returns (total, objectness term, box term)."""
    n_pos = obj.sum().clamp(min=1.0)
    l_obj = F.binary_cross_entropy_with_logits(raw[:, 4], obj, reduction="sum") / n_pos
    s = torch.sigmoid(raw[:, 0:4])
    pred = torch.cat([s[:, 0:2] * 2.0 - 0.5, (s[:, 2:4] * 2.0 - 1.0) * LOG_SIZE_RANGE], 1)
    mask = obj.unsqueeze(1)
    l_box = ((pred - tgt).abs() * mask).sum() / n_pos
    return l_obj + box_weight * l_box, l_obj, l_box
