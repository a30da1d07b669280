"""The README's plug-in example runs exactly as the README writes it, from a folder outside the clone."""

import csv
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"


def example(name: str, language: str) -> str:
    match = re.search(rf"<!-- example: {name} -->\s*```{language}\n(.*?)```", README.read_text(), re.S)
    assert match, f"README lost its {name} example"
    return match.group(1)


def test_readme_controller_example_flies_beside_the_pid(tmp_path, monkeypatch):
    (tmp_path / "my_controllers.py").write_text(example("add-controller", "python"))
    monkeypatch.syspath_prepend(str(tmp_path))
    from studies import StudySpec, run_study

    res = run_study(StudySpec(controllers=("pid", "my_controllers:TurnToTarget"), episodes=1, max_steps=60,
                              workers=1), out=None, progress=False)
    mine = res.of("my_controllers:TurnToTarget")[0]
    assert not mine.failed, mine.error
    assert mine.metrics["length"] > 10  # it turned toward the target: not lost within 2.5 s of the start


def test_readme_plugin_command_runs_as_written_from_a_folder_outside_the_clone(tmp_path):
    """The command line as written, in the folder that holds my_controllers.py, with the environment
    active (its bin first on PATH) and no PYTHONPATH: the console command finds the plug-in there and so
    do its worker processes; the study lands in the default runs/case_study/<dist> of that folder."""
    assert ROOT not in tmp_path.parents
    (tmp_path / "my_controllers.py").write_text(example("add-controller", "python"))
    line = example("plug-in-command", "bash").strip()
    argv = shlex.split(line)
    assert argv[:2] == ["chasebench", "case-study"] and "--episodes" in argv
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    proc = subprocess.run(argv, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    out = tmp_path / "runs" / "case_study" / "nominal"
    rows = list(csv.DictReader((out / "episodes.csv").open()))
    episodes = int(argv[argv.index("--episodes") + 1])
    mine = [r for r in rows if r["controller"] == "my_controllers:TurnToTarget"]
    assert len(mine) == episodes and len(rows) == 2 * episodes  # both controllers, every episode
    assert all(r["failed"] == "0" for r in mine), [r["error"] for r in mine]  # found, built and flown
    assert (out / "summary.json").is_file() and (out / "survival.png").is_file()
