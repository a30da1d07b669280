"""Maneuver formulas and the case-study distributions, clipping included."""

import math

import numpy as np
import pytest

from sim.maneuvers import (
    FREQ_RANGE,
    CircleManeuver,
    LineManeuver,
    RandomManeuver,
    SineManeuver,
    UnknownDistributionError,
    distribution,
)


def test_sine_xy_and_yz_follow_the_paper_formula():
    xy = SineManeuver(5.0, 0.1, "xy")
    yz = SineManeuver(5.0, 0.1, "yz")
    t = 1.7
    s = 5.0 * math.sin(2 * math.pi * 0.1 * t)
    assert xy.velocity(t) == pytest.approx((0.5, s, 0.0))
    assert yz.velocity(t) == pytest.approx((0.5, 0.0, s))
    assert xy.velocity(0.0) == pytest.approx((0.5, 0.0, 0.0))


def test_line_circle_random_are_continuous_and_have_their_speed():
    assert np.linalg.norm(LineManeuver((1.0, 1.0, 0.0), 2.0).velocity(3.0)) == pytest.approx(2.0)
    circle = CircleManeuver(3.0, 10.0)
    assert [np.linalg.norm(circle.velocity(t)) for t in (0, 1, 5)] == pytest.approx([3.0] * 3)
    rnd = RandomManeuver.sample(np.random.default_rng(0), duration=30.0)
    v = np.array([rnd.velocity(t) for t in np.arange(0, 30, 0.01)])
    assert np.abs(np.diff(v, axis=0)).max() < 0.05  # smooth: no jumps between 10 ms samples
    np.testing.assert_allclose(rnd.velocity(0.0), rnd.knots[0])


@pytest.mark.parametrize("name,mean", [("nominal", 5.0), ("low_amp", 1.0), ("high_amp", 10.0)])
def test_distribution_draws_have_documented_statistics_and_clipping(name, mean):
    rng = np.random.default_rng(42)
    draws = [distribution(name).sample(rng) for _ in range(4000)]
    amps = np.array([d.amplitude for d in draws])
    freqs = np.array([d.frequency for d in draws])
    planes = np.array([d.plane == "xy" for d in draws])
    assert amps.min() >= mean - 3.0 and amps.max() <= mean + 3.0
    assert freqs.min() >= FREQ_RANGE[0] and freqs.max() <= FREQ_RANGE[1]
    # 4000 draws: standard error of a proportion < 0.8 %, of the mean amplitude < 0.02
    assert planes.mean() == pytest.approx(0.5, abs=0.03)
    assert amps.mean() == pytest.approx(mean, abs=0.06)  # clipping at 3 sigma moves neither
    assert amps.std() == pytest.approx(1.0, abs=0.05)
    assert np.median(freqs) == pytest.approx(0.1, abs=0.005)
    assert (freqs == FREQ_RANGE[0]).mean() == pytest.approx(0.159, abs=0.02)  # P(N(0.1,0.05) < 0.05)


def test_yz_dive_stays_above_ground_for_every_allowed_draw():
    """Altitude swings by 2 A / (2 pi f) on the side of A's sign; only negative A dives."""
    sines = [distribution(n).config for n in ("nominal", "low_amp", "high_amp", "design")]
    deepest = min(d.amp_mean - 3 * d.amp_std for d in sines)
    assert deepest < 0
    assert 2 * -deepest / (2 * math.pi * FREQ_RANGE[0]) < 50.0 - 5.0


def test_unknown_distribution_names_the_allowed_ones():
    with pytest.raises(UnknownDistributionError, match="nominal, low_amp, high_amp"):
        distribution("huge")
