"""Results are a function of seed and configuration only: workers frozen and resumed at random, as a
loaded machine would, give the same episodes as an undisturbed run, the MPC and a reactive target
included."""

import os
import random
import signal
import subprocess
import threading
import time

import pytest
from study_files import csv_without_timing

from studies import StudySpec, run_study

# 0.25 s freezes are five times the MPC's 50 ms wall-clock budget: while that budget decided fallbacks,
# a freeze that fell inside a solve changed that MPC episode
FREEZE_S = 0.25
SPEC = dict(controllers=("mpc", "pid"), episodes=2, max_steps=150, workers=2)


def _freeze_workers_at_random(parent: int, stop: threading.Event, frozen: list[int]) -> None:
    rng = random.Random(0)
    while not stop.is_set():
        kids = subprocess.run(["pgrep", "-P", str(parent)], capture_output=True, text=True).stdout.split()
        if kids:
            pid = int(rng.choice(kids))
            try:
                os.kill(pid, signal.SIGSTOP)
                time.sleep(FREEZE_S)
                os.kill(pid, signal.SIGCONT)
                frozen.append(pid)
            except ProcessLookupError:
                pass
        time.sleep(rng.uniform(0.0, 0.1))


@pytest.mark.parametrize("distribution", ["nominal", "evasive_hard"])  # evasive: it reacts to the chaser
def test_frozen_and_resumed_workers_give_the_undisturbed_episodes(tmp_path, distribution):
    spec = StudySpec(**SPEC, distribution=distribution)
    run_study(spec, tmp_path / "idle", progress=False)
    stop, frozen = threading.Event(), []
    freezer = threading.Thread(target=_freeze_workers_at_random, args=(os.getpid(), stop, frozen))
    freezer.start()
    try:
        run_study(spec, tmp_path / "loaded", progress=False)
    finally:
        stop.set()
        freezer.join()
    assert len(frozen) >= 10  # the loaded run really was disturbed, many times
    assert csv_without_timing(tmp_path / "loaded" / "episodes.csv") == \
        csv_without_timing(tmp_path / "idle" / "episodes.csv")
