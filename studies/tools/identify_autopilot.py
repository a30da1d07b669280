"""Identify the autopilot's velocity loops from simulated step responses (for controllers/linear).

    chasebench identify-autopilot

Steps of 2 m/s (vx, vy, vz) and 1 rad/s (yaw rate) from hover, 3 s each, recorded at the physics
rate; a second-order lag with dead time is fitted per axis by least squares. Writes the fitted
parameters to controllers/data/autopilot_model.yaml (what the loop models load) and a figure of
each fit, and prints the RMS error of each fit and on a half-size step (not used in the fit).
"""

from __future__ import annotations

from pathlib import Path

from controllers.linear.autopilot import AXES, MODEL_FILE, AutopilotModel, fit_step, response_error
from studies.harness.cli import OneLineParser, output_folder, run_cli

STEPS = {"vx": 2.0, "vy": 2.0, "vz": 2.0, "yaw_rate": 1.0}


def identify(seconds: float = 3.0) -> tuple[AutopilotModel, dict[str, dict[str, float]], dict]:
    from sim.step_response import step_response

    models, errors, traces = {}, {}, {}
    for axis in AXES:
        rec = step_response(axis, STEPS[axis], seconds)
        model, rms = fit_step(rec.t, rec.y, rec.step)
        half = step_response(axis, STEPS[axis] / 2, seconds)
        models[axis] = model
        errors[axis] = {"fit_rms": rms, "half_step_rms": response_error(model, half.t, half.y, half.step)}
        traces[axis] = (rec, model)
    return AutopilotModel(**models), errors, traces


def parser() -> OneLineParser:
    p = OneLineParser(prog="identify_autopilot.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--model-out", type=Path, default=MODEL_FILE, help=f"fitted model YAML (default: {MODEL_FILE})")
    p.add_argument("--out", type=Path, default=Path("runs") / "identify", help="figure folder (default: runs/identify)")
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    from studies.figures import pyplot as plt

    out = output_folder(args.out)
    model, errors, traces = identify()
    model.save(args.model_out)
    out.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(1, 4, figsize=(14, 3.2))
    for ax, axis in zip(axes, AXES, strict=True):
        rec, m = traces[axis]
        ax.plot(rec.t, rec.y, color="k", label="simulated")
        ax.plot(rec.t, m.step(rec.t, rec.step), "--", color="tab:orange", label="fitted model")
        ax.set_title(f"{axis}: K={m.gain:.3f} wn={m.wn:.2f} zeta={m.zeta:.2f} L={m.delay * 1e3:.0f} ms", fontsize=8)
        ax.set_xlabel("time (s)")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "autopilot_fit.png", dpi=110)
    plt.close(fig)
    print("| axis | gain | wn (rad/s) | zeta | delay (ms) | fit RMS (% of step) | half-step RMS |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for axis in AXES:
        m, e = model.axis(axis), errors[axis]
        print(f"| {axis} | {m.gain:.3f} | {m.wn:.2f} | {m.zeta:.2f} | {m.delay * 1e3:.0f} | "
              f"{100 * e['fit_rms']:.2f} | {100 * e['half_step_rms']:.2f} |")
    print(f"\nwrote {args.model_out} and {out / 'autopilot_fit.png'}")
    return 0


if __name__ == "__main__":
    run_cli("identify_autopilot.py", main)
