"""The env against the gymnasium and SB3 checkers, determinism, and isolation of clients."""

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import sim
from sim import ActiveTrackingEnv, DiscreteActions


def test_registered_env_passes_gymnasium_checker_without_warnings():
    env = gym.make(sim.ENV_ID)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped)
    env.close()


def test_discrete_wrapper_passes_sb3_checker_without_warnings():
    env = DiscreteActions(ActiveTrackingEnv())
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sb3_check_env(env)
    env.close()


def _rollout(env: ActiveTrackingEnv, seed: int, steps: int) -> np.ndarray:
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    rows = []
    for _ in range(steps):
        obs, reward, term, trunc, info = env.step(rng.uniform(-1, 1, 4).astype(np.float32))
        t = info["truth"]
        rows.append(np.concatenate((t.chaser_position, t.target_position, obs, [reward])))
        if term or trunc:
            break
    return np.array(rows)


def test_same_seed_gives_identical_trajectories():
    env = ActiveTrackingEnv()
    a = _rollout(env, 5, 60)
    b = _rollout(env, 5, 60)
    assert a.shape == b.shape
    np.testing.assert_array_equal(a, b)
    c = _rollout(env, 6, 60)
    assert not np.array_equal(a[: len(c)], c[: len(a)])
    env.close()


def test_two_envs_in_one_process_match_one_alone():
    alone = ActiveTrackingEnv()
    expected = _rollout(alone, 9, 40)
    alone.close()
    e1, e2 = ActiveTrackingEnv(), ActiveTrackingEnv()
    assert e1.world.client != e2.world.client
    e1.reset(seed=9)
    e2.reset(seed=123)
    rng = np.random.default_rng(9)
    rows = []
    for _ in range(len(expected)):
        obs, reward, _, _, info = e1.step(rng.uniform(-1, 1, 4).astype(np.float32))
        e2.step(np.ones(4, dtype=np.float32))  # interleaved steps of the other env
        t = info["truth"]
        rows.append(np.concatenate((t.chaser_position, t.target_position, obs, [reward])))
    np.testing.assert_array_equal(np.array(rows), expected)
    e1.close()
    e2.close()


def test_action_is_clipped_to_limits_and_nan_is_refused():
    env = ActiveTrackingEnv()
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.array([5.0, -5.0, 0.5, 9.0], dtype=np.float32))
    cmd = info["command"]
    lim = env.limits
    assert (cmd.vx, cmd.vy, cmd.vz, cmd.yaw_rate) == pytest.approx((lim.vx, -lim.vy, 0.5 * lim.vz, lim.yaw_rate))
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([np.nan, 0, 0, 0]))
    env.close()


def test_discrete_actions_follow_the_paper_table():
    env = DiscreteActions(ActiveTrackingEnv())
    lim = env.unwrapped.limits
    turn_left = env.action(2) * env.unwrapped.limits.as_array()
    assert turn_left[3] == pytest.approx(np.radians(30.0))  # 30 deg/s, left positive
    top_right = env.action(8)
    assert top_right[1] < 0 and top_right[2] > 0  # right is -y in FLU, top is +z
    assert env.action(0)[0] * lim.vx == pytest.approx(lim.vx)
    assert not env.action(12).any()
    with pytest.raises(ValueError, match=r"0\.\.12"):
        env.action(13)
    env.close()


def test_render_returns_the_fpv_frame():
    env = ActiveTrackingEnv(render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    cam = env.config.camera
    assert frame.shape == (cam.height, cam.width, 3) and frame.dtype == np.uint8
    assert frame.std() > 5  # ground, sky and scenery, not a blank image
    env.close()
