"""The fixed-seed regression study behind ``metrics.json`` and its comparison tolerances.

Refresh the goldens when a change is meant to move them (say why in the commit):

    python tests/goldens/golden_study.py

Tolerances: on one machine the study is bit-exact (same seed and config give the same numbers).
They absorb floating-point differences across platforms (Bullet and numpy builds, SIMD paths),
which nudge the trajectories; a behaviour change moves the metrics by more, and
``test_goldens.py`` shows that a 30 % change of one PID gain is caught.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from controllers.registry import BENCHMARK
from studies import StudySpec, run_study

HERE = Path(__file__).resolve().parent
GOLDEN_FILE = HERE / "metrics.json"
SPEC = dict(distribution="nominal", episodes=3, max_steps=300, seed=0, workers=1, perception="projected")
# metric -> (absolute tolerance, relative tolerance)
TOLERANCES = {
    "length": (3.0, 0.0),
    "avg_distance": (0.0, 0.02),
    "mean_range_error": (0.1, 0.0),
    "in_view_fraction": (0.02, 0.0),
    "detection_rate": (0.02, 0.0),
    "mean_centering_error_px": (2.0, 0.0),
    "control_effort": (0.0, 0.05),
}


def golden_metrics(controller: str, config: dict | None = None) -> list[dict]:
    spec = StudySpec(controllers=(controller,), controller_config={controller: config} if config else {}, **SPEC)
    res = run_study(spec, out=None, progress=False)
    return [{"episode": r.episode, "termination": r.termination,
             **{k: r.metrics[k] for k in TOLERANCES}} for r in res.episodes]


def main() -> int:
    goldens = {name: golden_metrics(name) for name in BENCHMARK}
    GOLDEN_FILE.write_text(json.dumps({"spec": SPEC, "controllers": goldens}, indent=2) + "\n")
    print(f"wrote {GOLDEN_FILE} for {', '.join(goldens)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
