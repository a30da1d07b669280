"""The ``chasebench`` console command: every subcommand answers --help and argument errors before
torch, pybullet or casadi load, names itself ``chasebench <sub>``, and the command line as a user
types it works from a folder outside the clone with a plug-in controller beside them."""

import os
import subprocess
import sys
from pathlib import Path

import pytest
from cli_scripts import ROOT, command

from chasebench import __version__
from chasebench.console import COMMANDS

CONSOLE = Path(sys.executable).with_name("chasebench")
HEAVY = ("torch", "pybullet", "casadi")


def _console(*args: str, cwd: Path | None = None, profile: bool = False) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    if profile:
        env["PYTHONPROFILEIMPORTTIME"] = "1"
    return subprocess.run([str(CONSOLE), *args], capture_output=True, text=True, timeout=120, cwd=cwd or ROOT,
                          env=env)


def _imported(stderr: str) -> set[str]:
    """The top-level packages named in a ``PYTHONPROFILEIMPORTTIME`` profile."""
    return {line.rsplit("|", 1)[1].strip().split(".")[0] for line in stderr.splitlines()
            if line.startswith("import time:") and line.count("|") == 2}


def _messages(stderr: str) -> list[str]:
    return [line for line in stderr.splitlines() if not line.startswith("import time:")]


def test_the_console_script_is_installed():
    assert CONSOLE.is_file(), f"no {CONSOLE}: pip install -e . puts it there"


def test_version_is_the_package_s():
    proc = _console("--version")
    assert proc.returncode == 0 and proc.stdout == f"chasebench {__version__}\n"


def test_help_lists_every_subcommand_with_its_summary():
    proc = _console("--help", profile=True)
    assert proc.returncode == 0
    for name, cmd in COMMANDS.items():
        assert f"  {name}" in proc.stdout and cmd.summary in proc.stdout, name
    assert not _imported(proc.stderr) & set(HEAVY)


@pytest.mark.parametrize("argv", [["nope"], ["--bogus"], []], ids=["unknown", "bad-option", "no-command"])
def test_a_bad_command_line_is_one_line_and_exit_2(argv):
    proc = _console(*argv)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1, proc.stderr
    assert proc.stderr.startswith("chasebench: error: ") and proc.stdout == ""


@pytest.mark.parametrize("name", list(COMMANDS))
def test_every_subcommand_s_help_is_its_own_and_loads_nothing_heavy(name):
    """No subcommand is skipped: a module that does not exist fails here."""
    proc = _console(name, "--help", profile=True)
    assert proc.returncode == 0, _messages(proc.stderr)
    assert proc.stdout.startswith(f"usage: chasebench {name} "), proc.stdout[:200]
    assert "--help" in proc.stdout
    heavy = _imported(proc.stderr) & set(HEAVY)
    assert not heavy, f"chasebench {name} --help imported {sorted(heavy)}"


def test_a_bad_choice_is_one_line_and_exit_2_before_anything_heavy_loads():
    proc = _console("case-study", "--dist", "nope", profile=True)
    assert proc.returncode == 2
    [line] = _messages(proc.stderr)
    assert line.startswith("chasebench case-study: error: unknown distribution 'nope': allowed nominal, low_amp, "
                           "high_amp, design, "), line
    assert line.endswith("or a path to a scenario file (.yaml)"), line
    assert not _imported(proc.stderr) & set(HEAVY)


def test_the_script_s_help_loads_nothing_heavy_either():
    proc = subprocess.run([*command("case_study.py"), "--help"], capture_output=True, text=True, timeout=120,
                          env={**os.environ, "PYTHONPROFILEIMPORTTIME": "1"})
    assert proc.returncode == 0 and proc.stdout.startswith("usage: case_study.py ")
    assert not _imported(proc.stderr) & set(HEAVY)


PLUGIN = """
from dataclasses import dataclass

from controllers.base import Controller, Measurement, VelocityCommand


@dataclass(frozen=True)
class TurnConfig:
    gain: float = 1.5


class TurnToTarget(Controller):
    name = "turn"
    Config = TurnConfig

    def act(self, m: Measurement) -> VelocityCommand:
        if m.box is None:
            return VelocityCommand()
        bearing = (m.box.center[0] - m.intrinsics.cx) / m.intrinsics.fx
        return VelocityCommand(yaw_rate=-self.config.gain * bearing)
"""


def test_a_plug_in_beside_the_user_is_found_by_the_console_and_its_workers(tmp_path):
    """From a folder outside the clone holding my_controllers.py, with no PYTHONPATH: the plug-in
    resolver finds the module in the current folder (searched after the installed packages, so it
    cannot shadow them; the console leaves sys.path as it is), in the two spawned workers too."""
    assert ROOT not in tmp_path.parents
    (tmp_path / "my_controllers.py").write_text(PLUGIN)
    proc = _console("case-study", "--controllers", "pid,my_controllers:TurnToTarget", "--episodes", "2",
                    "--perception", "projected", "--max-steps", "30", "--workers", "2", "--no-plots", "--quiet",
                    "--out", str(tmp_path / "out"), cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    rows = (tmp_path / "out" / "episodes.csv").read_text().splitlines()
    header = rows[0].split(",")
    mine = [dict(zip(header, r.split(","), strict=True)) for r in rows[1:] if r.startswith("my_controllers:")]
    assert len(mine) == 2 and all(r["failed"] == "0" for r in mine), mine  # found and flown by the workers
    assert all(float(r["length"]) == 30 for r in mine)
