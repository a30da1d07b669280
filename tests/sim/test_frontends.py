"""Rendered perception front-ends in the environment: the whole pipeline runs an episode."""

import numpy as np
import pytest

from controllers.base import ControllerContext
from controllers.registry import make
from sim import ActiveTrackingEnv, EnvConfig


@pytest.mark.parametrize("front_end", ["yolo_kcf", "yolo", "kcf"])
def test_full_pipeline_episode_runs_and_tracks_at_the_start(front_end):
    env = ActiveTrackingEnv(EnvConfig(perception=front_end))
    _, info = env.reset(seed=0)
    ctl = make("pid")
    sc = env.config.scenario
    ctl.reset(ControllerContext(sc.dt, env.intrinsics, sc.desired_distance, env.limits, 0))
    sources, errors = [], []
    for _ in range(40):
        _, _, term, trunc, info = env.step(env.command_to_action(ctl.act(info["measurement"])))
        m, truth = info["measurement"], info["truth"]
        sources.append(m.source)
        if m.box is not None and truth.box is not None:
            errors.append(np.hypot(*np.subtract(m.box.center, truth.box.center)))
        if term or trunc:
            break
    assert len(sources) == 40, "the target was lost within 4 s of a nominal start"
    # the target starts centred at 8 m: the real detector/tracker must find it within a few px
    assert np.median(errors) < 3.0
    expected = {"yolo_kcf": {"yolo", "kcf"}, "yolo": {"yolo"}, "kcf": {"yolo", "kcf"}}[front_end]
    assert set(sources) - {"none"} <= expected
    if front_end == "yolo_kcf":
        stats = env._perception.tracker.stats
        assert stats["kcf_accepts"] > stats["yolo_calls"]  # KCF carries most frames
    env.close()


def test_unknown_front_end_is_refused():
    with pytest.raises(ValueError, match="allowed projected, yolo, kcf, yolo_kcf"):
        EnvConfig(perception="sonar")


def test_ego_motion_gives_the_tracker_the_chasers_turn_and_only_yolo_kcf_takes_it():
    from dataclasses import replace

    from perception.pipeline import PipelineConfig

    config = EnvConfig(perception="yolo_kcf")
    env = ActiveTrackingEnv(replace(config, pipeline=PipelineConfig(ego_motion=True)))
    _, info = env.reset(seed=0)
    ctl = make("pid")
    sc = env.config.scenario
    ctl.reset(ControllerContext(sc.dt, env.intrinsics, sc.desired_distance, env.limits, 0))
    for _ in range(20):
        _, _, term, trunc, info = env.step(env.command_to_action(ctl.act(info["measurement"])))
        assert not (term or trunc)
    # every frame after the first comes with the camera's motion since the one before
    assert env._perception.tracker.stats["ego_motion_frames"] == 20
    env.close()
    # a tracker that takes no motion (YOLO alone) is given none: the default's ego_motion is YOLO-KCF's
    yolo = ActiveTrackingEnv(replace(EnvConfig(perception="yolo"), pipeline=PipelineConfig(ego_motion=True)))
    assert yolo._perception.intrinsics is None
    yolo.close()
