"""Wind statistics and the projected detector's error model."""

import math

import numpy as np
import pytest

from perception.box import BoundingBox
from sim.sensing import DetectorErrorModel, ProjectedPerception, TargetView
from sim.wind import Wind, WindConfig


def test_wind_is_seeded_and_has_its_stationary_spread():
    cfg = WindConfig(sigma_xy=0.8, sigma_z=0.3, tau=2.0)
    a, b = Wind(cfg, np.random.default_rng(3)), Wind(cfg, np.random.default_rng(3))
    samples = []
    for _ in range(20000):
        a.advance(0.1)
        b.advance(0.1)
        samples.append(a.velocity)
    assert a.velocity == b.velocity
    s = np.array(samples)
    # 20000 samples with 20-sample correlation: about 1000 independent ones, so +-7 % on sigma
    assert s[:, 0].std() == pytest.approx(0.8, rel=0.1)
    assert s[:, 2].std() == pytest.approx(0.3, rel=0.1)
    lag1 = np.corrcoef(s[:-1, 0], s[1:, 0])[0, 1]
    assert lag1 == pytest.approx(math.exp(-0.1 / 2.0), abs=0.01)


def test_disabled_wind_is_calm():
    w = Wind(WindConfig(enabled=False), np.random.default_rng(0))
    w.advance(0.1)
    assert w.velocity == (0.0, 0.0, 0.0)


def _view(size: float, inside: float = 1.0, visible: float = 1.0) -> TargetView:
    box = BoundingBox(100.0, 100.0, 100.0 + size, 100.0 + size)
    return TargetView(box, box, inside, visible, 8.0, 8.0, True)


def test_detection_probability_falls_with_size_border_and_occlusion():
    m = DetectorErrorModel()
    assert m.detect_probability(_view(20)) == pytest.approx(m.p_max, rel=1e-3)
    assert m.detect_probability(_view(m.size50_px)) == pytest.approx(m.p_max / 2)
    assert m.detect_probability(_view(20, inside=0.5)) == pytest.approx(m.p_max * 0.5**m.border_power, rel=1e-3)
    assert m.detect_probability(_view(20, visible=0.0)) == 0.0


def test_projected_detector_rates_and_jitter_follow_the_model():
    model = DetectorErrorModel(false_positive_rate=0.0)
    det = ProjectedPerception(model, 400, 300)
    det.reset(np.random.default_rng(1))
    hits = [det.detect(_view(model.size50_px)) for _ in range(4000)]
    assert np.mean([h is not None for h in hits]) == pytest.approx(0.5 * model.p_max, abs=0.03)
    det.reset(np.random.default_rng(2))
    found = [det.detect(_view(20.0)) for _ in range(2000)]
    assert np.mean([f is None for f in found]) == pytest.approx(1 - model.p_max, abs=0.005)
    boxes = np.array([f.box.as_tuple() for f in found if f is not None])
    sigma = model.jitter_px + model.jitter_frac * 20.0
    assert boxes[:, 0].std() == pytest.approx(sigma, rel=0.1)
    assert boxes[:, 0].mean() == pytest.approx(100.0, abs=0.05)


def test_false_positives_appear_at_their_rate_without_a_target():
    det = ProjectedPerception(DetectorErrorModel(false_positive_rate=0.05), 400, 300)
    det.reset(np.random.default_rng(0))
    empty = TargetView(None, None, 0.0, 0.0, 8.0, 8.0, False)
    rate = np.mean([det.detect(empty) is not None for _ in range(4000)])
    assert rate == pytest.approx(0.05, abs=0.01)
