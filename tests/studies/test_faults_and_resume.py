"""Faults inside episodes, resuming an interrupted study, and the same numbers on every executor."""

import json
import os
import shutil
import signal
import subprocess
import time
from pathlib import Path

import pytest
from cli_scripts import command
from study_files import csv_without_timing

from controllers.typed_config import ConfigError
from studies import StudySpec, run_study

HERE = Path(__file__).resolve().parent


def test_hang_solver_failure_and_lost_physics_fail_their_episodes_only(tmp_path):
    names = ("sample_controllers:HangsAtStep3", "sample_controllers:SolverFailsAtStep4",
             "sample_controllers:LosesPhysicsAtStep5", "pid")
    spec = StudySpec(controllers=names, episodes=2, max_steps=30, workers=1, step_budget_s=0.5)
    t0 = time.perf_counter()
    res = run_study(spec, tmp_path, progress=False)
    assert time.perf_counter() - t0 < 30  # the two 60 s hangs were cut at the 0.5 s budget
    hang, solver, lost, pid = (res.of(n) for n in names)
    assert all(r.failed and "step budget" in r.error and r.metrics["length"] == 2 for r in hang)
    assert all(r.failed and r.error.startswith("SolverFailureError: fatrop") for r in solver)
    assert all(r.failed and "physics server" in r.error.lower() for r in lost)
    assert all(not r.failed and r.metrics["length"] == 30 for r in pid)  # a fresh env after each loss
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["controllers"][names[0]]["failures"] == {"StepBudgetError": 2}
    assert summary["controllers"][names[1]]["failures"] == {"SolverFailureError": 2}
    assert summary["controllers"]["pid"]["failed"] == 0 and summary["controllers"]["pid"]["failures"] == {}


SMALL = dict(controllers=("pid", "sample_controllers:Hover"), distribution="high_amp", episodes=3, max_steps=40)


def test_a_study_resumes_from_its_journal_with_the_same_numbers(tmp_path):
    full = tmp_path / "full"
    run_study(StudySpec(**SMALL, workers=1), full, progress=False)
    part = tmp_path / "part"
    part.mkdir()
    shutil.copy(full / "study.json", part)
    lines = (full / "episodes.jsonl").read_text().splitlines(keepends=True)
    assert len(lines) == 6
    (part / "episodes.jsonl").write_text("".join(lines[:3]) + lines[3][:25])  # a crash mid-line
    res = run_study(StudySpec(**SMALL, workers=1), part, progress=False)
    assert res.resumed == 3
    assert len((part / "episodes.jsonl").read_text().splitlines()) == 6  # the fragment was dropped
    assert csv_without_timing(part / "episodes.csv") == csv_without_timing(full / "episodes.csv")


def test_a_different_study_in_the_same_folder_is_refused(tmp_path):
    run_study(StudySpec(**SMALL, workers=1), tmp_path, progress=False)
    with pytest.raises(ConfigError, match=r"different study \(env.scenario.max_steps: 40 there, 50 now\)"):
        run_study(StudySpec(**{**SMALL, "max_steps": 50}, workers=1), tmp_path, progress=False)


def _cli(out: Path, workers: int) -> list[str]:
    # SlowHover (20 ms an act) keeps the run several seconds long, so the interrupt lands mid-study
    return [*command("case_study.py"), "--dist", "high_amp", "--controllers", "pid,sample_controllers:SlowHover",
            "--episodes", "4", "--max-steps", "60", "--perception", "projected", "--workers", str(workers),
            "--out", str(out), "--quiet", "--no-plots"]


def _wait_for_lines(path: Path, n: int, proc: subprocess.Popen, timeout: float = 120) -> None:
    t0 = time.time()
    while time.time() - t0 < timeout:
        if path.exists() and len(path.read_text().splitlines()) >= n:
            return
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.05)
    raise AssertionError(f"{path} did not reach {n} lines")


def _env() -> dict:
    return {**os.environ, "PYTHONPATH": str(HERE)}


@pytest.mark.parametrize("how", ["ctrl-c", "killed worker"])
def test_an_interrupted_cli_study_leaves_a_consistent_folder_and_resumes(tmp_path, how):
    ref = tmp_path / "ref"
    assert subprocess.run(_cli(ref, 1), env=_env(), capture_output=True, timeout=300).returncode == 0
    out = tmp_path / "cut"
    # a background job of a non-interactive shell (CI under nohup, say) inherits SIGINT ignored, and
    # Python then installs no KeyboardInterrupt handler: give the child the default disposition back
    proc = subprocess.Popen(_cli(out, 1 if how == "ctrl-c" else 2), env=_env(), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    _wait_for_lines(out / "episodes.jsonl", 2, proc)
    if how == "ctrl-c":
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=120)
        assert proc.returncode == 130 and "rerun with the same --out to resume" in err
        assert not (out / "episodes.csv").exists()  # no final outputs from a partial study
        done = len((out / "episodes.jsonl").read_text().splitlines())
        assert 2 <= done < 8
        retry: list[str] = []
    else:  # the OOM killer's way: the episode it ran fails, the others finish, the status says so
        workers = subprocess.run(["pgrep", "-P", str(proc.pid)], capture_output=True, text=True).stdout.split()
        os.kill(int(workers[-1]), signal.SIGKILL)
        _, err = proc.communicate(timeout=120)
        assert proc.returncode == 4 and "1 of 8 episodes failed" in err and "--retry-failed" in err, err
        assert "killed by SIGKILL" in (out / "episodes.csv").read_text()
        kept = subprocess.run(_cli(out, 2), env=_env(), capture_output=True, text=True, timeout=300)
        assert kept.returncode == 4 and "resumed: 8 episodes" in kept.stdout  # not retried unless asked
        done, retry = 7, ["--retry-failed"]  # the seven that did not fail are kept
    again = subprocess.run(_cli(out, 2) + retry, env=_env(), capture_output=True, text=True, timeout=300)
    assert again.returncode == 0, again.stderr
    assert f"resumed: {done} episodes" in again.stdout
    assert csv_without_timing(out / "episodes.csv") == csv_without_timing(ref / "episodes.csv")


def test_ray_executor_gives_the_local_pool_s_numbers(tmp_path):
    pytest.importorskip("ray")
    spec = dict(SMALL, episodes=2)
    run_study(StudySpec(**spec, workers=2), tmp_path / "local", progress=False)
    run_study(StudySpec(**spec, workers=2, executor="ray"), tmp_path / "ray", progress=False)
    assert csv_without_timing(tmp_path / "ray" / "episodes.csv") == \
        csv_without_timing(tmp_path / "local" / "episodes.csv")
