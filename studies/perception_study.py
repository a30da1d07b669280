"""The paper's perception study: YOLO, KCF and YOLO-KCF (the paper's flowchart and chasebench's
default) on the evaluation sequences.

    python studies/perception_study.py --data data/detector/eval --out runs/perception_study

The default --data is a cache: when it is absent the seeded evaluation set
(``make_dataset.py eval --seed 900000``) is rendered there first, which takes a few minutes once.

For every sequence (4 maneuvers x 2 backgrounds, filmed by an imperfect operator) each tracker
starts fresh and sees the frames in order. Per tracker and sequence: frames per second of
perception time alone (the ``update`` call, one thread), centre RMSE against the true boxes and,
as the paper reports it, against YOLO's own detections; frames lost (target in view, no valid
box), false boxes (a box with no target), and the YOLO-call rate. The table gives min / max / mean
over sequences. Writes per_sequence.csv, table.md, summary.json and two plots (centre error over
time on one sequence; FPS per tracker).
"""

from __future__ import annotations

import csv
import dataclasses
import io
import itertools
import json
import math
import os
import time
from collections import defaultdict
from pathlib import Path
from typing import TYPE_CHECKING, Any

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np
from tqdm import tqdm

from controllers.atomic_files import write_text_atomic
from controllers.typed_config import merge, parse_overrides
from perception.box import BoundingBox, Detection
from perception.camera_model import CameraIntrinsics
from perception.camera_motion import CameraMotion
from perception.kcf import KcfConfig
from perception.pipeline import PipelineConfig, YoloKcfTracker
from perception.registry import tracker_class
from perception.tracking import Tracker
from studies.harness.cli import OneLineParser, fail, run_cli
from studies.training.detector_data import load_rgb, read_labels

if TYPE_CHECKING:  # torch: loaded by main() once the arguments are read
    from perception.yolo import YoloDetector

TRACKERS = ("yolo", "kcf", "yolo_kcf_paper", "yolo_kcf", "yolo_kcf_ego")
# the ego-motion row's settings, chosen on the development sequences (docs/concepts/perception.md)
EGO = PipelineConfig()  # the default: camera motion, a 96 px verification every 7th KCF frame, lost search every 2nd
PLOT_SEQUENCE = "random_complex_0"


Sequence = list[tuple[Path, BoundingBox | None, tuple[np.ndarray, np.ndarray] | None]]


def load_sequences(folder: Path) -> dict[str, Sequence]:
    """Per sequence, its frames in order: image, true box, camera pose (centre, world<-optical)."""
    seqs: dict[str, list] = defaultdict(list)
    for label in read_labels(folder):
        seqs[label.sequence].append((label.frame, label.image, label.box, label.camera))
    return {name: [item[1:] for item in sorted(items, key=lambda x: x[0])] for name, items in seqs.items()}


def camera_motions(items: Sequence, intrinsics: CameraIntrinsics) -> list[CameraMotion | None]:
    """The camera's motion into each frame from the one before (None for the first)."""
    poses = [pose for _, _, pose in items]
    if any(p is None for p in poses):
        raise ValueError("the evaluation set has no camera poses (its labels record none): remove it and "
                         "rerun to render it again, or leave yolo_kcf_ego out of --trackers")
    out: list[CameraMotion | None] = [None]
    for a, b in itertools.pairwise(poses):
        assert a is not None and b is not None
        out.append(CameraMotion.between(a[1], b[1], intrinsics, a[0], b[0]))
    return out


def make_tracker(name: str, detector: YoloDetector, ego: PipelineConfig | None = None,
                 ego_kcf: KcfConfig | None = None) -> Tracker:
    """``yolo_kcf_paper`` is the published flowchart (``PipelineConfig.paper()``), ``yolo_kcf`` adds
    the appearance check and region re-detection, without camera motion (``PipelineConfig.previous()``),
    and ``yolo_kcf_ego`` is the default pipeline, given the camera's motion between frames (``ego``,
    ``ego_kcf``: its pipeline and KCF settings)."""
    if name == "yolo_kcf_paper":
        return YoloKcfTracker(detector, PipelineConfig.paper())
    if name == "yolo_kcf":
        return YoloKcfTracker(detector, PipelineConfig.previous())
    if name == "yolo_kcf_ego":
        return YoloKcfTracker(detector, ego or EGO, ego_kcf)
    return tracker_class(name)(detector)  # type: ignore[call-arg]  # trackers take their detector


def _centre_error(a: BoundingBox | None, b: BoundingBox | None) -> float:
    if a is None or b is None:
        return math.nan
    return math.dist(a.center, b.center)


def _rmse(errors: list[float]) -> float:
    e = np.asarray([x for x in errors if not math.isnan(x)])
    return float(np.sqrt(np.mean(e**2))) if len(e) else math.nan


def run_sequence(tracker: Tracker, frames: list[np.ndarray], motions: list[CameraMotion | None] | None = None
                 ) -> tuple[list[Detection | None], float]:
    """Each frame in order, timed (perception alone); ``motions`` go to a tracker that takes them."""
    tracker.reset()
    out, total = [], 0.0
    for i, rgb in enumerate(frames):
        t0 = time.perf_counter()
        if motions is None:
            out.append(tracker.update(rgb))
        else:
            out.append(tracker.update(rgb, motions[i]))  # type: ignore[call-arg]  # accepts_motion
        total += time.perf_counter() - t0
    return out, total


DEFAULT_DATA = Path("data/detector/eval")


def _trackers(raw: str) -> list[str]:
    names = [n.strip() for n in raw.split(",") if n.strip()]
    bad = [n for n in names if n not in TRACKERS]
    if bad or not names:
        raise ValueError(f"--trackers {raw!r} is invalid: allowed a comma-separated subset of {', '.join(TRACKERS)}")
    return ["yolo", *(n for n in TRACKERS if n in names and n != "yolo")]


def _overridden(base: Any, settings: list[str], flag: str, section: str) -> Any:
    """``base`` (a config dataclass) with ``flag``'s KEY=VALUE changes, typed and validated as any
    config override."""
    fields = {f.name for f in dataclasses.fields(base)}
    for item in settings:
        key, sep, raw = item.partition("=")
        if key not in fields or not sep or not raw:
            raise ValueError(f"{flag} {item!r} is invalid: allowed KEY=VALUE with KEY one of {', '.join(fields)}")
    return merge(base, parse_overrides(settings), section)


def _intrinsics(folder: Path) -> CameraIntrinsics:
    """The set's camera, from its manifest."""
    cam = json.loads((folder / "manifest.json").read_text())["camera"]
    return CameraIntrinsics.from_fov(cam["width"], cam["height"], cam["hfov_deg"])


def parser() -> OneLineParser:
    p = OneLineParser(prog="perception_study.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--data", type=Path, default=DEFAULT_DATA,
                   help=f"evaluation sequences (default: {DEFAULT_DATA}, rendered there when absent)")
    p.add_argument("--weights", type=Path, default=None, help="detector weights (default: the shipped ones)")
    p.add_argument("--backend", choices=["torch", "onnx"], default="torch")
    p.add_argument("--out", type=Path, default=Path("runs/perception_study"))
    p.add_argument("--trackers", default=",".join(TRACKERS),
                   help=f"comma-separated subset of {','.join(TRACKERS)} (default: all; yolo is always run, "
                        "the reference of the RMSE vs YOLO)")
    p.add_argument("--ego-set", action="append", default=[], metavar="KEY=VALUE",
                   help="a PipelineConfig setting of yolo_kcf_ego over its defaults (ego_motion, verify_every=7, "
                        "verify_side=96, lost_search_every=2), e.g. physics_px=8 (repeat for more)")
    p.add_argument("--kcf-set", action="append", default=[], metavar="KEY=VALUE",
                   help="a KcfConfig setting of yolo_kcf_ego's filter, e.g. scale_step=1.05 (repeat for more)")
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    trackers = _trackers(args.trackers)
    ego = _overridden(EGO, args.ego_set, "--ego-set", "pipeline")
    ego_kcf = _overridden(KcfConfig(), args.kcf_set, "--kcf-set", "kcf")
    from perception.yolo import DEFAULT_WEIGHTS, YoloDetector
    from studies.training.dataset_cache import DEFAULT_SETS, ensure_set

    detector = YoloDetector(args.weights or DEFAULT_WEIGHTS, backend=args.backend, threads=1)  # bad weights fail first
    if args.data in DEFAULT_SETS:
        ensure_set(args.data)
    elif not args.data.is_dir():
        fail("perception_study.py", f"--data {args.data} is not a folder: give one made by make_dataset.py eval")
    seqs = load_sequences(args.data)
    if not seqs:
        fail("perception_study.py", f"{args.data} holds no sequences")
    rows, traces = [], {}
    intrinsics = _intrinsics(args.data)
    for name, items in tqdm(seqs.items(), desc="sequences", unit="seq"):
        frames = [load_rgb(path) for path, _, _ in items]
        truth = [box for _, box, _ in items]
        motions = camera_motions(items, intrinsics) if "yolo_kcf_ego" in trackers else None
        results = {}
        for tracker_name in trackers:
            tracker = make_tracker(tracker_name, detector, ego, ego_kcf)
            dets, seconds = run_sequence(tracker, frames, motions if tracker.accepts_motion and
                                         tracker_name == "yolo_kcf_ego" else None)
            results[tracker_name] = (dets, seconds, dict(tracker.stats))
        yolo_boxes = [d.box if d else None for d in results["yolo"][0]]
        for tracker_name, (dets, seconds, stats) in results.items():
            boxes = [d.box if d else None for d in dets]
            err_truth = [_centre_error(b, t) for b, t in zip(boxes, truth, strict=True)]
            err_yolo = [_centre_error(b, y) for b, y in zip(boxes, yolo_boxes, strict=True)]
            rows.append({
                "sequence": name, "tracker": tracker_name, "frames": len(frames),
                "fps": len(frames) / seconds, "ms_per_frame": 1e3 * seconds / len(frames),
                "rmse_truth_px": _rmse(err_truth), "rmse_vs_yolo_px": _rmse(err_yolo),
                "lost_frames": sum(b is None and t is not None for b, t in zip(boxes, truth, strict=True)),
                "false_boxes": sum(b is not None and t is None for b, t in zip(boxes, truth, strict=True)),
                "yolo_call_rate": stats.get("yolo_calls", 0) / len(frames),
                **{k: stats.get(k, 0) for k in ("rejected_physics", "rejected_apce", "rejected_appearance",
                                                 "yolo_region_calls", "yolo_frame_calls")},
            })
            if name == PLOT_SEQUENCE or (PLOT_SEQUENCE not in seqs and name == next(iter(seqs))):
                traces[tracker_name] = err_truth
    summary = summarize(rows)
    write_outputs(args.out, rows, summary, traces, detector)
    print(table_markdown(summary))
    print(f"\nwrote {args.out}/per_sequence.csv, table.md, summary.json, centre_error.png, fps.png")
    return 0


def _present(rows: list[dict] | dict) -> list[str]:
    names = {r["tracker"] for r in rows} if isinstance(rows, list) else set(rows)
    return [t for t in TRACKERS if t in names]


def summarize(rows: list[dict]) -> dict:
    out: dict[str, Any] = {}
    for tracker in _present(rows):
        mine = [r for r in rows if r["tracker"] == tracker]
        entry: dict[str, Any] = {}
        for key in ("fps", "rmse_truth_px", "rmse_vs_yolo_px", "yolo_call_rate"):
            vals = np.array([r[key] for r in mine], dtype=np.float64)
            vals = vals[~np.isnan(vals)]
            entry[key] = {"min": float(vals.min()), "max": float(vals.max()), "mean": float(vals.mean())} \
                if len(vals) else None
        frames = sum(r["frames"] for r in mine)
        entry["lost_frames_pct"] = 100.0 * sum(r["lost_frames"] for r in mine) / frames
        entry["false_boxes_pct"] = 100.0 * sum(r["false_boxes"] for r in mine) / frames
        entry["mean_ms_per_frame"] = 1e3 * sum(r["frames"] / r["fps"] for r in mine) / frames
        out[tracker] = entry
    yolo_ms = out["yolo"]["mean_ms_per_frame"]
    for tracker in _present(rows):
        if tracker.startswith("yolo_kcf"):
            out[f"speedup_{tracker}_over_yolo"] = yolo_ms / out[tracker]["mean_ms_per_frame"]
    return out


def table_markdown(summary: dict) -> str:
    def mmm(entry, key, fmt):
        s = entry[key]
        return "n/a" if s is None else f"{s['min']:{fmt}} / {s['max']:{fmt}} / {s['mean']:{fmt}}"

    lines = ["| tracker | FPS min / max / mean | RMSE vs truth px min / max / mean | RMSE vs YOLO px min / max / mean "
             "| YOLO calls per frame | frames lost | false boxes |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for t in _present(summary):
        e = summary[t]
        lines.append(f"| {t} | {mmm(e, 'fps', '.0f')} | {mmm(e, 'rmse_truth_px', '.2f')} | "
                     f"{mmm(e, 'rmse_vs_yolo_px', '.2f')} | {e['yolo_call_rate']['mean']:.3f} | "
                     f"{e['lost_frames_pct']:.1f} % | {e['false_boxes_pct']:.1f} % |")
    speedups = ", ".join(f"{k[len('speedup_'):-len('_over_yolo')]} {v:.2f}x" for k, v in summary.items()
                         if k.startswith("speedup_"))
    lines.append(f"\nFrames per second over YOLO alone's (total perception time over all frames): {speedups}.")
    return "\n".join(lines)


def write_outputs(out: Path, rows: list[dict], summary: dict, traces: dict, detector: YoloDetector) -> None:
    from studies.figures import pyplot as plt
    from studies.figures.axes import dress

    out.mkdir(parents=True, exist_ok=True)
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    write_text_atomic(out / "per_sequence.csv", buf.getvalue())
    write_text_atomic(out / "table.md", table_markdown(summary) + "\n")
    write_text_atomic(out / "summary.json", json.dumps({"trackers": summary, "backend": detector.backend,
                                                        "weights_meta": {k: detector.meta.get(k) for k in
                                                                         ("command", "seed", "best_epoch")}},
                                                       indent=2) + "\n")
    fig, ax = plt.subplots(figsize=(7, 3.2))
    for name, err in traces.items():
        ax.plot(np.arange(len(err)) / 10.0, err, label=name, linewidth=1.0)
    ax.set_yscale("symlog", linthresh=10)
    dress(ax, "time (s)", "centre error vs truth (px)", f"centre error on {PLOT_SEQUENCE} (gaps: no valid box)",
          legend_size=8)
    fig.tight_layout()
    fig.savefig(out / "centre_error.png", dpi=150)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(4, 3.2))
    data = [[r["fps"] for r in rows if r["tracker"] == t] for t in _present(rows)]
    ax.boxplot(data, tick_labels=_present(rows), widths=0.5)
    ax.set_ylabel("frames per second (perception only, 1 thread)")
    ax.set_yscale("log")
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "fps.png", dpi=150)
    plt.close(fig)


if __name__ == "__main__":
    run_cli("perception_study.py", main)
