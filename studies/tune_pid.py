"""Tune the IBVS-PID gains at the design point A = 5 m/s, f = 0.1 Hz (the paper tuned there).

    python studies/tune_pid.py --episodes 8 --max-steps 600 --evals 200 --seed 1000

Nelder-Mead over the logarithms of the proportional and derivative gains, on a fixed set of
seeds (``design`` distribution: A and f fixed, plane XY or YZ drawn per seed), projected
perception. The objective rewards tracking time first, then range keeping and centring:

    cost = -mean(length / max_steps) + 0.1 * mean(|d - d*|) / d* + 0.1 * mean(centring px) / half-diagonal

A flown evaluation costs about -1 to 1. One in which any episode failed (the controller raised, hung
or returned a non-finite command, or its worker died: no metrics to score) costs ``FAILED_COST``
(1000), the worst value, so Nelder-Mead moves away from those gains and never compares a NaN; where
the target was in view in no episode, the centring term is its worst, 0.1 (a centre in view is at
most a half-diagonal from the image centre).

The seeds (1000...) are apart from the case studies' (0...). The best gains are printed and
written to --out as YAML; the defaults in ``controllers/pid.py`` come from the command above.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import yaml
from scipy.optimize import minimize

from controllers.atomic_files import write_text_atomic
from studies.harness.cli import OneLineParser, fail, run_cli

if TYPE_CHECKING:  # the episode code: loaded by main() once the arguments are read
    from studies.harness.executors import WorkerPool
    from studies.harness.rollout import EpisodeResult
    from studies.harness.spec import StudySpec

TUNED = ("k_psi", "kd_psi", "k_y", "k_z", "kd_z", "k_x", "kd_x")
# hand-set starting point (not the current defaults, so the command reproduces them)
INITIAL = {"k_psi": 1.6, "kd_psi": 0.05, "k_y": 0.6, "k_z": 1.0, "kd_z": 0.1, "k_x": 0.8, "kd_x": 0.2}
FAILED_COST = 1000.0  # an evaluation with a failed episode: far above any flown one's cost


def evaluation_cost(results: Sequence[EpisodeResult], max_steps: int, dstar: float,
                    half_diag: float) -> tuple[float, float]:
    """(cost, fraction of steps tracked) of one evaluation's episodes, in the module's formula; a
    failed episode (or one with no steps to score) makes the cost ``FAILED_COST``, the worst value."""
    m = [r.metrics for r in results]
    length = float(np.mean([x["length"] for x in m])) / max_steps
    if any(r.failed or not x["length"] > 0 for r, x in zip(results, m, strict=True)):
        return FAILED_COST, length
    range_err = float(np.mean([x["mean_range_error"] for x in m])) / dstar
    seen = [x["mean_centering_error_px"] for x in m if math.isfinite(x["mean_centering_error_px"])]
    centring = float(np.mean(seen)) / half_diag if seen else 1.0  # never in view: the worst centring
    cost = -length + 0.1 * range_err + 0.1 * centring
    return (cost, length) if math.isfinite(cost) else (FAILED_COST, length)


def objective_factory(spec: StudySpec, pool: WorkerPool):
    half_diag = math.hypot(spec.env_config().camera.width, spec.env_config().camera.height) / 2
    dstar = spec.env_config().scenario.desired_distance
    from studies.harness.run import tasks

    history: list[tuple[float, dict[str, float]]] = []

    def objective(log_gains: np.ndarray) -> float:
        gains = {k: float(math.exp(v)) for k, v in zip(TUNED, log_gains, strict=True)}
        todo = tasks(dataclasses.replace(spec, controller_config={"pid": gains}))
        results = sorted(pool.run(todo), key=lambda r: r.episode)  # sums in one order: the same cost
        cost, length = evaluation_cost(results, spec.max_steps, dstar, half_diag)
        history.append((cost, gains))
        print(f"eval {len(history):3d}  cost {cost:+.4f}  length {length:.3f}  "
              + " ".join(f"{k}={v:.3g}" for k, v in gains.items()), flush=True)
        return cost

    return objective, history


def parser() -> OneLineParser:
    p = OneLineParser(prog="tune_pid.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--episodes", type=int, default=8, help="episodes per evaluation (default: 8)")
    p.add_argument("--max-steps", type=int, default=600, help="steps per episode (default: 600)")
    p.add_argument("--evals", type=int, default=80, help="objective evaluations (default: 80)")
    p.add_argument("--seed", type=int, default=1000, help="first episode seed (default: 1000)")
    p.add_argument("--workers", type=int, default=0, help="worker processes (default: one per core)")
    p.add_argument("--out", type=Path, default=Path("runs/tune_pid/best.yaml"), help="where the best gains go")
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    if args.evals < 1:
        fail("tune_pid.py", f"--evals={args.evals} is invalid: allowed >= 1")
    from studies.harness.executors import WorkerPool
    from studies.harness.spec import StudySpec

    spec = StudySpec(controllers=("pid",), distribution="design", episodes=args.episodes,
                     max_steps=args.max_steps, seed=args.seed, workers=args.workers)
    x0 = np.log([INITIAL[k] for k in TUNED])
    with WorkerPool(min(spec.worker_count, spec.episodes)) as pool:
        objective, history = objective_factory(spec, pool)
        minimize(objective, x0, method="Nelder-Mead",
                 options={"maxfev": args.evals, "initial_simplex": x0 + np.vstack([np.zeros(len(x0)),
                                                                                  0.5 * np.eye(len(x0))])})
    cost, gains = min(history, key=lambda h: h[0])
    text = yaml.safe_dump({"cost": cost, "pid": gains, "command": "chasebench tune-pid "
                           f"--episodes {args.episodes} --max-steps {args.max_steps} --evals {args.evals} "
                           f"--seed {args.seed}"}, sort_keys=False)
    write_text_atomic(args.out, text)
    print(f"\nbest cost {cost:+.4f}\n{text}wrote {args.out}")
    return 0


if __name__ == "__main__":
    run_cli("tune_pid.py", main)
