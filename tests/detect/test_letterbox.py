"""The letterbox matches the C++ detector's: scale, pads and bilinear samples computed by hand."""
import numpy as np
import pytest

from isim_detect.letterbox import PAD_VALUE, Letterbox, letterbox, resize_bilinear


def stripes(w, h):
    """R alternates 0 / 200 along x, G alternates 0 / 200 along y, B constant 77: bilinear
    samples are then 200 times the interpolation weight of the odd column / row."""
    img = np.zeros((h, w, 3), dtype=np.uint8)
    img[:, 1::2, 0] = 200
    img[1::2, :, 1] = 200
    img[:, :, 2] = 77
    return img


def test_wide_frame_is_an_exact_scale_without_pad():
    out, lb = letterbox(stripes(640, 360), 512, 288)
    assert (lb.scale, lb.new_w, lb.new_h, lb.left, lb.top) == (0.8, 512, 288, 0, 0)
    # Source x = (x' + 0.5) * 1.25 - 0.5: x'=0 -> 0.125 (odd weight 0.125), 1 -> 1.375 (0.625),
    # 2 -> 2.625 (0.625), 3 -> 3.875 (0.125), 511 -> 638.875 (0.875)
    assert out[0, :4, 0].tolist() == [25, 125, 125, 25]
    assert out[0, 511, 0] == 175
    assert out[:4, 0, 1].tolist() == [25, 125, 125, 25]
    assert np.all(out[:, :, 2] == 77)


def test_tall_frame_is_centred_between_grey_bars():
    out, lb = letterbox(stripes(300, 400), 512, 288)
    # r = min(512/300, 288/400) = 0.72: 216 x 288, left pad floor((512-216)/2) = 148
    assert lb.scale == pytest.approx(0.72)
    assert (lb.new_w, lb.new_h, lb.left, lb.top) == (216, 288, 148, 0)
    assert np.all(out[:, :148] == PAD_VALUE) and np.all(out[:, 148 + 216:] == PAD_VALUE)
    # First image column: source x = 0.5 * 300/216 - 0.5 = 0.19444 -> 200 * 0.19444 = 38.9
    assert out[5, 148, 0] == 39 and out[5, 148, 2] == 77
    # First row: source y = 0.5 * 400/288 - 0.5, the same weight
    assert out[0, 200, 1] == 39
    assert out[0, 148 + 215, 2] == 77


def test_boxes_map_into_the_input_and_back():
    lb = Letterbox.of(300, 400, 512, 288)
    b = lb.boxes_to_input([[150, 200, 100, 50]])
    np.testing.assert_allclose(b, [[148 + 108, 144, 72, 36]])
    np.testing.assert_allclose(lb.boxes_to_image(b), [[150, 200, 100, 50]])


def test_same_size_frame_is_unchanged():
    img = stripes(160, 96)
    out, lb = letterbox(img, 160, 96)
    assert lb.scale == 1.0 and np.array_equal(out, img)


def test_bad_image_is_rejected():
    with pytest.raises(ValueError, match="uint8"):
        letterbox(np.zeros((10, 10, 3), dtype=np.float32), 64, 64)


def _taps(n_src, n_dst):
    """OpenCV INTER_LINEAR taps along one axis: i0, i1 and the weight of i1, edges clamped."""
    f = (np.arange(n_dst) + 0.5) * (n_src / n_dst) - 0.5
    i0 = np.floor(f).astype(int)
    a = np.where(i0 < 0, 0.0, f - i0)
    i0 = np.clip(i0, 0, n_src - 1)
    a = np.where(i0 >= n_src - 1, 0.0, a)
    return i0, np.minimum(i0 + 1, n_src - 1), a


@pytest.mark.parametrize("src_wh,dst_wh", [((300, 400), (216, 288)), ((640, 360), (512, 288)), ((50, 30), (128, 77))])
def test_resize_equals_two_tap_formula(src_wh, dst_wh):
    rng = np.random.default_rng(7)
    img = rng.integers(0, 256, (src_wh[1], src_wh[0], 3)).astype(np.uint8)
    x0, x1, ax = _taps(src_wh[0], dst_wh[0])
    y0, y1, ay = _taps(src_wh[1], dst_wh[1])
    f = img.astype(np.float64)
    rows = f[y0] * (1 - ay)[:, None, None] + f[y1] * ay[:, None, None]
    ref = rows[:, x0] * (1 - ax)[None, :, None] + rows[:, x1] * ax[None, :, None]
    got = resize_bilinear(img, *dst_wh).astype(np.float64)
    # float32 weights against float64: at most one grey level, next to .5 ties (well under 1 %)
    assert np.max(np.abs(got - np.floor(ref + 0.5))) <= 1 and np.mean(got != np.floor(ref + 0.5)) < 0.01
