"""Look at one episode: trajectory and time-series figures, and optionally an FPV video with the overlay.

    chasebench episode --controller pid --dist high_amp --seed 3 --video
    chasebench episode --from runs/case_study/high_amp/episodes/pid_ep003.npz
    chasebench episode --snapshot 40 --perception projected --out docs/assets   # docs/assets/fpv.png

A study's episode i ran with seed SEED+i (episodes.csv has the seed column); replaying that
seed with the study's controller, distribution, perception and step limit gives the same episode
(``studies.harness.replay``).
``--from`` plots a log a study kept (``case_study.py --save-episodes``) without re-running.
Writes into --out: episode.npz (the per-step log), trajectory.png, timeseries.png, metrics.json,
and with --video episode.mp4 (plus a few PNG stills of it). ``--snapshot STEP`` writes only fpv.png:
the FPV frame after STEP control steps (0: the reset's; the last one when the episode ends sooner)
with the true box (green) and the perceived box (orange), upscaled 2x.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from controllers.atomic_files import write_text_atomic
from controllers.registry import resolve
from sim.compute import PROFILES
from sim.front_end_names import FRONT_ENDS
from sim.scenarios import distribution, label
from studies.harness import episode_log
from studies.harness.cli import OneLineParser, add_override_args, collect_overrides, output_folder, run_cli


def parser() -> OneLineParser:
    p = OneLineParser(prog="episode.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--controller", default="pid", help="controller name or module:Class (default: pid)")
    p.add_argument("--dist", default="nominal",
                   help="scenario distribution: a shipped name or a scenario file's path (default: nominal)")
    p.add_argument("--seed", type=int, default=0, help="episode seed (a study's episode i: its seed + i)")
    p.add_argument("--perception", default="yolo_kcf", choices=list(FRONT_ENDS),
                   help="perception front-end (default: yolo_kcf, as case_study.py)")
    p.add_argument("--max-steps", type=int, default=1000, help="step limit (default: 1000, as case_study.py)")
    p.add_argument("--hardware", default="none", choices=list(PROFILES),
                   help="perception compute profile, as the study's --hardware (default: none)")
    p.add_argument("--step-budget", type=float, default=1.0,
                   help="seconds an act() may take, as the study's --step-budget (default: 1.0)")
    p.add_argument("--video", action="store_true", help="also write episode.mp4 of the FPV view with the overlay")
    p.add_argument("--stills", type=int, default=4, help="PNG stills taken from the video (default: 4)")
    p.add_argument("--from", dest="source", type=Path, default=None,
                   help="plot a saved episode log (.npz) instead of running one")
    p.add_argument("--snapshot", type=int, default=None, metavar="STEP",
                   help="write only fpv.png: the FPV frame after STEP control steps with the true (green) and "
                        "perceived (orange) boxes, 2x (for a page)")
    p.add_argument("--out", type=Path, default=None, help="output folder (default: runs/episode/<name>)")
    add_override_args(p)
    return p


def _replay_with_video(args: Any, overrides: dict[str, Any], video: Path | None) -> episode_log.EpisodeLog:
    """The episode, with its FPV video written on the way when asked (removed again on a failure)."""
    from studies.figures.episode_video import EpisodeVideo
    from studies.harness.replay import replay

    writer = EpisodeVideo(video) if video else None
    try:
        log = replay(args.controller, args.dist, args.seed, args.perception, args.max_steps, overrides,
                     observer=writer, step_budget_s=args.step_budget, hardware=args.hardware)
    except BaseException:
        if writer:
            writer.abort()
        raise
    if writer:
        writer.close()
    return log


def _snapshot(args: Any, out: Path, overrides: dict[str, Any]) -> int:
    """``--snapshot``: the episode flown up to the frame, which alone is written."""
    from studies.figures.fpv_snapshot import FpvSnapshot
    from studies.harness.replay import replay

    snapshot = FpvSnapshot(args.snapshot)
    replay(args.controller, args.dist, args.seed, args.perception, max(1, min(args.max_steps, args.snapshot)),
           overrides, observer=snapshot, step_budget_s=args.step_budget, hardware=args.hardware)
    path = snapshot.save(out / "fpv.png")
    print(f"wrote {path} (t = {snapshot.t:.1f} s, distance {snapshot.distance:.1f} m)")
    return 0


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    distribution(args.dist)  # a bad name or file is refused before the heavy imports
    if args.snapshot is not None and (args.snapshot < 0 or args.source is not None or args.video):
        raise ValueError(f"--snapshot {args.snapshot} is invalid: allowed a step >= 0, without --from or --video")
    if args.source is not None:
        log = episode_log.load(args.source)
        out = output_folder(args.out or args.source.with_suffix(""))
    else:
        resolve(args.controller)
        if args.seed < 0:
            raise ValueError(f"--seed {args.seed} is invalid: allowed >= 0")
        if args.stills < 0:
            raise ValueError(f"--stills {args.stills} is invalid: allowed >= 0")
        name = f"{args.controller.replace(':', '_')}_{label(args.dist)}_{args.perception}_s{args.seed}"
        out = output_folder(args.out or Path("runs") / "episode" / name)
        overrides = collect_overrides(args.config, args.overrides)
        if args.snapshot is not None:
            return _snapshot(args, out, overrides)
        log = _replay_with_video(args, overrides, out / "episode.mp4" if args.video else None)
        episode_log.save(out / "episode.npz", log)
    from studies.figures.episode_plots import timeseries_figure, trajectory_figure
    from studies.figures.episode_video import stills

    out.mkdir(parents=True, exist_ok=True)
    written = [trajectory_figure(log, out / "trajectory.png"), timeseries_figure(log, out / "timeseries.png")]
    write_text_atomic(out / "metrics.json", json.dumps({k: log.meta[k] for k in ("controller", "seed", "termination",
                                                                                  "metrics")}, indent=2) + "\n")
    written.append(out / "metrics.json")
    if args.source is None and args.video:
        written += [out / "episode.mp4", *stills(out / "episode.mp4", args.stills, out)]
    m = log.meta["metrics"]
    print(f"{log.meta['controller']} seed {log.meta['seed']}: {log.steps} steps, {log.meta['termination']}, "
          f"avg distance {m['avg_distance']:.2f} m, mean centring {m['mean_centering_error_px']:.1f} px")
    for path in written:
        print(f"  {path}")
    return 0


if __name__ == "__main__":
    run_cli("episode.py", main)
