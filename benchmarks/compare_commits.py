"""This tree against a git commit, timed interleaved in one run: steps/s, the MPC's in-study act(), a job's wall time.

    python benchmarks/compare_commits.py BASE [--worktree DIR] [--rounds 3]
        [--measure projected,full,mpc,job] [--projected-steps 2000] [--full-steps 600]
        [--mpc-episodes 3] [--mpc-max-steps 400] [--episodes 4] [--job-max-steps 1000] [--workers 0]

``BASE`` (required: a commit, tag or branch; name the one a change is measured against) is
checked out as a git worktree (``--worktree DIR``: reused when it already is a
clean worktree of that commit, created when absent; without it, a temporary one, removed at the
end). Both trees run with this Python (the same virtual environment), each measurement in a fresh
subprocess whose ``PYTHONPATH`` and working folder are that tree, so each imports its own code. The
trees take turns in every round (the order alternating between rounds), so both see the same drift
of a shared machine's speed. Measurements:

- ``projected``: env steps/s, projected perception, the PID flying (reset time excluded);
- ``full``: env steps/s, the full pipeline (rendered frames, YOLO-KCF), the PID flying;
- ``mpc``: the MPC's median act() (the median of its episodes' ``act_median_ms``) in a projected
  nominal case study with one worker;
- ``job``: the wall time of ``case_study.py --dist high_amp`` (the full pipeline, every built-in
  controller) at ``--episodes`` per controller, without figures.

Prints a markdown table of each tree's median over the rounds and the speed-up: new/old for
steps/s, old/new for times, so above 1 is faster either way.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from studies.harness.cli import OneLineParser, fail

HERE = Path(__file__).resolve().parents[1]
PROG = "compare_commits.py"

# Env steps/s with the PID flying; the same code runs in both trees, so it uses only the API they share.
STEPS_PROBE = """
import json, sys, time
from controllers.base import ControllerContext
from controllers.registry import make
from sim import ActiveTrackingEnv, EnvConfig
perception, steps, warmup, seed = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
env = ActiveTrackingEnv(EnvConfig(perception=perception))
sc = env.config.scenario
ctl = make("pid")
episode = [seed]
def reset():
    _, info = env.reset(seed=episode[0])
    ctl.reset(ControllerContext(sc.dt, env.intrinsics, sc.desired_distance, env.limits, episode[0]))
    episode[0] += 1000
    return info
info = reset()
elapsed = 0.0
for i in range(warmup + steps):
    action = env.command_to_action(ctl.act(info["measurement"]))
    t0 = time.perf_counter()
    _, _, term, trunc, info = env.step(action)
    if i >= warmup:
        elapsed += time.perf_counter() - t0
    if term or trunc:
        info = reset()
env.close()
import perception as p
print(json.dumps({"value": steps / elapsed, "module": p.__file__}))
"""


@dataclass(frozen=True)
class Measure:
    """One measurement: its unit, whether larger is better (a rate) and what it prints."""

    name: str
    unit: str
    rate: bool
    label: str


MEASURES: dict[str, Measure] = {m.name: m for m in (
    Measure("projected", "steps/s", True, "projected env steps/s (PID)"),
    Measure("full", "steps/s", True, "full-pipeline env steps/s (PID, yolo_kcf)"),
    Measure("mpc", "ms", False, "MPC median act() in a projected nominal study (1 worker)"),
    Measure("job", "s", False, "case_study --dist high_amp wall time"),
)}


def parser() -> OneLineParser:
    p = OneLineParser(prog=PROG, description=__doc__.split("\n\n")[0])
    p.add_argument("base", help="the commit (or tag, branch) to time this tree against")
    p.add_argument("--worktree", type=Path, default=None,
                   help="where the base commit's worktree is or goes (default: a temporary one, removed after)")
    p.add_argument("--tree", type=Path, default=HERE, help="the tree to time against the base (default: this one)")
    p.add_argument("--rounds", type=int, default=3, help="rounds; each times every measurement in both trees (3)")
    p.add_argument("--measure", default=",".join(MEASURES),
                   help=f"comma-separated measurements, of {','.join(MEASURES)} (default: all)")
    p.add_argument("--projected-steps", type=int, default=2000, help="timed steps, projected (default: 2000)")
    p.add_argument("--full-steps", type=int, default=600, help="timed steps, full pipeline (default: 600)")
    p.add_argument("--warmup", type=int, default=20, help="untimed steps before the timed ones (default: 20)")
    p.add_argument("--mpc-episodes", type=int, default=3, help="episodes of the MPC study (default: 3)")
    p.add_argument("--mpc-max-steps", type=int, default=400, help="step limit of its episodes (default: 400)")
    p.add_argument("--episodes", type=int, default=4, help="episodes per controller of the job (default: 4)")
    p.add_argument("--job-max-steps", type=int, default=1000, help="step limit of the job's episodes (default: 1000)")
    p.add_argument("--workers", type=int, default=0, help="workers of the job (default: 0 = one per core)")
    p.add_argument("--seed", type=int, default=0, help="first seed of every measurement (default: 0)")
    return p


def parse_args(argv: Sequence[str] | None = None) -> argparse.Namespace:
    """The arguments, checked: bad ones end the program with one line and status 2."""
    p = parser()
    args = p.parse_args(argv)
    names = [m.strip() for m in args.measure.split(",") if m.strip()]
    unknown = [m for m in names if m not in MEASURES]
    if not names or unknown:
        p.error(f"--measure: unknown {','.join(unknown) or '(none given)'}; choose from {','.join(MEASURES)}")
    args.measure = list(dict.fromkeys(names))
    for name in ("rounds", "projected_steps", "full_steps", "mpc_episodes", "mpc_max_steps", "episodes",
                 "job_max_steps"):
        if getattr(args, name) < 1:
            p.error(f"--{name.replace('_', '-')} must be at least 1, got {getattr(args, name)}")
    for name in ("warmup", "workers", "seed"):
        if getattr(args, name) < 0:
            p.error(f"--{name} must be 0 or more, got {getattr(args, name)}")
    return args


def speedup(measure: Measure, base: float, new: float) -> float:
    """Above 1 when the new tree is faster: new/old for a rate, old/new for a time."""
    if base <= 0 or new <= 0:
        raise ValueError(f"{measure.name}: measurements must be positive, got base {base}, new {new}")
    return new / base if measure.rate else base / new


def table(results: dict[str, dict[str, list[float]]], base_label: str, new_label: str) -> str:
    """Markdown table: per measurement, each tree's median over rounds, the speed-up of the medians and
    the range of the per-round speed-ups (round k's new against round k's base)."""
    lines = [f"| measurement | unit | {base_label} | {new_label} | speed-up | per-round speed-ups | rounds |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for name, runs in results.items():
        m = MEASURES[name]
        base, new = runs["base"], runs["new"]
        if len(base) != len(new) or not base:
            raise ValueError(f"{name}: {len(base)} base and {len(new)} new rounds; they must pair up")
        b, n = statistics.median(base), statistics.median(new)
        rounds = [speedup(m, x, y) for x, y in zip(base, new, strict=True)]
        digits = 2 if m.unit == "ms" else (1 if m.unit == "s" else 0)
        lines.append(f"| {m.label} | {m.unit} | {b:.{digits}f} | {n:.{digits}f} | {speedup(m, b, n):.2f}x "
                     f"| {min(rounds):.2f}-{max(rounds):.2f} | {len(rounds)} |")
    return "\n".join(lines)


def git(*argv: str, cwd: Path = HERE) -> str:
    return subprocess.run(["git", *argv], cwd=cwd, check=True, capture_output=True, text=True).stdout.strip()


def resolve_commit(ref: str) -> str:
    try:
        return git("rev-parse", "--verify", f"{ref}^{{commit}}")
    except subprocess.CalledProcessError:
        fail(PROG, f"base {ref} is not a commit of {HERE}")


def worktree_of(commit: str, path: Path) -> bool:
    """True when ``path`` is a clean worktree of this repository at ``commit``; False when it does not
    exist; exits with one line and status 2 when it is something else (we neither reuse nor overwrite it)."""
    if not path.exists():
        return False
    listed = {Path(line.split(" ", 1)[1]).resolve() for line in git("worktree", "list", "--porcelain").splitlines()
              if line.startswith("worktree ")}
    if path.resolve() not in listed:
        fail(PROG, f"--worktree {path} exists and is not a worktree of {HERE}")
    head = git("rev-parse", "HEAD", cwd=path)
    if head != commit:
        fail(PROG, f"--worktree {path} is at {head[:9]}, not {commit[:9]}")
    if git("status", "--porcelain", "--untracked-files=no", cwd=path):
        fail(PROG, f"--worktree {path} has uncommitted changes")
    return True


def run_probe(tree: Path, argv: list[str], timeout: float) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(tree)}
    done = subprocess.run([sys.executable, *argv], cwd=tree, env=env, capture_output=True, text=True,
                          timeout=timeout)
    if done.returncode != 0:
        tail = "\n".join((done.stderr or done.stdout).strip().splitlines()[-15:])
        raise RuntimeError(f"{' '.join(argv[:3])} failed in {tree} (status {done.returncode}):\n{tail}")
    return done


def steps_per_s(tree: Path, perception: str, steps: int, warmup: int, seed: int) -> float:
    out = run_probe(tree, ["-c", STEPS_PROBE, perception, str(steps), str(warmup), str(seed)], timeout=3600)
    found = json.loads(out.stdout.strip().splitlines()[-1])
    if not Path(found["module"]).resolve().is_relative_to(tree.resolve()):
        raise RuntimeError(f"the probe for {tree} imported {found['module']}: PYTHONPATH did not win")
    return float(found["value"])


def study(tree: Path, extra: list[str]) -> tuple[float, Path, tempfile.TemporaryDirectory[str]]:
    """Run case_study.py of ``tree`` with ``extra`` into a fresh folder; its wall seconds and folder."""
    scratch = tempfile.TemporaryDirectory(prefix="compare_commits_")
    out = Path(scratch.name) / "study"
    t0 = time.perf_counter()
    run_probe(tree, [str(tree / "studies" / "case_study.py"), *extra, "--no-plots", "--quiet", "--out", str(out)],
              timeout=7200)
    return time.perf_counter() - t0, out, scratch


def mpc_act_ms(tree: Path, episodes: int, max_steps: int, seed: int) -> float:
    _, out, scratch = study(tree, ["--dist", "nominal", "--perception", "projected", "--controllers", "mpc",
                                   "--episodes", str(episodes), "--max-steps", str(max_steps), "--workers", "1",
                                   "--seed", str(seed)])
    with scratch, (out / "episodes.csv").open() as f:
        acts = [float(row["act_median_ms"]) for row in csv.DictReader(f) if row.get("act_median_ms")]
    if not acts:
        raise RuntimeError(f"the MPC study of {tree} recorded no act_median_ms")
    return statistics.median(acts)


def job_seconds(tree: Path, episodes: int, max_steps: int, workers: int, seed: int) -> float:
    wall, _, scratch = study(tree, ["--dist", "high_amp", "--episodes", str(episodes), "--max-steps", str(max_steps),
                                    "--workers", str(workers), "--seed", str(seed)])
    scratch.cleanup()
    return wall


def probes(args: argparse.Namespace) -> dict[str, Callable[[Path], float]]:
    return {
        "projected": lambda t: steps_per_s(t, "projected", args.projected_steps, args.warmup, args.seed),
        "full": lambda t: steps_per_s(t, "yolo_kcf", args.full_steps, args.warmup, args.seed),
        "mpc": lambda t: mpc_act_ms(t, args.mpc_episodes, args.mpc_max_steps, args.seed),
        "job": lambda t: job_seconds(t, args.episodes, args.job_max_steps, args.workers, args.seed),
    }


def compare(args: argparse.Namespace, base_tree: Path) -> dict[str, dict[str, list[float]]]:
    chosen = probes(args)
    results: dict[str, dict[str, list[float]]] = {m: {"base": [], "new": []} for m in args.measure}
    trees = {"base": base_tree, "new": args.tree}
    for k in range(args.rounds):
        for name in args.measure:
            for side in (("new", "base") if k % 2 == 0 else ("base", "new")):
                value = chosen[name](trees[side])
                results[name][side].append(value)
                print(f"round {k + 1}/{args.rounds} {name} {side}: {value:.3f} {MEASURES[name].unit}",
                      file=sys.stderr, flush=True)
    return results


def main(argv: Sequence[str] | None = None) -> int:
    args = parse_args(argv)
    commit = resolve_commit(args.base)
    if not (args.tree / "sim").is_dir():
        fail(PROG, f"--tree {args.tree} holds no sim/ package")
    scratch = None
    worktree = args.worktree
    if worktree is None:
        scratch = tempfile.mkdtemp(prefix="compare_base_")
        worktree = Path(scratch) / "base"
    created = not worktree_of(commit, worktree)
    if created:
        git("worktree", "add", "--detach", str(worktree), commit)
    try:
        results = compare(args, worktree)
    finally:
        if scratch is not None:
            git("worktree", "remove", "--force", str(worktree))
            os.rmdir(scratch)
    head = git("rev-parse", "--short", "HEAD", cwd=args.tree)
    dirty = " + uncommitted changes" if git("status", "--porcelain", "--untracked-files=no", cwd=args.tree) else ""
    print(f"base {commit[:9]} ({worktree}) against {args.tree} at {head}{dirty}; {args.rounds} rounds, "
          f"interleaved; {os.cpu_count()} CPUs\n")
    print(table(results, f"{commit[:7]} (median)", "this tree (median)"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
