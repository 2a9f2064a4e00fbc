"""Detection metrics: non-maximum suppression, greedy matching to ground truth at an IoU
threshold, precision and recall at a confidence threshold, and AP (all-point interpolated area
under the precision-recall curve, as VOC 2010+ and COCO's AP@0.5 define it)."""
import numpy as np


def iou_matrix(a, b):
    """IoU of (N, 4) and (M, 4) boxes (cx, cy, w, h) -> N x M."""
    a = np.asarray(a, dtype=np.float64).reshape(-1, 4)
    b = np.asarray(b, dtype=np.float64).reshape(-1, 4)
    ax0, ay0, ax1, ay1 = a[:, 0] - a[:, 2] / 2, a[:, 1] - a[:, 3] / 2, a[:, 0] + a[:, 2] / 2, a[:, 1] + a[:, 3] / 2
    bx0, by0, bx1, by1 = b[:, 0] - b[:, 2] / 2, b[:, 1] - b[:, 3] / 2, b[:, 0] + b[:, 2] / 2, b[:, 1] + b[:, 3] / 2
    iw = np.clip(np.minimum(ax1[:, None], bx1[None]) - np.maximum(ax0[:, None], bx0[None]), 0, None)
    ih = np.clip(np.minimum(ay1[:, None], by1[None]) - np.maximum(ay0[:, None], by0[None]), 0, None)
    inter = iw * ih
    union = (a[:, 2] * a[:, 3])[:, None] + (b[:, 2] * b[:, 3])[None] - inter
    return np.where(union > 0, inter / np.maximum(union, 1e-12), 0.0)


def nms(boxes, scores, iou_threshold=0.45, max_keep=100):
    """Indices of the boxes kept by greedy NMS, highest score first."""
    order = np.argsort(-np.asarray(scores), kind="stable")
    keep = []
    while len(order) and len(keep) < max_keep:
        k = order[0]
        keep.append(k)
        if len(order) == 1:
            break
        overlap = iou_matrix(boxes[k:k + 1], boxes[order[1:]])[0]
        order = order[1:][overlap <= iou_threshold]
    return np.asarray(keep, dtype=np.int64)


def match(dets, scores, gts, iou_threshold=0.5):
    """Greedy matching in descending score: a detection is a true positive when its best
    still-unmatched ground truth has IoU >= threshold. Returns (bool array over dets: true
    positive, bool array over gts: found)."""
    tp = np.zeros(len(dets), dtype=bool)
    taken = np.zeros(len(gts), dtype=bool)
    if len(dets) == 0 or len(gts) == 0:
        return tp, taken
    iou = iou_matrix(dets, gts)
    for k in np.argsort(-np.asarray(scores), kind="stable"):
        cand = np.where(taken, -1.0, iou[k])
        g = int(np.argmax(cand))
        if cand[g] >= iou_threshold:
            tp[k], taken[g] = True, True
    return tp, taken


def average_precision(scores, tp, n_gt):
    """All-point interpolated AP of detections (scores, true-positive flags) against n_gt."""
    if n_gt == 0:
        return float("nan")
    order = np.argsort(-np.asarray(scores), kind="stable")
    tp = np.asarray(tp, dtype=np.float64)[order]
    ctp, cfp = np.cumsum(tp), np.cumsum(1 - tp)
    recall = np.concatenate([[0.0], ctp / n_gt, [ctp[-1] / n_gt if len(ctp) else 0.0]])
    precision = np.concatenate([[1.0], ctp / np.maximum(ctp + cfp, 1e-12), [0.0]])
    # Precision envelope, then the area under the step curve
    precision = np.maximum.accumulate(precision[::-1])[::-1]
    return float(np.sum((recall[1:] - recall[:-1]) * precision[1:]))


SIZE_BINS_PX = (0.0, 4.0, 16.0, 64.0, float("inf"))  # ground-truth size sqrt(w h) bins for recall


def detection_metrics(per_image, conf_threshold=0.25, iou_threshold=0.5):
    """per_image: list of (dets (K, 4), scores (K,), gts (M, 4)) after NMS, all in one pixel
    frame. Returns precision and recall at conf_threshold, AP@iou_threshold over all kept
    detections, the counts behind them (precision is 1 when nothing passes the threshold) and
    recall at conf_threshold per ground-truth size bin (SIZE_BINS_PX, sqrt(w h) px)."""
    all_scores, all_tp, n_gt, tp_c, fp_c = [], [], 0, 0, 0
    sizes, found = [], []
    for dets, scores, gts in per_image:
        tp, _ = match(dets, scores, gts, iou_threshold)
        all_scores.append(np.asarray(scores, dtype=np.float64))
        all_tp.append(tp)
        n_gt += len(gts)
        # Matching among the confident detections alone, as a deployed threshold would see them
        sel = np.asarray(scores) >= conf_threshold
        tp_sel, gt_found = match(np.asarray(dets)[sel], np.asarray(scores)[sel], gts, iou_threshold)
        tp_c += int(tp_sel.sum())
        fp_c += int((~tp_sel).sum())
        g = np.asarray(gts, dtype=np.float64).reshape(-1, 4)
        sizes.append(np.sqrt(g[:, 2] * g[:, 3]))
        found.append(gt_found)
    scores = np.concatenate(all_scores) if all_scores else np.zeros(0)
    tps = np.concatenate(all_tp) if all_tp else np.zeros(0, dtype=bool)
    sizes = np.concatenate(sizes) if sizes else np.zeros(0)
    found = np.concatenate(found) if found else np.zeros(0, dtype=bool)
    by_size = []
    for lo, hi in zip(SIZE_BINS_PX[:-1], SIZE_BINS_PX[1:]):
        inside = (sizes >= lo) & (sizes < hi)
        by_size.append({"size_px": [lo, hi if np.isfinite(hi) else None], "ground_truth": int(inside.sum()),
                        "recall": float(found[inside].mean()) if inside.any() else None})
    return {"precision": tp_c / (tp_c + fp_c) if tp_c + fp_c else 1.0,
            "recall": tp_c / n_gt if n_gt else float("nan"),
            "ap50": average_precision(scores, tps, n_gt),
            "true_positives": tp_c, "false_positives": fp_c, "ground_truth": n_gt,
            "conf_threshold": conf_threshold, "iou_threshold": iou_threshold, "recall_by_size": by_size}
