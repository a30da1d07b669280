"""Does a faster perception front-end track better? Episode length and distance against front-end x
hardware profile x controller, with perception latency and dropped frames in the loop.

    python studies/latency_study.py --dist nominal
    python studies/latency_study.py --dist high_amp --front-ends yolo,yolo_kcf --hardware none,rpi5 --episodes 25
    python studies/latency_study.py --dist low_amp --front-ends projected --controllers pid,ekf_ibvs,mpc \
        --hardware none,orin_nano,rpi5,slow_detector --episodes 6 --seed 600

Each (front-end, profile) pair is a case study in --out/<dist>/<front-end>__<profile>/ (resumable,
paired seeds across pairs); the script then writes latency_summary.md (median [IQR] per cell),
latency_summary.json and a grouped box plot of episode length per controller.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from controllers.atomic_files import write_text_atomic
from controllers.registry import resolve
from sim.compute import PROFILES
from sim.front_end_names import FRONT_ENDS
from sim.scenarios import distribution, label
from studies.harness.cli import OneLineParser, output_folder, run_cli

CELL_METRICS = ("length", "avg_distance", "perception_age_s", "frames_dropped")


def _names(raw: str, allowed: Any, what: str) -> list[str]:
    names = [n.strip() for n in raw.split(",") if n.strip()]
    bad = [n for n in names if n not in allowed]
    if bad or not names:
        raise ValueError(f"--{what} {raw!r} is invalid: allowed a comma-separated subset of {', '.join(allowed)}")
    return names


def cell(summary: dict[str, Any], controller: str, metric: str) -> dict[str, float]:
    """The study summary's median and quartiles of one metric (``studies.harness.results``)."""
    entry = summary["controllers"][controller]["metrics"][metric]
    if entry is None:
        return {"median": math.nan, "q1": math.nan, "q3": math.nan}
    return {k: entry[k] for k in ("median", "q1", "q3")}


def plot(table: dict[str, Any], controllers: list[str], pairs: list[tuple[str, str]], path: Path, title: str) -> Path:
    from studies.figures import pyplot as plt
    from studies.figures.box_plots import boxes

    fig, axes = plt.subplots(1, len(controllers), figsize=(1.0 + 0.9 * len(pairs) * len(controllers), 4.0),
                             squeeze=False, sharey=True)
    for ax, name in zip(axes[0], controllers, strict=True):
        boxes(ax, [table[f"{fe}__{hw}"]["lengths"][name] for fe, hw in pairs], [f"{fe}\n{hw}" for fe, hw in pairs])
        ax.set_title(name, fontsize=9)
        ax.tick_params(axis="x", labelsize=7, rotation=90)
        ax.grid(axis="y", alpha=0.3)
    axes[0][0].set_ylabel("Episode length (steps)")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def parser() -> OneLineParser:
    p = OneLineParser(prog="latency_study.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--dist", default="nominal",
                   help="scenario distribution: a shipped name or a scenario file's path (default: nominal)")
    p.add_argument("--controllers", default="pid,ekf_ibvs,mpc,ppo", help="comma-separated controllers")
    p.add_argument("--front-ends", default="yolo,kcf,yolo_kcf",
                   help="comma-separated front-ends: rendered ones, or projected (the detector error model, "
                        "priced as one whole-frame detector call per frame)")
    p.add_argument("--hardware", default="none,laptop,rpi5,slow_detector",
                   help=f"comma-separated profiles from: {', '.join(PROFILES)}")
    p.add_argument("--episodes", type=int, default=25, help="episodes per cell (default: 25)")
    p.add_argument("--max-steps", type=int, default=1000, help="step limit (default: 1000)")
    p.add_argument("--seed", type=int, default=0, help="episode i uses seed SEED+i in every cell")
    p.add_argument("--workers", type=int, default=0, help="worker processes (default: one per core)")
    p.add_argument("--out", type=Path, default=Path("runs") / "latency_study", help="output folder")
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    distribution(args.dist)  # a bad name or file is refused before the heavy imports
    from studies.harness.exit_status import study_exit_status
    from studies.harness.run import run_study
    from studies.harness.spec import StudySpec

    controllers = [c.strip() for c in args.controllers.split(",") if c.strip()]
    for name in controllers:
        resolve(name)
    front_ends = _names(args.front_ends, list(FRONT_ENDS), "front-ends")
    profiles = _names(args.hardware, PROFILES, "hardware")
    pairs = [(fe, hw) for fe in front_ends for hw in profiles]
    specs = {f"{fe}__{hw}": StudySpec(controllers=tuple(controllers), distribution=args.dist, episodes=args.episodes,
                                      max_steps=args.max_steps, perception=fe, seed=args.seed, workers=args.workers,
                                      hardware=hw)
             for fe, hw in pairs}  # every spec is checked before the first episode runs
    base = output_folder(args.out) / label(args.dist)
    table: dict[str, Any] = {}
    episodes = []
    for key, spec in specs.items():
        res = run_study(spec, base / key, progress=not args.quiet)
        episodes += res.episodes
        table[key] = {"cells": {c: {m: cell(res.summary, c, m) for m in CELL_METRICS} for c in controllers},
                      "lengths": {c: [r.metrics["length"] for r in res.of(c) if not r.failed] for c in controllers},
                      "tracked": {c: sum(r.termination == "max_steps" for r in res.of(c)) for c in controllers}}
    lines = [f"{args.dist}: {args.episodes} episodes per cell, {args.max_steps} max steps, seeds "
             f"{args.seed}-{args.seed + args.episodes - 1} (median [q1, q3])", "",
             "| controller | front-end | hardware | length | avg distance (m) | perception age (s) | frames dropped | "
             "tracked to the end |", "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for c in controllers:
        for fe, hw in pairs:
            t = table[f"{fe}__{hw}"]
            m = t["cells"][c]
            fmt = {k: f"{v['median']:.3g} [{v['q1']:.3g}, {v['q3']:.3g}]" for k, v in m.items()}
            lines.append(f"| {c} | {fe} | {hw} | {fmt['length']} | {fmt['avg_distance']} | "
                         f"{m['perception_age_s']['median']:.3f} | {m['frames_dropped']['median']:.2f} | "
                         f"{t['tracked'][c]}/{args.episodes} |")
    report = "\n".join(lines) + "\n"
    write_text_atomic(base / "latency_summary.md", report)
    write_text_atomic(base / "latency_summary.json", json.dumps(table, indent=2) + "\n")
    figure = plot(table, controllers, pairs, base / "latency_length.png",
                  f"{args.dist}: episode length by front-end and hardware profile")
    print(report)
    print(f"wrote {base / 'latency_summary.md'} and {figure}")
    return study_exit_status("latency_study.py", episodes)  # 4 when episodes failed


if __name__ == "__main__":
    run_cli("latency_study.py", main, on_interrupt="finished episodes are kept: rerun with the same --out to resume")
