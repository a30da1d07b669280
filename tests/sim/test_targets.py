"""Every shipped target flies through the target's autopilot: no jumps, its speed within its limits,
the same numbers for the same seed; the evasive one reacts to the chaser, the replay follows its file."""

import math

import numpy as np
import pytest

from controllers.typed_config import ConfigError
from sim.scenarios import distribution
from sim.targets.base import BodyState
from sim.targets.evasive import Evasive, EvasiveDistribution
from sim.targets.replay import Replay, ReplayDistribution, read_trajectory, trajectory_path
from studies.harness.replay import replay

NEW_TARGETS = ("line", "circle", "smooth_random", "figure_eight", "helix", "replay_weave", "replay_climb_turn",
               "evasive_mild", "evasive_medium", "evasive_hard")
STEPS = 120


def _fly(name: str, seed: int = 0):
    seen = {"speed": [], "position": [], "limit": None}

    def observe(env, info):
        seen["limit"] = env.maneuver.max_speed
        seen["speed"].append(float(np.linalg.norm(info["truth"].target_velocity)))
        seen["position"].append(np.array(info["truth"].target_position))

    log = replay("pid", name, seed, "projected", STEPS, observer=observe)
    return log, seen


@pytest.mark.parametrize("name", NEW_TARGETS)
def test_a_target_flies_without_jumps_within_its_speed_limit(name):
    log, seen = _fly(name)
    assert log.meta["termination"] != "failed", log.meta
    limit = seen["limit"]
    assert math.isfinite(limit) and max(seen["speed"]) <= 1.15 * limit + 0.3, (max(seen["speed"]), limit)
    steps = np.linalg.norm(np.diff(np.array(seen["position"]), axis=0), axis=1)
    assert steps.max() <= (1.15 * limit + 0.3) * 0.1 + 1e-6  # no teleport: each 0.1 s step within the speed
    again, _ = _fly(name)
    assert again.meta["maneuver"] == log.meta["maneuver"]
    np.testing.assert_array_equal(again.arrays["target_position"], log.arrays["target_position"])


def test_the_evasive_target_reacts_to_where_the_chaser_is():
    target = Evasive.draw(EvasiveDistribution(), np.random.default_rng(0))
    own = BodyState((8.0, 0.0, 50.0), (0.0, 0.0, 0.0), 0.0)
    behind = target.command(1.0, own, BodyState((0.0, 0.0, 50.0), (0.0, 0.0, 0.0), 0.0))
    beside = target.command(1.0, own, BodyState((8.0, -8.0, 50.0), (0.0, 0.0, 0.0), 0.0))
    assert not np.allclose(behind, beside)
    assert behind[0] > 0 and beside[1] > 0  # away from the chaser, whichever side it is on
    fast = target.command(1.0, BodyState((8.0, 0.0, 50.0), (0.0, 0.0, 0.0), 0.0),
                          BodyState((0.0, 0.0, 50.0), (0.0, 0.0, 0.0), 0.0))
    assert np.linalg.norm(fast) <= 2.0 * 0.5 + 1e-9  # one response time of max_accel from rest


def test_the_replay_follows_its_file_from_the_targets_start():
    samples = read_trajectory(trajectory_path("weave.csv"))
    target = Replay.draw(ReplayDistribution(path="weave.csv"), np.random.default_rng(0))
    start = BodyState((8.0, 0.0, 50.0), (0.0, 0.0, 0.0), 0.0)
    target.reset(start, BodyState((0.0, 0.0, 50.0), (0.0, 0.0, 0.0), 0.0))
    pos, _ = target.reference(10.0)
    k = int(np.searchsorted(samples[:, 0], 10.0))
    np.testing.assert_allclose(pos, samples[k, 1:4] - samples[0, 1:4] + start.position, atol=1e-9)
    log, _ = _fly("replay_weave")
    flown = log.arrays["target_position"]
    shift = flown[0] - samples[0, 1:4]
    # the drawn start time shifts the path; the flown path stays within a metre of it
    t0 = log.meta["maneuver"]["start_time"]
    ref = np.array([[np.interp(t0 + t, samples[:, 0], samples[:, i]) for i in (1, 2, 3)]
                    for t in log.arrays["t"]]) - np.array([np.interp(t0, samples[:, 0], samples[:, i])
                                                           for i in (1, 2, 3)]) + flown[0]
    assert np.abs(flown - ref).max() < 1.0, shift


@pytest.mark.parametrize("text,needle", [
    ("t,x,y,z\n0,0,0,50\n1,1,0,50\n1,2,0,50\n", "line 4: t=1.0 is invalid: allowed a time after the previous"),
    ("t,x,y\n0,0,0\n", "header 't,x,y' is invalid: allowed t,x,y,z or t,x,y,z,yaw"),
    ("t,x,y,z\n0,0,0,50\n1,nan,0,50\n", "line 3: x=nan is invalid: allowed a finite number"),
    ("t,x,y,z\n0,0,0,50\n", "holds 1 samples: allowed at least 2"),
])
def test_a_bad_trajectory_file_is_refused_by_line_and_field(tmp_path, text, needle):
    (tmp_path / "path.csv").write_text(text)
    (tmp_path / "scenario.yaml").write_text(f"target: replay\nparameters: {{path: {tmp_path / 'path.csv'}}}\n")
    with pytest.raises(ConfigError, match=needle.replace(".", r"\.").replace("(", r"\(")):
        distribution(str(tmp_path / "scenario.yaml"))
