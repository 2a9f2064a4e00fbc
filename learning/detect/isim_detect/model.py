"""The detector: a small fully convolutional network with one stride-8 anchor-free head, and
its decode into the YOLOv5 output layout.

Detector(x) maps a B x 3 x H x W input (RGB in [0, 1], H and W multiples of 32) to the raw head
B x 5 x H/8 x W/8: per cell tx, ty, tw, th, objectness logit. A cell (i, j) decodes to
    cx = (2 sigmoid(tx) - 0.5 + i) * 8,   cy = (2 sigmoid(ty) - 0.5 + j) * 8    (input px)
    w  = exp(LOG_SIZE_RANGE (2 sigmoid(tw) - 1)) * 8, h likewise                (input px)
    objectness = sigmoid(t_obj), class score = 1 (single class)
so a centre lies within 1.5 cells of its cell and a size within 8 e^{+-4} = 0.15 .. 437 px,
bounded without a Clip op. DecodedDetector wraps a Detector for one fixed input size and does
this decode in the graph: 1 x 3 x H x W -> 1 x N x 6 (N = H W / 64, cells in row-major order),
using only Conv (BatchNorm folded in), Relu, Resize (nearest), Concat, Reshape (constant
shape), Transpose, Slice, Sigmoid, Exp, Mul, Add and Constant, which OpenCV 4.6's ONNX importer
reads (checked: cv::dnn::readNetFromONNX of the export agrees with PyTorch to ~1e-5 relative)."""
import dataclasses

import torch
from torch import nn

STRIDE = 8
LOG_SIZE_RANGE = 4.0  # |log(size / STRIDE)| bound of the decode


@dataclasses.dataclass(frozen=True)
class ModelConfig:
    widths: tuple = (16, 24, 48, 64, 96)  # channels at strides 2, 4, 8, 16, 32
    neck: tuple = (64, 48)                # channels of the stride-16 and stride-8 neck

    def validate(self):
        if len(self.widths) != 5 or len(self.neck) != 2 or min(self.widths + self.neck) < 1:
            raise ValueError(f"ModelConfig: widths needs 5 and neck 2 positive channel counts, got {self}")


def _conv(c_in, c_out, k=3, s=1):
    """Conv (no bias) + BatchNorm + ReLU; BatchNorm folds into the conv at export."""
    return nn.Sequential(nn.Conv2d(c_in, c_out, k, s, k // 2, bias=False), nn.BatchNorm2d(c_out),
                         nn.ReLU(inplace=True))


class Detector(nn.Module):
    """Backbone to stride 32, a top-down neck back to stride 8, and a 1x1 head of 5 channels."""

    def __init__(self, config=ModelConfig()):
        super().__init__()
        config.validate()
        self.config = config
        c2, c4, c8, c16, c32 = config.widths
        n16, n8 = config.neck
        self.s2 = _conv(3, c2, s=2)
        self.s4 = nn.Sequential(_conv(c2, c4, s=2), _conv(c4, c4))
        self.s8 = nn.Sequential(_conv(c4, c8, s=2), _conv(c8, c8), _conv(c8, c8))
        self.s16 = nn.Sequential(_conv(c8, c16, s=2), _conv(c16, c16))
        self.s32 = nn.Sequential(_conv(c16, c32, s=2), _conv(c32, c32))
        self.up = nn.Upsample(scale_factor=2, mode="nearest")
        self.n16 = nn.Sequential(_conv(c32 + c16, n16, k=1), _conv(n16, n16))
        self.n8 = nn.Sequential(_conv(n16 + c8, n8, k=1), _conv(n8, n8))
        self.head = nn.Conv2d(n8, 5, 1)
        # Objectness prior of 1 % so the many empty cells start near their target
        nn.init.constant_(self.head.bias, 0.0)
        nn.init.constant_(self.head.bias[4], -4.595)

    def forward(self, x):
        f8 = self.s8(self.s4(self.s2(x)))
        f16 = self.s16(f8)
        f32 = self.s32(f16)
        n16 = self.n16(torch.cat([self.up(f32), f16], 1))
        n8 = self.n8(torch.cat([self.up(n16), f8], 1))
        return self.head(n8)


def cell_grid(w_in, h_in):
    """1 x N x 2 float tensor of the (i, j) cell indices, row-major (j outer), N = (w/8)(h/8)."""
    gw, gh = w_in // STRIDE, h_in // STRIDE
    j, i = torch.meshgrid(torch.arange(gh, dtype=torch.float32), torch.arange(gw, dtype=torch.float32),
                          indexing="ij")
    return torch.stack([i.reshape(-1), j.reshape(-1)], 1).unsqueeze(0)


class DecodedDetector(nn.Module):
    """Detector + in-graph decode for a fixed w_in x h_in input: 1 x 3 x h x w -> 1 x N x 6 of
    cx, cy, w, h (input px), objectness, class score (1). Raises ValueError when w_in or h_in is
    not a positive multiple of 32."""

    def __init__(self, detector, w_in, h_in):
        super().__init__()
        if w_in <= 0 or h_in <= 0 or w_in % 32 or h_in % 32:
            raise ValueError(f"input size {w_in}x{h_in}: width and height must be positive multiples of 32")
        self.detector = detector
        self.n = (w_in // STRIDE) * (h_in // STRIDE)
        # Constant grid (no arange in the graph)
        self.register_buffer("grid", cell_grid(w_in, h_in), persistent=False)

    def forward(self, x):
        raw = self.detector(x)
        t = raw.reshape(1, 5, self.n).permute(0, 2, 1)  # 1 x N x 5
        s = torch.sigmoid(t)
        xy = (s[:, :, 0:2] * 2.0 - 0.5 + self.grid) * float(STRIDE)
        wh = torch.exp(s[:, :, 2:4] * (2.0 * LOG_SIZE_RANGE) - LOG_SIZE_RANGE) * float(STRIDE)
        obj = s[:, :, 4:5]
        cls = obj * 0.0 + 1.0  # single class: score 1, built from ops cv::dnn reads
        return torch.cat([xy, wh, obj, cls], 2)


def parameter_count(module):
    return sum(p.numel() for p in module.parameters())
