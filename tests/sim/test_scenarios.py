"""Scenario distributions as files: the paper's draws unchanged, every shipped file valid, bad files refused."""

import math
import re

import numpy as np
import pytest

from sim.scenarios import (
    ScenarioFileError,
    UnknownDistributionError,
    builtin_targets,
    distribution,
    shipped,
)
from sim.targets.base import BodyState, Target
from sim.targets.sine import SineDistribution

# the paper's sine draws, written out as the parameters their scenario files must hold
PAPER = {"nominal": SineDistribution(5.0, 1.0), "low_amp": SineDistribution(1.0, 1.0),
         "high_amp": SineDistribution(10.0, 1.0), "design": SineDistribution(5.0, 0.0, 0.1, 0.0)}
STILL = BodyState((0.0, 0.0, 50.0), (0.0, 0.0, 0.0), 0.0)


@pytest.mark.parametrize("name", sorted(PAPER))
def test_the_paper_files_draw_exactly_the_old_distributions(name):
    loaded = distribution(name)
    assert loaded.config == PAPER[name]
    for seed in range(200):
        assert loaded.sample(np.random.default_rng(seed)) == PAPER[name].sample(np.random.default_rng(seed))


def test_every_shipped_scenario_loads_and_draws_the_same_target_for_the_same_seed():
    assert shipped()[:4] == ["nominal", "low_amp", "high_amp", "design"]
    for name in shipped():
        d = distribution(name)
        a, b = d.sample(np.random.default_rng(3)), d.sample(np.random.default_rng(3))
        assert isinstance(a, Target) and a.describe() == b.describe(), name
        v = a.command(1.0, STILL, BodyState((-8.0, 0.0, 50.0), (0.0, 0.0, 0.0), 0.0))
        assert len(v) == 3 and all(math.isfinite(c) for c in v), name


def test_built_in_targets_are_found_by_listing_the_package():
    assert {"sine", "line", "circle", "smooth_random", "figure_eight", "helix"} <= set(builtin_targets())


def test_a_scenario_file_by_path_and_its_bad_forms(tmp_path):
    good = tmp_path / "slow_line.yaml"
    good.write_text("target: line\nparameters: {speed_min: 0.5, speed_max: 1.0}\n")
    assert distribution(str(good)).config.speed_max == 1.0
    cases = {
        "nan.yaml": ("target: sine\nparameters: {amp_mean: .nan, amp_std: 1}\n", "parameters.amp_mean"),
        "negative.yaml": ("target: line\nparameters: {speed_min: -1}\n",
                          "parameters.speed_min=-1.0 is invalid: allowed a finite number > 0 m/s"),
        "climb.yaml": ("target: line\nparameters: {speed_min: 0.5, climb_max: 0.8}\n",  # a climb above the speed
                       "parameters.climb_max=0.8 is invalid: allowed <= speed_min (0.5 m/s)"),
        "key.yaml": ("target: line\nparameters: {sped: 1}\n", "unknown config key parameters.sped"),
        "top.yaml": ("target: line\nparams: {}\n", "unknown key 'params': allowed target, parameters"),
        "target.yaml": ("target: warp\n", "unknown target 'warp'"),
        "malformed.yaml": ("target: [line\n", "scenario file .*malformed.yaml is not valid YAML at line 2"),
    }
    for file, (text, needle) in cases.items():
        (tmp_path / file).write_text(text)
        pattern = needle if ".*" in needle else re.escape(needle)
        with pytest.raises(ScenarioFileError, match=pattern):
            distribution(str(tmp_path / file))
    with pytest.raises(UnknownDistributionError, match="no such scenario file"):
        distribution(str(tmp_path / "missing.yaml"))
    with pytest.raises(UnknownDistributionError, match="unknown distribution 'huge': allowed nominal, low_amp"):
        distribution("huge")
