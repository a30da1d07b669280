"""Perception latency: results wait for their cost, busy frames drop, zero cost changes nothing."""

import numpy as np
import pytest

from sim import ActiveTrackingEnv
from sim.compute import PROFILES, ComputeModel, HardwareProfile, profile
from sim.config import EnvConfig


def test_a_result_is_never_used_before_its_cost_has_elapsed_and_busy_frames_drop():
    cm = ComputeModel(HardwareProfile("t", yolo_s=0.25))
    seen = []
    for k in range(10):
        t = 0.1 * k
        if cm.accepts(t):
            cm.submit(t, 0.25, f"frame{k}")
        res = cm.latest(t)
        seen.append(None if res is None else (res.payload, round(t - res.frame_time, 6)))
        if res is not None:
            assert res.ready_time <= t + 1e-9
    # frames at 0.0, 0.3, 0.6, 0.9 are processed (each busies perception for 0.25 s); the rest drop
    assert cm.processed == 4 and cm.dropped == 6
    assert seen[:4] == [None, None, None, ("frame0", 0.3)]
    assert seen[6] == ("frame3", 0.3) and seen[8] == ("frame3", 0.5)


def test_a_frame_is_priced_by_its_calls_and_a_region_costs_less_than_a_frame():
    hw = HardwareProfile("t", yolo_s=4e-3, yolo_region_s=1e-3, kcf_s=0.5e-3, check_s=0.1e-3)
    assert hw.cost((2, 3, 4), wall_s=9.0) == pytest.approx(8e-3 + 3e-3 + 2.4e-3)
    assert HardwareProfile("m", measured=True).cost((2, 3, 4), wall_s=0.01) == 0.01
    for name in ("laptop", "orin_nano", "rpi5", "slow_detector"):
        assert 0 < PROFILES[name].yolo_region_s < PROFILES[name].yolo_s


def test_unknown_profile_and_negative_cost_are_refused():
    with pytest.raises(ValueError, match="hardware='gpu9000' is invalid: allowed none, measured"):
        profile("gpu9000")
    with pytest.raises(ValueError, match="yolo_s=-1"):
        HardwareProfile("bad", yolo_s=-1)
    with pytest.raises(ValueError, match="hardware='x'"):
        EnvConfig(hardware="x")


def _rollout(config: EnvConfig, steps: int = 150):
    env = ActiveTrackingEnv(config)
    obs, info = env.reset(seed=11)
    out = [(obs, 0.0, info["measurement"].age)]
    rng = np.random.default_rng(0)
    for _ in range(steps):
        obs, r, term, trunc, info = env.step(rng.uniform(-0.3, 0.3, 4).astype(np.float32))
        out.append((obs, r, info["measurement"].age, info.get("frames")))
        if term or trunc:
            break
    env.close()
    return out


def test_zero_cost_through_the_model_is_exactly_the_env_without_it(monkeypatch):
    monkeypatch.setitem(PROFILES, "zero", HardwareProfile("zero"))
    plain, modelled = _rollout(EnvConfig()), _rollout(EnvConfig(hardware="zero"))
    assert len(plain) == len(modelled) > 50
    for a, b in zip(plain, modelled, strict=True):
        np.testing.assert_array_equal(a[0], b[0])
        assert a[1] == b[1] and b[2] == 0.0


def test_a_slow_detector_makes_measurements_stale_and_drops_half_the_frames():
    steps = _rollout(EnvConfig(hardware="slow_detector"), steps=40)  # 200 ms a frame, frames every 100 ms
    ages = [round(s[2], 6) for s in steps[2:]]
    assert set(ages) <= {0.2, 0.3} and 0.2 in ages and 0.3 in ages
    frames = steps[-1][3]
    assert abs(frames["processed"] - frames["dropped"]) <= 1
