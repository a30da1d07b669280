"""The projected box (sensing) against the rendered segmentation mask, and the pinhole model."""

import math

import numpy as np
import pytest

from perception.camera_model import CameraIntrinsics
from sim import ActiveTrackingEnv


def test_intrinsics_from_fov_have_square_pixels_and_centred_principal_point():
    k = CameraIntrinsics.from_fov(400, 300, 80.0)
    assert k.fx == pytest.approx(200 / math.tan(math.radians(40)))
    assert (k.cx, k.cy, k.fy) == (200, 150, k.fx)
    assert math.degrees(k.hfov) == pytest.approx(80.0)
    assert k.project(np.array([[0.0, 0.0, 5.0]]))[0] == pytest.approx([200, 150])


@pytest.mark.parametrize("bad", [-10.0, 0.0, 180.0, 200.0])
def test_fov_outside_zero_to_180_is_refused(bad):
    with pytest.raises(ValueError, match="hfov_deg"):
        CameraIntrinsics.from_fov(320, 240, bad)


def test_projected_box_matches_segmentation_mask_within_2px():
    """The issue's bound. Differences come from rasterisation: a pixel is drawn only when its
    centre is covered, so thin parts (rotor rims, skids) lose up to about a pixel at the ends."""
    env = ActiveTrackingEnv()
    env.reset(seed=3)
    rng = np.random.default_rng(0)
    compared = 0
    for _ in range(60):
        _, _, term, trunc, info = env.step(rng.uniform(-0.5, 0.5, 4).astype(np.float32))
        box = info["truth"].box
        view = info["truth"].view
        if box is None or view.inside_fraction < 1.0:
            continue
        seg = env.frame().segmentation
        ys, xs = np.nonzero(seg == env.target.body)
        assert len(xs) > 0, "projected in view but not rendered"
        rendered = np.array([xs.min(), ys.min(), xs.max() + 1, ys.max() + 1], dtype=float)
        np.testing.assert_allclose(box.as_tuple(), rendered, atol=2.0)
        compared += 1
        if term or trunc:
            break
    assert compared >= 20
    env.close()


def test_target_at_desired_distance_spans_at_least_16px():
    env = ActiveTrackingEnv()
    _, info = env.reset(seed=0)
    assert info["truth"].distance == pytest.approx(8.0, abs=0.05)
    assert info["truth"].box.width >= 16.0
    env.close()
