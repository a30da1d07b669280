"""Reward terms by hand, and each termination rule of the env."""

import math

import numpy as np
import pytest

from controllers.base import VelocityCommand
from perception.box import BoundingBox
from perception.camera_model import CameraIntrinsics
from sim import ActiveTrackingEnv, EnvConfig
from sim.config import ScenarioConfig
from sim.maneuvers import SineManeuver
from sim.reward import RewardConfig, reward_terms

K = CameraIntrinsics.from_fov(400, 300, 80.0)


def test_reward_terms_match_hand_computation():
    box = BoundingBox(230.0, 160.0, 250.0, 170.0)  # centre (240, 165): 40 px right, 15 px down
    terms = reward_terms(RewardConfig(), box, K, distance=9.0, desired_distance=8.0, consecutive=250,
                         max_steps=500)
    u_t = math.hypot(40.0, 15.0)
    assert terms.alignment == pytest.approx(math.exp(-u_t / 250.0))  # half diagonal of 400x300
    assert terms.distance == pytest.approx(math.exp(-0.5 * 1.0))
    assert terms.continuity == pytest.approx(1.0 / math.exp(1 - 2 * 0.5))
    assert terms.total == pytest.approx(terms.alignment + terms.distance + terms.continuity)
    full = reward_terms(RewardConfig(alpha_1=2.0, alignment_norm="diagonal"), box, K, 9.0, 8.0, 0, 500)
    assert full.alignment == pytest.approx(math.exp(-2.0 * u_t / 500.0))
    assert full.continuity == pytest.approx(math.exp(-1.0))


def test_no_detection_gives_zero_reward():
    assert reward_terms(RewardConfig(), None, K, 8.0, 8.0, 10, 500).total == 0.0


def _env(**scenario) -> ActiveTrackingEnv:
    return ActiveTrackingEnv(EnvConfig(scenario=ScenarioConfig(**scenario)))


def test_lost_after_exactly_lost_steps_consecutive_misses():
    env = _env(lost_steps=25)
    env.reset(seed=0, options={"maneuver": SineManeuver(0.0, 0.1, "xy")})
    turn = env.command_to_action(VelocityCommand(yaw_rate=10.0))  # saturates at the limit
    misses = 0
    while True:
        _, reward, term, trunc, info = env.step(turn)
        misses = 0 if info["measurement"].box is not None else misses + 1
        if misses:
            assert reward == 0.0
        if term or trunc:
            break
    assert info["termination"] == "lost" and term and not trunc
    assert misses == 25
    env.close()


def test_max_steps_truncates():
    env = _env(max_steps=30)
    env.reset(seed=0, options={"maneuver": SineManeuver(0.0, 0.1, "xy")})
    for i in range(30):
        _, _, term, trunc, info = env.step(np.zeros(4, dtype=np.float32))
        assert not term
        assert trunc == (i == 29)
    assert info["termination"] == "max_steps"
    env.close()


def test_flying_into_the_ground_is_a_crash():
    env = _env(altitude=2.0)
    env.reset(seed=0, options={"maneuver": SineManeuver(0.0, 0.1, "xy")})
    for _ in range(100):
        _, _, term, trunc, info = env.step(np.array([0, 0, -1, 0], dtype=np.float32))
        if term or trunc:
            break
    assert info["termination"] == "crash"
    assert info["truth"].chaser_position[2] < 0.5
    env.close()


@pytest.mark.parametrize("kwargs,match", [
    ({"distribution": "huge"}, "allowed nominal, low_amp, high_amp"),
    ({"dt": 0.0}, "scenario.dt=0.0"),
    ({"dt": 0.013}, "whole number of physics steps"),
    ({"max_steps": 0}, "max_steps"),
])
def test_bad_scenario_values_raise_naming_the_value(kwargs, match):
    with pytest.raises(ValueError, match=match):
        ScenarioConfig(**kwargs)


def test_negative_fov_is_refused_by_camera_config():
    from sim.camera import CameraConfig

    with pytest.raises(ValueError, match="hfov_deg=-60"):
        CameraConfig(hfov_deg=-60.0)


@pytest.mark.parametrize("build", ["direct", "from_dict"])
def test_the_egl_renderer_is_refused_with_the_allowed_one_named(build):
    """PyBullet's EGL plugin drew none of the scenery's meshes and crashed the process within an
    episode: a config asking for it must fail before anything renders, naming 'tiny'."""
    from controllers.typed_config import ConfigError, from_dict
    from sim.camera import CameraConfig

    with pytest.raises(ConfigError, match=r"camera.renderer='egl' is invalid: allowed 'tiny'"):
        CameraConfig(renderer="egl") if build == "direct" else from_dict(CameraConfig, {"renderer": "egl"}, "camera")
