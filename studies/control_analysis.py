"""Why a controller wins or loses: linear loop models, margins, and predicted vs simulated limits.

    python studies/control_analysis.py                 # ~3 min on 2 cores: the (A, f) grid is simulated
    python studies/control_analysis.py --no-sim        # the linear analysis alone, seconds

Loads the identified autopilot (controllers/data/autopilot_model.yaml, from
chasebench identify-autopilot), builds the PID and EKF-IBVS loops (controllers/linear), and writes
into --out: Bode, Nyquist and step-response plots, a PD design from specifications, the predicted
(A, f) boundary over simulated episode lengths (XY-plane sines, projected perception), the
one-step-latency check (the EKF-IBVS loop with its estimator's latency handling and fusing late
bearings as current, against episodes flown at ``--hardware rpi5``), report.md and summary.json.
"""

from __future__ import annotations

import itertools
import json
import math
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from controllers.atomic_files import write_text_atomic
from controllers.base import Limits
from controllers.ekf_ibvs import EkfIbvsConfig
from controllers.linear.autopilot import MODEL_FILE, AutopilotModel
from controllers.linear.design import axis_plant, pd_for_specs
from controllers.linear.loops import LoopSetup, TrackingLoop, ekf_loop, fov_half_angles, pid_loop
from controllers.linear.prediction import Boundary, boundary
from controllers.pid import PidConfig
from perception.camera_model import CameraIntrinsics
from sim.maneuvers import SineManeuver
from studies.figures import control_plots
from studies.harness.cli import OneLineParser, output_folder, run_cli

if TYPE_CHECKING:  # the simulator: loaded by the functions that fly episodes, once the arguments are read
    from sim.config import EnvConfig
    from studies.harness.rollout import EpisodeTask

AMPLITUDES = np.arange(1.0, 13.0, 1.0)
FREQUENCIES = np.array([0.05, 0.1, 0.15, 0.2, 0.25, 0.3])
LATENCY_SEEDS = range(600, 606)  # the latency check's low_amp episodes
# (label, controller, controller config): the EKF-IBVS with each latency handling of its estimator
LATENCY_VARIANTS: tuple[tuple[str, str, dict[str, Any]], ...] = (("pid", "pid", {}), ("ekf_ibvs", "ekf_ibvs", {}),
                    ("ekf_ibvs (as_current)", "ekf_ibvs", {"estimator": {"latency": "as_current"}}))


def build_loops(model: AutopilotModel, fx: float, setup: LoopSetup) -> list[TrackingLoop]:
    return [pid_loop(PidConfig(), model, "horizontal", setup), ekf_loop(EkfIbvsConfig(), model, "horizontal", fx,
                                                                         setup),
            pid_loop(PidConfig(), model, "vertical", setup), ekf_loop(EkfIbvsConfig(), model, "vertical", fx, setup)]


def simulate_grid(max_steps: int, workers: int, seed: int) -> dict[str, dict[str, np.ndarray]]:
    """Length and peak horizontal bearing (95th percentile of |beta| while in view) per cell."""
    from studies.harness.executors import local
    from studies.harness.rollout import EpisodeTask

    env_config = env_of(max_steps=max_steps, perception="projected")
    cam = camera_intrinsics(env_config)
    todo = []
    for i, a in enumerate(AMPLITUDES):
        for j, f in enumerate(FREQUENCIES):
            for name in ("pid", "ekf_ibvs"):
                todo.append(EpisodeTask(name, {}, env_config, i * len(FREQUENCIES) + j, seed + i * 100 + j,
                                        save_trajectory=True, maneuver=SineManeuver(float(a), float(f), "xy")))
    out = {n: {"length": np.zeros((len(AMPLITUDES), len(FREQUENCIES))),
               "peak_bearing": np.full((len(AMPLITUDES), len(FREQUENCIES)), math.nan)} for n in ("pid", "ekf_ibvs")}
    for res in local(todo, workers or os.cpu_count() or 1):
        i, j = divmod(res.episode, len(FREQUENCIES))
        out[res.controller]["length"][i, j] = res.metrics["length"]
        assert res.trajectory is not None  # the tasks ask for it
        boxes = res.trajectory["true_box"][res.trajectory["in_view"].astype(bool)]
        u = (boxes[:, 0] + boxes[:, 2]) / 2  # the visible box: near the edge its centre lags the target's
        beta = np.abs(np.arctan((u[np.isfinite(u)] - cam.cx) / cam.fx))
        if len(beta):
            out[res.controller]["peak_bearing"][i, j] = float(np.percentile(beta, 95))
    return out


def latency_margins(model: AutopilotModel, fx: float, setup: LoopSetup) -> dict[str, float]:
    """Horizontal phase margin with one step of delay, per latency variant."""
    late = LoopSetup(setup.distance, setup.dt, 1, setup.limits)
    return {"pid": pid_loop(PidConfig(), model, "horizontal", late).margins()["phase_margin_deg"],
            "ekf_ibvs": ekf_loop(EkfIbvsConfig(), model, "horizontal", fx, late).margins()["phase_margin_deg"],
            "ekf_ibvs (as_current)": ekf_loop(EkfIbvsConfig(), model, "horizontal", fx, late,
                                              "as_current").margins()["phase_margin_deg"]}


def simulate_latency(workers: int) -> dict[str, dict[str, int]]:
    """Episodes kept to the end of 1000 steps on low_amp (projected perception), without latency and
    at ``rpi5`` (every result one step old), per latency variant."""
    from studies.harness.executors import local
    from studies.harness.rollout import EpisodeTask

    todo: list[EpisodeTask] = []
    index: dict[int, tuple[str, str]] = {}
    for hardware in ("none", "rpi5"):
        env_config = env_of(distribution="low_amp", perception="projected", hardware=hardware)
        for label, name, config in LATENCY_VARIANTS:
            for seed in LATENCY_SEEDS:
                index[len(todo)] = (label, hardware)
                todo.append(EpisodeTask(name, config, env_config, len(todo), seed))
    kept = {label: {"none": 0, "rpi5": 0} for label, _, _ in LATENCY_VARIANTS}
    for res in local(todo, workers or os.cpu_count() or 1):
        label, hardware = index[res.episode]
        kept[label][hardware] += res.metrics["length"] >= 1000
    return kept


def agreement(sim: dict[str, np.ndarray], b: Boundary, max_steps: int) -> dict[str, Any]:
    """Predicted class of each cell against whether the simulated episode ran its full length."""
    counts = {k: {"tracked": 0, "lost": 0} for k in ("in_view", "saturated_in_view", "fov_loss")}
    ratios = []
    for i, a in enumerate(AMPLITUDES):
        for j in range(len(FREQUENCIES)):
            tracked = sim["length"][i, j] >= max_steps
            if not b.predicted_in_view(a, j):
                cls = "fov_loss"
            elif not b.linear_valid(a, j):
                cls = "saturated_in_view"
            else:
                cls = "in_view"
                if tracked and np.isfinite(sim["peak_bearing"][i, j]):
                    ratios.append(sim["peak_bearing"][i, j] / (a * b.bearing_gain[j]))
            counts[cls]["tracked" if tracked else "lost"] += 1
    return {"counts": counts, "peak_ratio_median": float(np.median(ratios)) if ratios else math.nan,
            "peak_ratio_n": len(ratios)}


def _fmt(x: float, digits: int = 1) -> str:
    return "inf" if not math.isfinite(x) else f"{x:.{digits}f}"


def env_of(**spec: Any) -> EnvConfig:
    """The environment a study of the PID with these settings flies."""
    from studies.harness.spec import StudySpec

    return StudySpec(controllers=("pid",), **spec).env_config()


def camera_intrinsics(env_config: EnvConfig) -> CameraIntrinsics:
    """The FPV camera's intrinsics in ``env_config``."""
    from sim.camera import FpvCamera

    return FpvCamera(env_config.camera).intrinsics


def parser() -> OneLineParser:
    p = OneLineParser(prog="control_analysis.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--out", type=Path, default=Path("runs") / "control_analysis", help="output folder")
    p.add_argument("--model", type=Path, default=MODEL_FILE, help="identified autopilot YAML")
    p.add_argument("--max-steps", type=int, default=600, help="step limit of each grid episode (default: 600)")
    p.add_argument("--workers", type=int, default=0, help="worker processes (default: one per core)")
    p.add_argument("--seed", type=int, default=0, help="grid cell (i, j) uses seed SEED + 100 i + j (default: 0)")
    p.add_argument("--no-sim", action="store_true", help="skip the simulated grid")
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    if args.max_steps < 1:
        raise ValueError(f"--max-steps {args.max_steps} is invalid: allowed >= 1")
    out = output_folder(args.out)
    model = AutopilotModel.load(args.model)
    env_config = env_of()
    cam = camera_intrinsics(env_config)
    half_h, half_v = fov_half_angles(cam.width, cam.height, cam.fx, cam.fy)
    setup = LoopSetup(env_config.scenario.desired_distance, env_config.scenario.dt, 0, Limits())
    loops = build_loops(model, cam.fx, setup)
    delayed = build_loops(model, cam.fx, LoopSetup(setup.distance, setup.dt, 1, setup.limits))
    out.mkdir(parents=True, exist_ok=True)
    figures = {"bode": control_plots.bode(loops + delayed[:2], out / "bode.png"),
               "nyquist": control_plots.nyquist(loops + delayed[:2], out / "nyquist.png"),
               "step": control_plots.steps(loops, out / "step.png")}
    margins = [{"controller": lp.controller, "axis": lp.axis, "delay_steps": lp.setup.delay_steps, **lp.margins()}
               for lp in loops + delayed]
    # design from specifications: the vertical PD at the tuned loop's crossover with 50 deg of margin
    pid = PidConfig()
    spec_hz, spec_pm = 0.35, 50.0
    gains = pd_for_specs(axis_plant(model, "vz", setup.dt), spec_hz, spec_pm, setup.dt, pid.derivative_tau, pid.ki_z)
    designed = pid_loop(PidConfig(k_z=gains.kp, kd_z=gains.kd), model, "vertical", setup).margins()
    bounds = {lp.controller: boundary(lp, FREQUENCIES, half_h) for lp in loops if lp.axis == "horizontal"}
    design_point = {lp.controller: lp.predicted_peaks(5.0, 0.1) for lp in loops if lp.axis == "horizontal"}
    summary: dict[str, Any] = {"margins": margins, "design": {"spec_crossover_hz": spec_hz, "spec_pm_deg": spec_pm,
                                                              "kp": gains.kp, "kd": gains.kd, "achieved": designed},
                               "half_fov_deg": [math.degrees(half_h), math.degrees(half_v)],
                               "design_point_peaks": design_point,
                               "boundary": {n: {"frequency_hz": b.frequency_hz.tolist(),
                                                "fov_amplitude": b.fov_amplitude.tolist(),
                                                "saturation_amplitude": b.saturation_amplitude.tolist(),
                                                "saturating": b.saturating_command} for n, b in bounds.items()}}
    if not args.no_sim:
        sim = simulate_grid(args.max_steps, args.workers or 0, args.seed)
        figures["limits"] = control_plots.limits_map(AMPLITUDES, FREQUENCIES, {n: s["length"] for n, s in sim.items()},
                                                     bounds, args.max_steps, out / "limits.png")
        summary["grid"] = {n: {k: v.tolist() for k, v in s.items()} for n, s in sim.items()}
        summary["agreement"] = {n: agreement(sim[n], bounds[n], args.max_steps) for n in sim}
        summary["latency"] = {"phase_margin_deg": latency_margins(model, cam.fx, setup),
                              "kept": simulate_latency(args.workers or 0), "episodes": len(LATENCY_SEEDS)}
    write_text_atomic(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    report = render_report(summary, figures, half_h)
    write_text_atomic(out / "report.md", report)
    print(report)
    print(f"wrote {out / 'report.md'}")
    return 0


def render_report(s: dict[str, Any], figures: dict[str, Path], half_h: float) -> str:
    lines = ["# Control analysis: linear loops against the simulation", "",
             "Loops broken at the sensor; d* = 8 m, dt = 0.1 s; autopilot identified from step responses. "
             "Delay 0 is chasebench's env (sense after physics, act at once); delay 1 is a camera pipeline "
             "that delivers frame k at k+1.", "",
             "| controller | axis | delay | gain margin (dB) | phase margin (deg) | crossover (Hz) | stable |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for m in s["margins"]:
        lines.append(f"| {m['controller']} | {m['axis']} | {m['delay_steps']} | {_fmt(m['gain_margin_db'])} | "
                     f"{_fmt(m['phase_margin_deg'])} | {_fmt(m['crossover_hz'], 2)} | {m['stable']} |")
    d = s["design"]
    a = d["achieved"]
    lines += ["", f"**PD from specifications** (vertical axis, crossover {d['spec_crossover_hz']} Hz, phase margin "
              f"{d['spec_pm_deg']:.0f} deg, integral gain kept): k_z = {d['kp']:.3f}, kd_z = {d['kd']:.4f} "
              f"(tuned: {PidConfig().k_z}, {PidConfig().kd_z}); the designed loop has crossover "
              f"{a['crossover_hz']:.3f} Hz and phase margin {a['phase_margin_deg']:.1f} deg.", ""]
    lines.append("**At the design point** (A = 5 m/s, f = 0.1 Hz, XY plane), predicted peaks: " + "; ".join(
        f"{n}: bearing {math.degrees(v['beta']):.1f} deg, lateral command {v['v_cmd']:.2f} m/s, yaw rate "
        f"{math.degrees(v['r_cmd']):.1f} deg/s" for n, v in s["design_point_peaks"].items())
        + f" (half FOV {math.degrees(half_h):.0f} deg, limits 3 m/s and 60 deg/s).")
    lines += ["", "**Predicted boundary** (A in m/s at which the target leaves the view / a command saturates):", "",
              "| f (Hz) | " + " | ".join(f"{n} FOV | {n} saturation" for n in s["boundary"]) + " |",
              "| --- |" + " --- | --- |" * len(s["boundary"])]
    freqs = next(iter(s["boundary"].values()))["frequency_hz"]
    for j, f in enumerate(freqs):
        cells = []
        for b in s["boundary"].values():
            cells += [_fmt(b["fov_amplitude"][j]), f"{_fmt(b['saturation_amplitude'][j])} ({b['saturating'][j]})"]
        lines.append(f"| {f:.2f} | " + " | ".join(cells) + " |")
    if "agreement" in s:
        lines += ["", "**Prediction against simulation** (72 cells per controller, A = 1..12 m/s x f = 0.05..0.3 Hz, "
                  "XY plane, projected perception, 600 steps): counts of simulated episodes that ran the full "
                  "length (tracked) or ended (lost), by predicted class:", "",
                  "| controller | predicted in view, unsaturated | predicted in view but saturated | "
                  "predicted FOV loss | measured/predicted peak bearing |", "| --- | --- | --- | --- | --- |"]
        for n, ag in s["agreement"].items():
            c = ag["counts"]
            lines.append(f"| {n} | " + " | ".join(f"{c[k]['tracked']} tracked / {c[k]['lost']} lost"
                                                  for k in ("in_view", "saturated_in_view", "fov_loss"))
                         + f" | {_fmt(ag['peak_ratio_median'], 2)} (median of {ag['peak_ratio_n']}) |")
    if "latency" in s:
        lat = s["latency"]
        lines += ["", "**One step of latency** (horizontal loop, bearing one step old; simulated: low_amp, "
                  f"projected perception, seeds 600-{599 + lat['episodes']}, 1000 steps, episodes kept to the end "
                  "without latency and at `--hardware rpi5`). `as_current` is the EKF fusing a late bearing as if it "
                  "were current, converted with the current yaw (the estimator before it kept a history):", "",
                  "| loop | predicted phase margin, 1-step delay (deg) | kept, no latency | kept, rpi5 |",
                  "| --- | --- | --- | --- |"]
        for label, pm in lat["phase_margin_deg"].items():
            k = lat["kept"][label]
            lines.append(f"| {label} | {pm:.1f} | {k['none']}/{lat['episodes']} | {k['rpi5']}/{lat['episodes']} |")
        margins = lat["phase_margin_deg"]
        kept = {n: v["rpi5"] for n, v in lat["kept"].items()}
        order = sorted(margins, key=lambda n: margins[n])
        agrees = all(kept[a] <= kept[b] for a, b in itertools.pairwise(order))
        lines += ["", "Ordered by predicted margin, the loops keep " + ("non-decreasing" if agrees else "not monotone")
                  + " numbers of episodes at rpi5 (" + ", ".join(f"{n} {margins[n]:.1f} deg: {kept[n]}" for n in order)
                  + "): the margins " + ("predict" if agrees else "do not predict") + " the simulation's ordering."]
    lines += ["", *(f"![{k}]({p.name})" for k, p in figures.items()), ""]
    return "\n".join(lines)


if __name__ == "__main__":
    run_cli("control_analysis.py", main)
