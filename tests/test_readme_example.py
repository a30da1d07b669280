"""The README's "add a controller" example runs as written, next to the PID."""

import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_controller_example_runs(tmp_path, monkeypatch):
    text = README.read_text()
    match = re.search(r"<!-- example: add-controller -->\s*```python\n(.*?)```", text, re.S)
    assert match, "README lost its add-controller example"
    module = tmp_path / "my_controllers.py"
    module.write_text(match.group(1))
    monkeypatch.syspath_prepend(str(tmp_path))
    from studies import StudySpec, run_study

    res = run_study(StudySpec(controllers=("pid", "my_controllers:TurnToTarget"), episodes=1, max_steps=60,
                              workers=1), out=None, progress=False)
    mine = res.of("my_controllers:TurnToTarget")[0]
    assert not mine.failed, mine.error
    assert mine.metrics["length"] > 10


def test_readme_plugin_command_runs_from_the_plugin_s_folder(tmp_path):
    """The command as the README writes it, run beside my_controllers.py with no PYTHONPATH (the
    current folder is importable, as with python -m), with two spawned workers that must see it too."""
    import os
    import shlex
    import subprocess

    from cli_scripts import command

    text = README.read_text()
    example = re.search(r"<!-- example: add-controller -->\s*```python\n(.*?)```", text, re.S).group(1)
    (tmp_path / "my_controllers.py").write_text(example)
    written = re.search(r"```bash\n(python studies/case_study.py --controllers pid,my_controllers:\S+.*?)\n```",
                        text, re.S).group(1)
    argv = shlex.split(written)
    argv[:2] = command("case_study.py")
    small = ["--episodes", "2", "--max-steps", "30", "--perception", "projected", "--workers", "2", "--quiet",
             "--no-plots", "--out", str(tmp_path / "out")]
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    proc = subprocess.run(argv + small, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    rows = (tmp_path / "out" / "episodes.csv").read_text().splitlines()
    mine = [r for r in rows if r.startswith("my_controllers:TurnToTarget,")]
    assert len(mine) == 2 and all(r.split(",")[-2] == "0" for r in mine)  # failed = 0: found and flown
    assert all(float(r.split(",")[6]) == 30 for r in mine)  # length: every step flown


def test_readme_detector_example_runs_through_the_command_line(tmp_path):
    """The README's detector, written to my_detectors.py, flies a study from that folder: the class is
    found, built, and the PID keeps the target with it (seed 1: the README says 300 of 300 steps)."""
    import csv
    import os
    import shlex
    import subprocess

    from cli_scripts import command

    text = README.read_text()
    example = re.search(r"<!-- example: add-detector -->\s*```python\n(.*?)```", text, re.S).group(1)
    (tmp_path / "my_detectors.py").write_text(example)
    written = re.search(r"```bash\n(python studies/case_study.py [^\n]*my_detectors:\S+)\n```", text).group(1)
    argv = command("case_study.py") + shlex.split(written)[2:]
    small = ["--seed", "1", "--episodes", "1", "--max-steps", "150", "--workers", "1", "--quiet", "--no-plots",
             "--out", str(tmp_path / "out")]
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    proc = subprocess.run(argv + small, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    row = next(csv.DictReader((tmp_path / "out" / "episodes.csv").open()))
    assert row["failed"] == "0" and float(row["length"]) == 150
    assert float(row["in_view_fraction"]) > 0.9 and float(row["detection_rate"]) > 0.9
