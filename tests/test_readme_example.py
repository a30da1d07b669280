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
