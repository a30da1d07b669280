"""KCF on a synthetic translating patch, and APCE / PSR / NCC on hand-computed maps and patches."""

import cv2
import numpy as np
import pytest

from perception.box import BoundingBox
from perception.confidence import apce, box_patch, ncc, psr
from perception.kcf import Kcf, KcfConfig


def test_apce_uses_the_mean_in_the_denominator():
    r = np.zeros((3, 3))
    r[1, 1] = 1.0
    assert apce(r) == pytest.approx(1.0 / (1.0 / 9.0))  # 9, not 1 (the released code's sum)
    assert apce(np.ones((4, 4))) == 0.0


def test_psr_by_hand():
    r = np.full((5, 5), 0.1)
    r[0, 0], r[4, 4] = 0.0, 0.2  # sidelobes: mean 0.1, std sqrt(0.02 / 24)
    r[2, 2] = 1.0
    side = np.delete(r.reshape(-1), 12)
    assert psr(r, exclude=1) == pytest.approx((1.0 - side.mean()) / side.std())


def _scene(rng):
    bg = cv2.GaussianBlur(rng.uniform(0, 255, (240, 320)).astype(np.float32), (0, 0), 3)
    patch = rng.uniform(0, 255, (20, 20)).astype(np.float32)

    def frame(x: float, y: float, show: bool = True) -> np.ndarray:
        f = bg.copy()
        if show:
            xi, yi = int(x), int(y)
            shifted = cv2.warpAffine(patch, np.float32([[1, 0, x - xi], [0, 1, y - yi]]), (20, 20),
                                     borderMode=cv2.BORDER_REFLECT)
            f[yi:yi + 20, xi:xi + 20] = shifted
        return f

    return frame


def test_kcf_follows_a_translating_patch_to_subpixel_accuracy_and_apce_collapses_when_it_goes():
    frame = _scene(np.random.default_rng(0))
    kcf = Kcf()
    kcf.init(frame(100, 100), BoundingBox(100, 100, 120, 120))
    errors, apces = [], []
    for t in range(1, 60):
        x, y = 100 + 1.3 * t, 100 + 0.7 * t  # 1.5 px per frame, fractional
        res = kcf.detect(frame(x, y))
        errors.append(np.hypot(res.box.xmin - x, res.box.ymin - y))
        apces.append(res.apce)
        kcf.update(frame(x, y), res.box)
    assert max(errors) < 1.0
    assert np.mean(errors) < 0.5
    assert res.response.shape == kcf.template_size[::-1]
    hidden = kcf.detect(frame(0, 0, show=False))
    assert hidden.apce < 0.3 * np.median(apces)  # the filter finds no target: the map flattens


def test_large_targets_are_resampled_to_the_max_window():
    frame = _scene(np.random.default_rng(1))
    kcf = Kcf(KcfConfig(max_window=64))
    kcf.init(frame(100, 100), BoundingBox(60, 60, 140, 140))
    assert max(kcf.template_size) <= 64
    res = kcf.detect(frame(100, 100))
    assert np.allclose(res.box.center, (100, 100), atol=1.0)


def test_ncc_by_hand():
    a = np.array([[0.0, 1.0], [2.0, 3.0]], np.float32)
    assert ncc(a, 10 * a + 7) == pytest.approx(1.0)  # invariant to gain and offset (lighting)
    assert ncc(a, -a) == pytest.approx(-1.0)
    b = np.array([[1.0, 0.0], [3.0, 2.0]], np.float32)  # zero-mean a = [-1.5, -.5, .5, 1.5], b = [-.5, -1.5, 1.5, .5]
    assert ncc(a, b) == pytest.approx((0.75 + 0.75 + 0.75 + 0.75) / 5.0)
    assert ncc(a, np.ones_like(a)) == 0.0  # a flat patch has no structure to match
    assert ncc(a, np.zeros((3, 3), np.float32)) == 0.0


def test_box_patch_of_an_rgb_frame_is_its_gray_patch():
    rng = np.random.default_rng(2)
    rgb = rng.integers(0, 256, (60, 80, 3), dtype=np.uint8)
    gray = cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY).astype(np.float32)
    box = BoundingBox(20.0, 10.0, 32.0, 20.0)
    a, b = box_patch(rgb, box, pad=2), box_patch(gray, box, pad=2)
    assert a.shape == b.shape == (14, 16)
    assert np.abs(a - b).max() <= 1.0  # one gray level: RGB is converted after the cut, in uint8


def test_kcf_on_rgb_frames_matches_grayscale():
    """The RGB path cuts the window first and converts it; the position agrees with the gray
    path to within the uint8 rounding of the converted window (0.05 px here)."""
    frame = _scene(np.random.default_rng(0))

    def to_rgb(f: np.ndarray) -> np.ndarray:
        return cv2.cvtColor(np.clip(f, 0, 255).astype(np.uint8), cv2.COLOR_GRAY2RGB)

    gray_kcf, rgb_kcf = Kcf(), Kcf()
    start = BoundingBox(100, 100, 120, 120)
    gray_kcf.init(np.clip(frame(100, 100), 0, 255).astype(np.uint8).astype(np.float32), start)
    rgb_kcf.init(to_rgb(frame(100, 100)), start)
    for t in range(1, 20):
        f = frame(100 + 1.3 * t, 100 + 0.7 * t)
        g = gray_kcf.detect(np.clip(f, 0, 255).astype(np.uint8).astype(np.float32))
        c = rgb_kcf.detect(to_rgb(f))
        assert np.allclose(g.box.center, c.box.center, atol=0.05)
        gray_kcf.update(np.clip(f, 0, 255).astype(np.uint8).astype(np.float32), g.box)
        rgb_kcf.update(to_rgb(f), c.box)


def _reference_response(kcf: Kcf, x: np.ndarray, z: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The TPAMI 2015 equations with numpy's complex FFT in float64: train on window x with labels
    y, then the response on window z (Gaussian kernel, lambda added to the kernel's spectrum)."""
    c, n = kcf.config, x.size

    def k(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        ab = np.real(np.fft.ifft2(np.fft.fft2(a) * np.conj(np.fft.fft2(b))))
        return np.exp(-np.maximum(0.0, (np.vdot(a, a) + np.vdot(b, b) - 2 * ab) / n) / c.kernel_sigma**2)

    alphaf = np.fft.fft2(y) / (np.fft.fft2(k(x, x)) + c.lambda_)
    return np.real(np.fft.ifft2(alphaf * np.fft.fft2(k(z, x))))


def test_kcf_on_packed_spectra_matches_the_paper_equations_in_float64():
    # the filter runs on OpenCV's packed real DFT in float32; the same equations on numpy's complex
    # FFT in float64 must give the same response map to float32 rounding, which the ridge
    # regression's 1 / lambda amplifies: scipy's float32 FFTs (the previous release) are 9e-4 off
    # here, this filter 4e-4; 2e-3 of the peak allows that and fails on a wrong formula (a float32
    # cv2.divSpectrums, whose epsilon regularises again, was 4e-2 off)
    rng = np.random.default_rng(3)
    frame = cv2.GaussianBlur(rng.uniform(0, 255, (240, 320)).astype(np.float32), (0, 0), 1.5)
    kcf = Kcf()
    box = BoundingBox(150.0, 110.0, 170.0, 130.0)
    kcf.init(frame, box)
    x = kcf._features(frame, box.center).astype(np.float64)
    z_center = (163.4, 118.7)
    z = kcf._features(frame, z_center).astype(np.float64)
    sigma = np.sqrt(box.width * box.height) * kcf._scale * kcf.config.output_sigma_factor
    th, tw = x.shape
    labels = np.exp(-0.5 * ((np.arange(th) - th // 2)[:, None] ** 2 + (np.arange(tw) - tw // 2)[None, :] ** 2)
                    / sigma**2)
    labels = np.roll(labels, (-(th // 2), -(tw // 2)), axis=(0, 1))
    expected = _reference_response(kcf, x, z, labels)
    got = kcf.detect(frame, center=z_center).response
    assert np.abs(got - expected).max() < 2e-3 * np.abs(expected).max()


def test_the_scale_search_follows_a_growing_target_and_is_off_by_default():
    # a textured 20 px square grows 4 % a frame for 8 frames (to 27.4 px) in place. The scale search
    # (step 1.04) follows it, with a lag: the off-unit peaks are weighted 0.95 and the model adapts
    # over about 13 frames (measured: 23.4 px). It must have stepped up at least twice (21.6 px) and
    # not past the truth; the default filter keeps its 20 px box
    rng = np.random.default_rng(5)
    bg = cv2.GaussianBlur(rng.uniform(0, 255, (240, 320)).astype(np.float32), (0, 0), 3)
    texture = cv2.GaussianBlur(rng.uniform(0, 255, (64, 64)).astype(np.float32), (0, 0), 1)

    def frame(side: float) -> np.ndarray:
        f = bg.copy()
        n = round(side)
        f[120 - n // 2:120 - n // 2 + n, 160 - n // 2:160 - n // 2 + n] = cv2.resize(texture, (n, n))
        return f

    box = BoundingBox(150.0, 110.0, 170.0, 130.0)
    fixed, scaled = Kcf(), Kcf(KcfConfig(scale_step=1.04))
    for kcf in (fixed, scaled):
        kcf.init(frame(20.0), box)
        for k in range(1, 9):
            res = kcf.detect(frame(20.0 * 1.04**k))
            kcf.update(frame(20.0 * 1.04**k), res.box)
    assert fixed.box.width == pytest.approx(20.0)
    assert 20.0 * 1.04**2 <= scaled.box.width <= 20.0 * 1.04**8
