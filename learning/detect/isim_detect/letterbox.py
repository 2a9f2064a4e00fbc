"""The letterbox of the C++ detector, in numpy: scale r = min(W / w_img, H / h_img), bilinear
resize to (round(w_img r), round(h_img r)) with OpenCV's INTER_LINEAR sampling (pixel centres
aligned, no antialiasing), pad with 114 to W x H, left pad floor((W - nw) / 2), top pad
floor((H - nh) / 2). Images are H x W x 3 uint8 arrays; boxes are (cx, cy, w, h) in pixels."""
import dataclasses

import numpy as np
import torch
import torch.nn.functional as F

PAD_VALUE = 114  # uint8 pad value; the network sees 114 / 255


@dataclasses.dataclass(frozen=True)
class Letterbox:
    """Where an image of w_img x h_img px lands in the W x H network input."""
    scale: float  # input px per image px
    new_w: int    # resized image width, input px
    new_h: int    # resized image height, input px
    left: int     # left pad, input px
    top: int      # top pad, input px

    @staticmethod
    def of(w_img, h_img, w_in, h_in):
        """Raises ValueError for non-positive sizes."""
        if min(w_img, h_img, w_in, h_in) <= 0:
            raise ValueError(f"letterbox of a {w_img}x{h_img} image into {w_in}x{h_in}: sizes must be > 0")
        r = min(w_in / w_img, h_in / h_img)
        # Python's round() is half-to-even; the C++ side rounds half away from zero
        nw = min(w_in, max(1, int(np.floor(w_img * r + 0.5))))
        nh = min(h_in, max(1, int(np.floor(h_img * r + 0.5))))
        return Letterbox(r, nw, nh, (w_in - nw) // 2, (h_in - nh) // 2)

    def boxes_to_input(self, boxes_px):
        """(N, 4) image-pixel (cx, cy, w, h) -> input pixels."""
        b = np.asarray(boxes_px, dtype=np.float64).reshape(-1, 4) * self.scale
        b[:, 0] += self.left
        b[:, 1] += self.top
        return b

    def boxes_to_image(self, boxes_in):
        """(N, 4) input-pixel (cx, cy, w, h) -> image pixels (inverse of boxes_to_input)."""
        b = np.array(boxes_in, dtype=np.float64).reshape(-1, 4)
        b[:, 0] -= self.left
        b[:, 1] -= self.top
        return b / self.scale


def resize_bilinear(img, new_w, new_h):
    """H x W x C uint8 -> new_h x new_w x C uint8 sampled as cv::resize INTER_LINEAR does:
    source coordinate (x' + 0.5) w / new_w - 0.5, clamped to the border, two-tap linear weights,
    no antialiasing (PyTorch's bilinear interpolation without align_corners is this sampling;
    OpenCV's fixed-point weights may differ from it by one grey level)."""
    img = np.asarray(img)
    if (img.shape[1], img.shape[0]) == (new_w, new_h):
        return img.copy()
    x = torch.from_numpy(np.require(img, requirements=["C", "W"])).permute(2, 0, 1).unsqueeze(0).float()
    out = F.interpolate(x, size=(new_h, new_w), mode="bilinear", align_corners=False, antialias=False)
    out = out[0].permute(1, 2, 0).add_(0.5).floor_().clamp_(0, 255)
    return out.to(torch.uint8).numpy()


def letterbox(img, w_in, h_in):
    """H x W x 3 uint8 image -> (h_in x w_in x 3 uint8 input, Letterbox)."""
    img = np.asarray(img)
    if img.ndim != 3 or img.shape[2] != 3 or img.dtype != np.uint8:
        raise ValueError(f"letterbox needs an H x W x 3 uint8 image, got {img.dtype} {img.shape}")
    lb = Letterbox.of(img.shape[1], img.shape[0], w_in, h_in)
    out = np.full((h_in, w_in, 3), PAD_VALUE, dtype=np.uint8)
    out[lb.top:lb.top + lb.new_h, lb.left:lb.left + lb.new_w] = resize_bilinear(img, lb.new_w, lb.new_h)
    return out, lb
