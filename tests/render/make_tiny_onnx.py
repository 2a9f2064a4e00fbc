#!/usr/bin/python3
"""Writes the tiny ONNX detector models the render tests load through cv::dnn.

Each model's output is a constant tensor of chosen boxes (in input-image pixels, after the
letterbox) plus 0 * a reduction of the input, so the graph reads the input while what it outputs
is known exactly. The tests (tests/render/onnx_detector_test.cpp) hold the same numbers.

  tiny_yolov5.onnx  output [1, 4, 7]: cx, cy, w, h, objectness, 2 class scores (C = 2). The input
                    goes through a stride-32 average pool and back up, so W and H must be
                    multiples of 32 (cv::dnn rejects other sizes).
  tiny_yolov8.onnx  output [1, 5, 3]: channels first (cx, cy, w, h, class 0 score) x 3 anchors.
                    The input is reshaped to a fixed 3 x 256 x 256, so only 256 x 256 works.
  tiny_boxes.onnx   output [5, 6]: x1, y1, x2, y2, score, class (decoded boxes), any input size.

Usage: /usr/bin/python3 tests/render/make_tiny_onnx.py [OUT_DIR]  (default: tests/render/data)
Needs PyTorch only (torch.onnx.export works without the onnx package); opset 11.
"""
import os
import sys

import torch

# yolov5 rows: cx, cy, w, h, obj, class0, class1 (input pixels of a 320 x 192 letterbox).
YOLOV5_ROWS = [
    [160.0, 96.0, 40.0, 30.0, 0.9, 0.8, 0.1],   # best: score 0.72
    [164.0, 98.0, 40.0, 30.0, 0.8, 0.7, 0.2],   # overlaps the best, score 0.56: suppressed
    [40.0, 40.0, 20.0, 20.0, 0.5, 0.4, 0.0],    # separate, score 0.20: below conf 0.25
    [250.0, 150.0, 30.0, 30.0, 0.95, 0.1, 0.9], # class 1 wins: not a balloon
]

# yolov8 anchors (columns): cx, cy, w, h, class 0 score.
YOLOV8_ANCHORS = [
    [128.0, 60.0, 200.0],   # anchor 0: the whole input; 1: small; 2: best, (195, 123, 205, 133)
    [128.0, 64.0, 128.0],
    [256.0, 20.0, 10.0],
    [256.0, 20.0, 10.0],
    [0.6, 0.3, 0.9],
]

# boxes rows: x1, y1, x2, y2, score, class.
BOXES_ROWS = [
    [10.0, 20.0, 50.0, 60.0, 0.7, 0.0],
    [12.0, 22.0, 52.0, 62.0, 0.6, 0.0],      # duplicate of the first, lower score: suppressed
    [100.0, 100.0, 140.0, 120.0, 0.99, 1.0],  # class 1: ignored
    [200.0, 50.0, 220.0, 90.0, 0.3, 0.0],    # separate, kept
    [0.0, 0.0, 8.0, 8.0, 0.1, 0.0],          # below conf
]


class ConstantBoxes(torch.nn.Module):
    """Outputs `table`: a linear layer with zero weights and the table as its bias, fed with a
    3-vector `features(x)` of the input (cv::dnn 4.6 mis-shapes a plain constant + input Add)."""

    def __init__(self, table, features):
        super().__init__()
        t = torch.tensor(table, dtype=torch.float32)
        self.shape = list(t.shape)
        self.linear = torch.nn.Linear(3, t.numel())
        with torch.no_grad():
            self.linear.weight.zero_()
            self.linear.bias.copy_(t.reshape(-1))
        self.features = features

    def forward(self, x):
        return self.linear(self.features(x)).reshape(self.shape)


def stride32(x):
    # Average pool by 32 and nearest upsample back: the shapes agree only for multiples of 32.
    y = torch.nn.functional.avg_pool2d(x, 32)
    y = torch.nn.functional.interpolate(y, scale_factor=32.0, mode="nearest")
    return torch.nn.functional.adaptive_avg_pool2d(x - y, 1).flatten(1)


def fixed_256(x):
    # A Reshape to a constant shape: any other input size cannot be reshaped.
    return x.reshape(1, 3, 65536).mean(dim=2)


def plain_mean(x):
    return torch.nn.functional.adaptive_avg_pool2d(x, 1).flatten(1)


def export(module, path, w, h):
    dummy = torch.rand(1, 3, h, w)
    torch.onnx.export(module, dummy, path, opset_version=11, input_names=["images"],
                      output_names=["output"], do_constant_folding=True)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "data")
    os.makedirs(out, exist_ok=True)
    export(ConstantBoxes([YOLOV5_ROWS], stride32), os.path.join(out, "tiny_yolov5.onnx"), 320, 192)
    export(ConstantBoxes([YOLOV8_ANCHORS], fixed_256), os.path.join(out, "tiny_yolov8.onnx"), 256, 256)
    export(ConstantBoxes(BOXES_ROWS, plain_mean), os.path.join(out, "tiny_boxes.onnx"), 320, 192)
    for name in ("tiny_yolov5.onnx", "tiny_yolov8.onnx", "tiny_boxes.onnx"):
        print(name, os.path.getsize(os.path.join(out, name)), "bytes")


if __name__ == "__main__":
    main()
