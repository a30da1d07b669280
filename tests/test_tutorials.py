"""Every tutorial of the documentation site runs as written, at the small size it shows.

A tutorial marks the code a reader is meant to run: ``<!-- tutorial: file NAME -->`` before a fenced
block writes that block to NAME, and ``<!-- tutorial: run -->`` before a ``python`` or ``bash`` block
runs it. Each tutorial runs in a fresh folder outside the clone, its blocks in order, the way a reader
with the virtual environment active would run them: shell blocks through bash with the venv's commands
first on PATH (``chasebench``, ``python``), python blocks as scripts run in that folder, and no
PYTHONPATH, so a plug-in module is found because it sits in the current folder. Blocks without a
marker (the full-size commands, an entry-point snippet) are shown, not run.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

TUTORIALS = Path(__file__).resolve().parents[1] / "docs" / "tutorials"
MARKED = re.compile(r"<!-- tutorial: (run|file [\w./-]+) -->\s*\n```(\w+)[^\n]*\n(.*?)^```", re.S | re.M)
TIMEOUT_S = 240

#: what each tutorial's blocks must have left behind, beyond running without an error
EXPECTED = {
    "controller.md": ["runs/turn/episodes.csv", "runs/turn/summary.json"],
    "detector.md": ["runs/blob/episodes.csv", "runs/every_other/episodes.csv"],
    "maneuver.md": ["runs/sidestep/episodes.csv", "runs/sidestep/summary.json"],
    "study.md": ["runs/high_amp/summary.json", "runs/high_amp/box_length.png", "runs/high_amp/survival.png",
                 "runs/pid_episode/timeseries.png"],
    "tune-pid.md": ["runs/tune_pid/best.yaml", "pid_gains.yaml", "runs/tuned/summary.json"],
    "ppo.md": ["runs/my_recipe_s0/policy.pt", "runs/shipped/policy.pt", "runs/shipped/policy.json",
               "runs/ppo_study/episodes.csv"],
    "distill.md": ["runs/tiny/progress.csv", "runs/tiny/selection.json", "runs/shipped/student.pt",
                   "runs/shipped/student.json", "runs/student_study/episodes.csv"],
    "ray.md": ["runs/on_ray/episodes.csv", "runs/local/episodes.csv"],
}


@dataclass(frozen=True)
class Block:
    action: str  # "run" or "file NAME"
    language: str
    code: str


def blocks(page: Path) -> list[Block]:
    return [Block(action, language, code) for action, language, code in MARKED.findall(page.read_text())]


def tutorial_pages() -> list[Path]:
    return sorted(p for p in TUTORIALS.glob("*.md") if p.name != "index.md")


def reader_env(folder: Path) -> dict[str, str]:
    """The environment of a reader with the venv active: its bin folder first on PATH, no PYTHONPATH.
    Where the venv predates the console script (an editable install not yet refreshed), a
    ``chasebench`` that runs ``python -m chasebench`` stands in for it."""
    venv_bin = str(Path(sys.executable).parent)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PATH"] = os.pathsep.join([venv_bin, env.get("PATH", "")])
    env["MPLBACKEND"] = "Agg"
    if shutil.which("chasebench", path=env["PATH"]) is None:
        shim = folder / ".bin"
        shim.mkdir()
        (shim / "chasebench").write_text(f'#!/bin/sh\nexec "{sys.executable}" -m chasebench "$@"\n')
        (shim / "chasebench").chmod(0o755)
        env["PATH"] = os.pathsep.join([str(shim), env["PATH"]])
    return env


def run_block(block: Block, index: int, folder: Path, scripts: Path, env: dict[str, str]) -> None:
    """A python block runs in ``folder`` as a script of its own, kept in ``scripts`` (so the reader's
    folder holds only what the tutorial writes; a study's spawned workers import the main module
    again, so a reader's script guards its study with ``if __name__ == "__main__":``, and so must the
    tutorial); a shell block through bash, stopping at the first failing command."""
    if block.language == "python":
        script = scripts / f"block_{index}.py"
        script.write_text(block.code)
        argv, stdin = [sys.executable, str(script)], None
    elif block.language in ("bash", "sh", "shell"):
        argv, stdin = ["bash", "-euo", "pipefail", "-s"], block.code
    else:
        raise AssertionError(f"a run block must be python or bash, not {block.language}")
    proc = subprocess.run(argv, input=stdin, cwd=folder, env=env, capture_output=True, text=True,
                          timeout=TIMEOUT_S)
    assert proc.returncode == 0, f"block failed ({proc.returncode}):\n{block.code}\n--- stderr\n{proc.stderr[-3000:]}"


def test_every_tutorial_is_checked_here():
    """A new tutorial page needs its expected outputs listed, so it cannot run unchecked."""
    assert sorted(p.name for p in tutorial_pages()) == sorted(EXPECTED)


@pytest.mark.parametrize("page", tutorial_pages(), ids=lambda p: p.stem)
def test_tutorial_runs_as_written(page, tmp_path):
    found = blocks(page)
    assert any(b.action == "run" for b in found), f"{page.name} marks no block to run"
    folder, scripts = tmp_path / "reader", tmp_path / "blocks"
    folder.mkdir()
    scripts.mkdir()
    env = reader_env(tmp_path)
    for index, block in enumerate(found):
        if block.action == "run":
            run_block(block, index, folder, scripts, env)
        else:
            name = block.action.split(" ", 1)[1]
            (folder / name).parent.mkdir(parents=True, exist_ok=True)
            (folder / name).write_text(block.code)
    missing = [name for name in EXPECTED[page.name] if not (folder / name).is_file()]
    assert not missing, f"{page.name} ran but did not write {missing}"
