"""Studies stop cleanly: workers die with their parent, SIGTERM is a Ctrl-C, an interrupt does not
wait for the running episodes, and plugin code that exits or interrupts fails only its episodes."""

import os
import signal
import subprocess
import time
from pathlib import Path

import pytest
from cli_scripts import command

from studies import StudySpec, run_study

HERE = Path(__file__).resolve().parent
PROMPT_S = 15  # an episode below lasts 40 s (2000 steps x 20 ms): stopping within 15 s did not wait for it


def _long_study(out: Path, workers: int) -> subprocess.Popen:
    cmd = [*command("case_study.py"), "--controllers", "sample_controllers:SlowHover", "--episodes", "4",
           "--max-steps", "2000", "--dist", "low_amp", "--perception", "projected", "--workers", str(workers),
           "--out", str(out), "--quiet", "--no-plots"]
    return subprocess.Popen(cmd, env={**os.environ, "PYTHONPATH": str(HERE)}, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def _children(pid: int) -> list[int]:
    out = subprocess.run(["pgrep", "-P", str(pid)], capture_output=True, text=True).stdout
    return [int(p) for p in out.split()]


def _alive(pid: int) -> bool:
    """Running (a zombie waiting for a reaper that a container may not have counts as gone)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError, IndexError):
        return False
    return state != "Z"


def _workers_started(proc: subprocess.Popen, n: int, timeout: float = 120) -> list[int]:
    """The parent's children once ``n`` of them run episodes (spawned workers take seconds to import)
    and the study has begun: its fingerprint (``study.json``) is written after the CLI's signal
    handlers are installed, so a signal sent earlier would test Python's default, not the CLI (seen
    with three training runs on the two cores: the CLI took more than 8 s to import)."""
    out = Path(proc.args[proc.args.index("--out") + 1])
    t0 = time.time()
    while time.time() - t0 < timeout:
        assert proc.poll() is None, proc.communicate()
        kids = _children(proc.pid)
        if len(kids) >= n and (out / "study.json").exists() and time.time() - t0 > 8:
            return kids
        time.sleep(0.2)
    raise AssertionError("the workers did not start")


def _wait_gone(pids: list[int], timeout: float) -> list[int]:
    t0 = time.time()
    while time.time() - t0 < timeout and any(_alive(p) for p in pids):
        time.sleep(0.1)
    return [p for p in pids if _alive(p)]


def test_a_killed_parent_leaves_no_workers(tmp_path):
    proc = _long_study(tmp_path / "out", workers=2)
    kids = _workers_started(proc, 2)
    proc.kill()
    proc.wait(timeout=10)
    # they poll their parent every 0.5 s once started; a worker still importing when the parent dies
    # (seen with the machine three times oversubscribed) checks its parent's pid right after: 30 s
    assert _wait_gone(kids, timeout=30) == []


@pytest.mark.parametrize("signum, code, word", [(signal.SIGTERM, 143, "terminated (SIGTERM)"),
                                                (signal.SIGINT, 130, "interrupted")])
@pytest.mark.parametrize("workers", [1, 2])
def test_sigterm_and_ctrl_c_stop_promptly_with_one_line(tmp_path, signum, code, word, workers):
    proc = _long_study(tmp_path / "out", workers=workers)
    kids = _workers_started(proc, workers if workers > 1 else 0)
    t0 = time.time()
    proc.send_signal(signum)
    _, err = proc.communicate(timeout=60)
    assert time.time() - t0 < PROMPT_S
    assert proc.returncode == code and err.count("\n") == 1 and word in err, err
    assert "rerun with the same --out to resume" in err
    assert _wait_gone(kids, timeout=10) == []
    assert not (tmp_path / "out" / "episodes.csv").exists()


@pytest.mark.parametrize("workers", [1, 2])
def test_plugin_code_that_exits_or_interrupts_fails_its_episodes_and_the_study_goes_on(tmp_path, workers):
    names = ("sample_controllers:ExitsAtStep3", "sample_controllers:InterruptsAtStep3", "pid")
    res = run_study(StudySpec(controllers=names, episodes=2, max_steps=20, workers=workers), tmp_path,
                    progress=False)
    exits, interrupts, pid = (res.of(n) for n in names)
    assert all(r.failed and r.error.startswith("SystemExit: 0") and r.metrics["length"] == 2 for r in exits)
    assert all(r.failed and r.error.startswith("KeyboardInterrupt") for r in interrupts)
    assert all(not r.failed and r.metrics["length"] == 20 for r in pid)
    assert (tmp_path / "episodes.csv").read_text().count("\n") == 7  # header + 6 episodes


def test_a_cli_study_with_a_plugin_calling_sys_exit_writes_its_outputs(tmp_path):
    cmd = [*command("case_study.py"), "--controllers", "pid,sample_controllers:ExitsAtStep3", "--episodes", "1",
           "--max-steps", "10", "--perception", "projected", "--workers", "1", "--out", str(tmp_path), "--quiet",
           "--no-plots"]
    proc = subprocess.run(cmd, env={**os.environ, "PYTHONPATH": str(HERE)}, capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 4 and "1 of 2 episodes failed" in proc.stderr, proc.stderr  # 4: episodes failed
    rows = (tmp_path / "episodes.csv").read_text().splitlines()
    assert len(rows) == 3 and "SystemExit: 0" in rows[2]


def test_a_worker_whose_parent_died_before_it_started_exits():
    # the race behind workers left alive with PPid 1: the parent is gone by the time the pool
    # initializer runs, so the initializer must compare with the pid the parent handed it
    import sys

    code = "from studies.harness.stopping import init_worker; init_worker(2**22 + 12345); print('alive')"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60,
                          cwd=HERE.parents[1])
    assert done.returncode == 1 and "alive" not in done.stdout
