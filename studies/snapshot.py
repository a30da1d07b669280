"""Render one FPV frame of an episode with the true and the perceived box drawn on it.

    python studies/snapshot.py --seed 0 --step 40 --out docs/assets/fpv.png

The chaser flies the PID baseline up to ``--step`` on the ``--dist`` distribution, then the frame
is written as PNG (true box green, perceived box orange), 2x upscaled for the page.
"""

from __future__ import annotations

from pathlib import Path

import cv2

from controllers.base import ControllerContext
from controllers.registry import make
from sim.config import EnvConfig, ScenarioConfig
from sim.env import ActiveTrackingEnv
from sim.maneuvers import DISTRIBUTIONS
from studies.harness.cli import OneLineParser, fail, run_cli


def main() -> int:
    p = OneLineParser(prog="snapshot.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--dist", default="nominal", choices=list(DISTRIBUTIONS))
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--step", type=int, default=40, help="control steps to fly before the frame (default: 40)")
    p.add_argument("--out", type=Path, default=Path("docs/assets/fpv.png"))
    args = p.parse_args()
    if args.step < 0 or args.seed < 0:
        fail("snapshot.py", f"--step={args.step}, --seed={args.seed}: both must be >= 0")
    if args.out.suffix.lower() != ".png":
        fail("snapshot.py", f"--out {args.out} is invalid: give a .png path")
    env = ActiveTrackingEnv(EnvConfig(scenario=ScenarioConfig(distribution=args.dist)))
    _, info = env.reset(seed=args.seed)
    sc = env.config.scenario
    ctl = make("pid")
    ctl.reset(ControllerContext(sc.dt, env.intrinsics, sc.desired_distance, env.limits, args.seed))
    for _ in range(args.step):
        _, _, term, trunc, info = env.step(env.command_to_action(ctl.act(info["measurement"])))
        if term or trunc:
            break
    img = cv2.cvtColor(env.frame().rgb, cv2.COLOR_RGB2BGR)
    img = cv2.resize(img, None, fx=2, fy=2, interpolation=cv2.INTER_NEAREST)
    for box, color in ((info["truth"].box, (60, 200, 60)), (info["measurement"].box, (0, 140, 255))):
        if box is not None:
            x0, y0, x1, y1 = (round(float(2 * v)) for v in box.as_tuple())
            cv2.rectangle(img, (x0 - 2, y0 - 2), (x1 + 2, y1 + 2), color, 1)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(args.out), img):
        fail("snapshot.py", f"could not write {args.out}")
    print(f"wrote {args.out} (t = {env.t:.1f} s, distance {info['truth']['distance']:.1f} m)")
    env.close()
    return 0


if __name__ == "__main__":
    run_cli("snapshot.py", main)
