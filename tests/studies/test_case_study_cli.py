"""The case-study command line: help, one-line errors with exit status 2, a small real run.

Help and errors run through ``forked_cli`` (a real process each, forked from one warm interpreter);
the small study runs cold, as a user starts it."""

import csv
import subprocess
from pathlib import Path

import pytest
from cli_scripts import command, script
from forked_cli import run_many

HERE = Path(__file__).resolve().parent
ENV = {"PYTHONPATH": str(HERE), "PATH": "/usr/bin:/bin"}


def _run(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(command("case_study.py", *args), capture_output=True, text=True,
                          timeout=300, cwd=cwd, env=ENV)


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    """The help and the bad-input calls below, run once: their processes by name, and the folder."""
    d = tmp_path_factory.mktemp("quick")
    (d / "bad.yaml").write_text("env: [unclosed\n")
    calls = {"help": ["--help"], "controller": ["--controllers", "pid,nosuch", "--out", str(d / "o")],
             "dist": ["--dist", "huge"], "override": ["--set", "pid.k_bogus=1", "--out", str(d / "a")],
             "episodes": ["--episodes", "0", "--out", str(d / "b")],
             "missing": ["--config", str(d / "missing.yaml")], "yaml": ["--config", str(d / "bad.yaml")]}
    runs = run_many([(script("case_study.py"), argv, d) for argv in calls.values()], env=ENV)
    return dict(zip(calls, runs, strict=True)), d


def test_help_explains_every_option(quick):
    out = quick[0]["help"]
    assert out.returncode == 0
    for opt in ("--dist", "--controllers", "--episodes", "--max-steps", "--perception", "--workers",
                "--seed", "--out", "--set", "--config", "--save-episodes", "--hardware", "--executor",
                "--ray-address", "--step-budget"):
        assert opt in out.stdout


def _one_line_error(out: subprocess.CompletedProcess) -> str:
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1, out.stderr
    assert "Traceback" not in out.stderr
    return lines[0]


def test_unknown_controller_lists_known_ones(quick):
    runs, d = quick
    line = _one_line_error(runs["controller"])
    assert "unknown controller 'nosuch'" in line and "pid" in line
    assert not (d / "o").exists()  # nothing half-written


def test_unknown_distribution_lists_known_ones(quick):
    line = _one_line_error(quick[0]["dist"])
    assert "huge" in line and "nominal" in line and "high_amp" in line


def test_bad_override_and_bad_values_are_one_line(quick):
    runs, d = quick
    assert "k_bogus" in _one_line_error(runs["override"])
    assert "episodes=0" in _one_line_error(runs["episodes"])
    assert "does not exist" in _one_line_error(runs["missing"])
    assert "not valid YAML" in _one_line_error(runs["yaml"])
    assert not (d / "a").exists() and not (d / "b").exists()


def test_small_study_runs_with_a_user_controller(tmp_path):
    out = _run("--dist", "high_amp", "--controllers", "pid,sample_controllers:Hover", "--episodes", "2",
               "--max-steps", "50", "--workers", "1", "--out", str(tmp_path / "cs"), "--quiet",
               "--set", "pid.k_psi=1.5", "--set", "env.wind.enabled=false")
    assert out.returncode == 0, out.stderr
    assert "| pid |" in out.stdout and "box_length" in out.stdout
    rows = list(csv.DictReader((tmp_path / "cs" / "episodes.csv").read_text().splitlines()))
    assert len(rows) == 4
    config = (tmp_path / "cs" / "config.yaml").read_text()
    assert "k_psi: 1.5" in config and "enabled: false" in config
