"""Case studies 1 and 2 of the paper: paired episodes per controller on a sine-maneuver distribution.

    python studies/case_study.py --dist high_amp
    python studies/case_study.py --dist nominal --controllers pid,my_pkg.ctl:MyController --episodes 50

Writes episodes.csv, summary.json (medians with bootstrap intervals, kept to the end with Wilson
intervals, paired tests between every two controllers), config.yaml, box plots (PNG and PDF) of
episode length and average distance and the survival curves into --out; prints a median [IQR] table,
the paired tests and where the files went.
"""

from __future__ import annotations

from pathlib import Path

from controllers.registry import BENCHMARK, REFERENCE
from sim.compute import PROFILES
from sim.front_end_names import FRONT_ENDS
from sim.scenarios import distribution, label
from studies.harness.cli import (
    OneLineParser,
    add_override_args,
    output_folder,
    run_cli,
    study_metrics,
    study_selection,
)
from studies.harness.episode_log import SAVE_CHOICES
from studies.harness.executor_names import EXECUTORS
from studies.harness.exit_status import study_exit_status

TABLE_METRICS = ("length", "avg_distance", "mean_range_error", "in_view_fraction", "act_median_ms")


def parser() -> OneLineParser:
    p = OneLineParser(prog="case_study.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--dist", default="nominal",
                   help="scenario distribution: a shipped name (the paper's nominal A~N(5,1), low_amp A~N(1,1), "
                        "high_amp A~N(10,1), f~N(0.1,0.05) in these; design A=5, f=0.1 exactly; other targets: "
                        "line, circle, helix, ...) or a path to a scenario file (.yaml) (default: nominal)")
    p.add_argument("--controllers", default=",".join(BENCHMARK),
                   help="comma-separated controller names or module:Class paths (default: the benchmark's, "
                        f"{','.join(BENCHMARK)}; add {REFERENCE} for the privileged reference, whose kept "
                        "episodes label the feasible ones)")
    p.add_argument("--episodes", type=int, default=25, help="episodes per controller (default: 25, as the paper)")
    p.add_argument("--max-steps", type=int, default=1000, help="step limit of an episode (default: 1000 = 100 s)")
    p.add_argument("--perception", default="yolo_kcf", choices=list(FRONT_ENDS),
                   help="perception front-end: yolo_kcf (the paper's system, on rendered frames; default), yolo, "
                        "kcf, or projected (no rendering: the detector error model, fast)")
    p.add_argument("--hardware", default="none", choices=list(PROFILES),
                   help="perception compute profile: results reach the controller after their cost in simulated "
                        "time, busy frames are dropped (default: none = no latency, as the paper's simulation)")
    p.add_argument("--workers", type=int, default=0,
                   help="worker processes, or Ray CPUs for a local Ray (default: 0 = one per core)")
    p.add_argument("--executor", default="local", choices=list(EXECUTORS),
                   help="local process pool (default) or ray (pip install 'chasebench[ray]')")
    p.add_argument("--ray-address", default=None, help="an existing Ray cluster, e.g. ray://head:10001 or auto")
    p.add_argument("--step-budget", type=float, default=1.0,
                   help="seconds an act() may take before its episode fails as hung (default: 1.0)")
    p.add_argument("--seed", type=int, default=0, help="episode i uses seed SEED+i for every controller (default: 0)")
    p.add_argument("--out", type=Path, default=None,
                   help="output folder (default: runs/case_study/<dist>)")
    p.add_argument("--retry-failed", action="store_true",
                   help="resuming into --out, run again the episodes recorded there as failed (default: keep them)")
    p.add_argument("--save-episodes", default="none", choices=list(SAVE_CHOICES),
                   help="keep per-step logs (episodes/*.npz, for studies/episode.py --from): the worst or best "
                        "episode of each controller, all, or none (default: none)")
    p.add_argument("--metric", dest="metrics", action="append", default=[], metavar="MODULE:FUNCTION",
                   help="a user metric recorded beside the built-in ones (repeatable; also a 'metrics:' list "
                        "in --config)")
    p.add_argument("--no-plots", action="store_true", help="skip the figures")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    add_override_args(p)
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    distribution(args.dist)  # a bad name or file is refused before the heavy imports below
    from studies.harness.results import comparisons_table, summary_table
    from studies.harness.run import run_study
    from studies.harness.spec import StudySpec

    controllers, env_overrides, overrides = study_selection(args.controllers, args.config, args.overrides)
    spec = StudySpec(
        controllers=controllers, distribution=args.dist, episodes=args.episodes, max_steps=args.max_steps,
        perception=args.perception, hardware=args.hardware, seed=args.seed, workers=args.workers, env=env_overrides,
        controller_config=overrides, save_episodes=args.save_episodes, step_budget_s=args.step_budget,
        executor=args.executor, ray_address=args.ray_address, metrics=study_metrics(args.config, args.metrics),
    )
    out = output_folder(args.out or Path("runs") / "case_study" / label(args.dist))
    results = run_study(spec, out, progress=not args.quiet, retry_failed=args.retry_failed)
    if not args.no_plots:
        from studies.figures.case_figures import case_figures

        title = f"{label(spec.distribution)}, {spec.episodes} episodes, {spec.perception} perception"
        scenario = spec.env_config().scenario
        results.paths.update(case_figures(results.episodes, spec.controllers, results.summary, title, out,
                                          scenario.desired_distance, scenario.dt))
    if results.resumed:
        print(f"resumed: {results.resumed} episodes were already in {out}")
    print(f"\n{label(args.dist)}: {args.episodes} episodes x {len(controllers)} controllers, "
          f"{args.max_steps} max steps, {args.perception} perception (median [q1, q3])\n")
    print(summary_table(results.summary, TABLE_METRICS))
    if len(controllers) > 1:
        print("\npaired on the same seeds (Wilcoxon, exact McNemar, log-rank; p Holm-corrected over the table)\n")
        print(comparisons_table(results.summary))
    print("\nwrote:")
    for key, path in results.paths.items():
        print(f"  {key:<14} {path}")
    return study_exit_status("case_study.py", results.episodes)  # 4 when episodes failed


if __name__ == "__main__":
    run_cli("case_study.py", main, on_interrupt="finished episodes are kept: rerun with the same --out to resume")
