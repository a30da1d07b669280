"""Bad input to every command line: one line on stderr naming the value and what is allowed, exit
status 2, no traceback, and no output folder left behind.

The cases run through ``forked_cli``: one warm interpreter forks a real process per case (a cold
start costs about 5 s of imports each); one case runs cold as a user would start it."""

import hashlib
import json
import os
import shutil
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest
from cli_scripts import command, script
from forked_cli import run_many

from controllers.ppo import SHIPPED_POLICY
from sim.maneuvers import SineManeuver
from studies.harness.episode_log import ARRAY_SHAPES


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("inputs")
    (d / "bad.yaml").write_text("env: [unclosed\n")
    (d / "bad.pt").write_bytes(b"not torch weights")
    (d / "bad.npz").write_bytes(b"not an archive")
    (d / "empty.pt").write_bytes(b"")
    (d / "latin1.yaml").write_bytes("env:\n  wind: {enabled: false}  # r\xe9glage\n".encode("latin-1"))
    (d / "bad_line.yaml").write_text("env:\n  wind:\n    enabled: false\n   bad: [\n")
    os.mkfifo(d / "fifo.yaml")
    np.savez(d / "meta_only.npz", meta=np.array(json.dumps({"format": "chasebench-episode/1"})))
    meta = {"format": "chasebench-episode/1", "controller": "pid", "episode": 0, "seed": 0, "termination": "lost",
            "metrics": {}, "maneuver": {}, "desired_distance": 8.0, "dt": 0.1, "max_steps": 10, "image_size": [4, 3]}
    arrays = {k: np.zeros((5, *w)) for k, w in ARRAY_SHAPES.items()}
    arrays["box"] = np.zeros((4, 4))  # one row short
    np.savez(d / "short.npz", meta=np.array(json.dumps(meta)), **arrays)
    policy_files(d)
    return d


def policy_files(d: Path) -> None:
    """Broken PPO policies, each with a valid card: SB3 zips with a corrupt or missing ``policy.pth``,
    and a policy whose card is a FIFO (reading it would block forever)."""
    card = json.loads(SHIPPED_POLICY.with_suffix(".json").read_text())
    for name, entries in (("corrupt_pth", {"policy.pth": b"PK\x03\x04 not a torch file"}), ("no_pth", {})):
        with zipfile.ZipFile(d / f"{name}.zip", "w") as z:
            for entry, data in {"data": b"{}", **entries}.items():
                z.writestr(entry, data)
        # the card records these bytes, so what is refused is the content, not a swapped file
        digest = hashlib.sha256((d / f"{name}.zip").read_bytes()).hexdigest()
        (d / f"{name}.json").write_text(json.dumps({**card, "weights_sha256": digest}))
    shutil.copy(SHIPPED_POLICY, d / "fifo_card.pt")
    os.mkfifo(d / "fifo_card.json")


CASES = [
    ("case_study.py", ["--episodes", "-3"], "episodes=-3 is invalid: allowed 1 to 100000"),
    ("case_study.py", ["--episodes", "200000000"], "episodes=200000000 is invalid: allowed 1 to 100000"),
    ("case_study.py", ["--set", "env.camera.width=99999999999"], "camera size 99999999999x300 is invalid: allowed 1"),
    ("case_study.py", ["--set", "env.detector.weights={d}/empty.pt"], "{d}/empty.pt are unreadable"),
    ("case_study.py", ["--config", "{d}/latin1.yaml"], "latin1.yaml is not UTF-8 text"),
    ("case_study.py", ["--config", "{d}/bad_line.yaml"], "bad_line.yaml is not valid YAML at line 4"),
    ("case_study.py", ["--config", "{d}/fifo.yaml"], "fifo.yaml is not a regular file"),
    ("case_study.py", ["--controllers", "ppo", "--set", "ppo.policy={d}/corrupt_pth.zip"],
     "corrupt_pth.zip holds no readable weights"),
    ("case_study.py", ["--controllers", "ppo", "--set", "ppo.policy={d}/no_pth.zip"], "has no policy.pth entry"),
    ("case_study.py", ["--controllers", "ppo", "--set", "ppo.policy={d}/fifo_card.pt"],
     "fifo_card.json is not a regular file"),
    ("episode.py", ["--from", "{d}/meta_only.npz"], "lacks 'controller'"),
    ("episode.py", ["--from", "{d}/short.npz"], "array 'box' has shape (4, 4)"),
    ("case_study.py", ["--controllers", "pid,nosuch"], "unknown controller 'nosuch'"),
    ("case_study.py", ["--dist", "wild"], "unknown distribution 'wild': allowed nominal, low_amp, high_amp"),
    ("case_study.py", ["--set", "env.camera.hfov_deg=200"], "hfov_deg=200.0 is invalid: allowed 0 < hfov_deg < 180"),
    ("case_study.py", ["--set", "env.scenario.dt=-0.1"], "scenario.dt=-0.1 is invalid"),
    ("case_study.py", ["--set", "env.pipeline.threshold=0.6"], "set detector.threshold instead"),
    ("case_study.py", ["--perception", "yolo", "--set", "env.detector.name=nosuch"], "unknown detector 'nosuch'"),
    ("case_study.py", ["--perception", "yolo", "--set", "env.detector.name=ultralytics", "--set",
                       "env.detector.options.weights=/x.pt"], "needs the ultralytics package"),
    ("case_study.py", ["--perception", "yolo", "--set", "env.detector.name=ultralytics", "--set",
                       "env.detector.weights=/x.pt"], "give 'ultralytics' its settings as detector.options"),
    ("case_study.py", ["--config", "{d}/bad.yaml"], "not valid YAML"),
    ("case_study.py", ["--set", "env.detector.weights=/nope.pt"], "detector weights /nope.pt do not exist"),
    ("case_study.py", ["--set", "env.detector.weights={d}/bad.pt"], "not chasebench YOLO weights"),
    ("case_study.py", ["--step-budget", "0"], "step_budget_s=0.0 is invalid: allowed > 0"),
    ("case_study.py", ["--ray-address", "auto"], "ray_address needs executor 'ray'"),
    ("episode.py", ["--seed", "-1"], "--seed -1 is invalid: allowed >= 0"),
    ("episode.py", ["--max-steps", "0", "--perception", "projected"], "max_steps=0 is invalid: allowed >= 1"),
    ("episode.py", ["--from", "{d}/bad.npz"], "is unreadable"),
    ("tools/why_lost.py", ["{d}/bad.npz"], "is unreadable"),
    ("tools/why_lost.py", ["{d}/short.npz"], "array 'box' has shape (4, 4)"),
    ("train_ppo.py", ["--steps", "0"], "--steps 0 is invalid: allowed >= 1"),
    ("train_ppo.py", ["--selection-bar", "1.5"], "--selection-bar 1.5 is invalid: allowed a fraction"),
    ("control_analysis.py", ["--max-steps", "0"], "--max-steps 0 is invalid: allowed >= 1"),
    ("control_analysis.py", ["--model", "{d}/bad.yaml", "--no-sim"], "not valid YAML"),
    ("tune_pid.py", ["--evals", "-1"], "--evals=-1 is invalid: allowed >= 1"),
    ("tools/make_dataset.py", ["train", "--frames", "-5"], "-5"),
    ("train_detector.py", ["--lr", "-1"], "lr=-1.0"),
    ("tools/evaluate_detector.py", ["--weights", "{d}/bad.pt"], "not chasebench YOLO weights"),
    ("tools/calibrate_sensing.py", ["--weights", "/nope.pt"], "detector weights /nope.pt do not exist"),
    ("episode.py", ["--snapshot", "-1"], "--snapshot -1 is invalid: allowed a step >= 0"),
    ("episode.py", ["--snapshot", "3", "--video"], "without --from or --video"),
    ("case_study.py", ["--hardware", "gpu9000"], "invalid choice: 'gpu9000'"),
    ("latency_study.py", ["--hardware", "none,gpu9000"], "--hardware 'none,gpu9000' is invalid"),
    ("latency_study.py", ["--front-ends", "projected,sonar"], "--front-ends 'projected,sonar' is invalid"),
    ("latency_study.py", ["--episodes", "0"], "episodes=0 is invalid"),
    ("perception_study.py", ["--trackers", "yolo,sonar"], "--trackers 'yolo,sonar' is invalid"),
    ("perception_study.py", ["--weights", "{d}/bad.pt"], "not chasebench YOLO weights"),
    ("perception_study.py", ["--ego-set", "nosuch=1"], "--ego-set 'nosuch=1' is invalid: allowed KEY=VALUE"),
    ("perception_study.py", ["--ego-set", "physics_px=-3"], "physics_px, apce_ratio must be > 0"),
    ("perception_study.py", ["--kcf-set", "scale_step=0.5"], "kcf.scale_step=0.5, scale_weight=0.95: allowed"),
    ("perception_study.py", ["--kcf-set", "nosuch=1"], "--kcf-set 'nosuch=1' is invalid: allowed KEY=VALUE"),
]


def _args(argv: list[str], d) -> list[str]:
    return [a.replace("{d}", str(d)) for a in argv]


@pytest.fixture(scope="module")
def runs(files, tmp_path_factory):
    """Every case's process, run once: ``(result, its output folder)`` by case index."""
    root = tmp_path_factory.mktemp("cases")
    calls, outs = [], []
    for i, (name, argv, _) in enumerate(CASES):
        cwd = root / str(i)
        cwd.mkdir()
        outs.append(cwd / "out")
        calls.append((script(name), [*_args(argv, files), "--out", str(outs[-1])], cwd))
    return list(zip(run_many(calls), outs, strict=True))


def _assert_one_line_exit_2(proc: subprocess.CompletedProcess, needle: str, out) -> None:
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr, proc.stderr
    assert needle in proc.stderr
    assert not out.exists()  # nothing half-written


@pytest.mark.parametrize("case", range(len(CASES)), ids=[f"{c[0]}:{' '.join(c[1])}" for c in CASES])
def test_bad_input_is_one_line_and_exit_2(files, runs, case):
    proc, out = runs[case]
    _assert_one_line_exit_2(proc, CASES[case][2].replace("{d}", str(files)), out)


def test_a_cold_start_refuses_bad_input_as_the_forked_cases_do(files, tmp_path):
    """The forked runner is a shortcut: one case as a user runs it, in a fresh interpreter."""
    name, argv, needle = CASES[0]
    out = tmp_path / "out"
    proc = subprocess.run([*command(name, *_args(argv, files)), "--out", str(out)], capture_output=True,
                          text=True, timeout=180, cwd=tmp_path)
    _assert_one_line_exit_2(proc, needle, out)


def test_a_sine_maneuver_refuses_a_non_positive_frequency():
    with pytest.raises(ValueError, match="frequency=0 is invalid: allowed a finite value > 0 Hz"):
        SineManeuver(5.0, 0, "xy")
    with pytest.raises(ValueError, match="plane='xz'"):
        SineManeuver(5.0, 0.1, "xz")
