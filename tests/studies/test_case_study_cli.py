"""The case-study command line: help, one-line errors with exit status 2, a small real run."""

import csv
import subprocess
from pathlib import Path

from cli_scripts import command

HERE = Path(__file__).resolve().parent


def _run(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    env = {"PYTHONPATH": str(HERE), "PATH": "/usr/bin:/bin"}
    return subprocess.run(command("case_study.py", *args), capture_output=True, text=True,
                          timeout=300, cwd=cwd, env=env)


def test_help_explains_every_option():
    out = _run("--help")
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


def test_unknown_controller_lists_known_ones(tmp_path):
    line = _one_line_error(_run("--controllers", "pid,nosuch", "--out", str(tmp_path / "o")))
    assert "unknown controller 'nosuch'" in line and "pid" in line
    assert not (tmp_path / "o").exists()  # nothing half-written


def test_unknown_distribution_lists_known_ones():
    line = _one_line_error(_run("--dist", "huge"))
    assert "huge" in line and "nominal" in line and "high_amp" in line


def test_bad_override_and_bad_values_are_one_line(tmp_path):
    assert "k_bogus" in _one_line_error(_run("--set", "pid.k_bogus=1", "--out", str(tmp_path / "a")))
    assert "episodes=0" in _one_line_error(_run("--episodes", "0", "--out", str(tmp_path / "b")))
    assert "does not exist" in _one_line_error(_run("--config", str(tmp_path / "missing.yaml")))
    bad = tmp_path / "bad.yaml"
    bad.write_text("env: [unclosed\n")
    assert "not valid YAML" in _one_line_error(_run("--config", str(bad)))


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
