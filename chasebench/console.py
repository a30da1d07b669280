"""``chasebench <command> [options]``: every study, training, report and diagnostic command line
under one name.

``chasebench case-study --dist high_amp`` does what ``python studies/case_study.py --dist high_amp``
does: the command's module runs as ``__main__`` with the remaining arguments, its help, errors and
exit status unchanged but for its name (``chasebench case-study``). Modules load by name only when
their command runs, so ``chasebench --help`` imports none of them and a missing one fails only its
own command. A ``module:Class`` plug-in in the current folder is found as the scripts find it: the
plug-in resolver makes the folder importable after the installed packages, so a file there cannot
shadow them, and spawned workers inherit that path.
"""

from __future__ import annotations

import argparse
import importlib.util
import runpy
import sys
from collections.abc import Sequence
from dataclasses import dataclass

from chasebench import __version__
from studies.harness.cli import OneLineParser, fail, invoked_as


@dataclass(frozen=True)
class Command:
    """A subcommand: the module that runs it and its line in ``chasebench --help``."""

    module: str
    summary: str
    group: str


GROUPS = ("studies", "training and shipping", "results", "diagnostics")

COMMANDS: dict[str, Command] = {
    "case-study": Command("studies.case_study", "paired episodes per controller on a maneuver distribution "
                          "(the paper's case studies)", "studies"),
    "perception-study": Command("studies.perception_study", "YOLO, KCF and YOLO-KCF on rendered sets: accuracy, "
                                "losses and speed", "studies"),
    "latency-study": Command("studies.latency_study", "tracking against perception front-end x compute profile",
                             "studies"),
    "control-analysis": Command("studies.control_analysis", "linear loop models, margins and predicted vs "
                                "simulated limits", "studies"),
    "episode": Command("studies.episode", "one episode: trajectory and time-series figures, an FPV video or "
                       "snapshot", "studies"),
    "tune-pid": Command("studies.tune_pid", "tune the IBVS-PID gains at the design point", "training and shipping"),
    "train-detector": Command("studies.train_detector", "train the YOLO-style target detector on rendered frames",
                              "training and shipping"),
    "train-ppo": Command("studies.train_ppo", "train the PPO neuro-controller with the paper's 13 discrete actions",
                         "training and shipping"),
    "evaluate-ppo": Command("studies.evaluate_ppo", "fly training runs' candidate PPO checkpoints on an "
                            "experiment's selection seeds and choose one", "training and shipping"),
    "ship": Command("studies.ship_policy", "ship an evaluated PPO policy as the package's policy, with its card",
                    "training and shipping"),
    "train-distilled": Command("studies.train_distilled", "train the distilled student with DAgger from the "
                               "privileged oracle", "training and shipping"),
    "evaluate-distilled": Command("studies.evaluate_distilled", "choose a distillation run's student on its "
                                  "selection seeds", "training and shipping"),
    "ship-distilled": Command("studies.ship_distilled", "ship a chosen distilled student as the package's "
                              "policy, with its card", "training and shipping"),
    "summarize": Command("studies.summarize_study", "rewrite a study folder's summary and figures, or merge "
                         "studies", "results"),
    "report": Command("studies.report", "regenerate the results blocks of README.md and docs/ from committed "
                      "results, or check them", "results"),
    "why-lost": Command("studies.tools.why_lost", "why episodes were lost: the target left the view or "
                        "perception missed it", "diagnostics"),
    "reward-breakdown": Command("studies.tools.reward_breakdown", "each controller's return and reward terms "
                                "under the training reward", "diagnostics"),
    "action-table": Command("studies.tools.action_table", "what the 13 discrete actions cost a controller",
                            "diagnostics"),
    "calibrate-sensing": Command("studies.tools.calibrate_sensing", "fit the projected perception's error model "
                                 "to the real detector", "diagnostics"),
    "identify-autopilot": Command("studies.tools.identify_autopilot", "fit the autopilot's velocity loops to "
                                  "simulated step responses", "diagnostics"),
    "make-dataset": Command("studies.tools.make_dataset", "render the detector's training and test sets",
                            "diagnostics"),
    "evaluate-detector": Command("studies.tools.evaluate_detector", "detector weights on held-out sets: AP50, "
                                 "false positives, recall by size", "diagnostics"),
}


def listing() -> str:
    """The commands by group, one line each, for ``chasebench --help``."""
    width = max(map(len, COMMANDS)) + 2
    blocks = []
    for group in GROUPS:
        lines = [f"  {name:<{width}}{c.summary}" for name, c in COMMANDS.items() if c.group == group]
        blocks.append(f"{group}:\n" + "\n".join(lines))
    return "\n\n".join(blocks)


def parser() -> OneLineParser:
    p = OneLineParser(prog="chasebench", formatter_class=argparse.RawDescriptionHelpFormatter,
                      usage="chasebench [--version] [--help] COMMAND [options]",
                      description="Vision-based active tracking of a flying target: studies, training and "
                                  "reports.",
                      epilog=f"{listing()}\n\n'chasebench COMMAND --help' shows a command's options.")
    p.add_argument("--version", action="version", version=f"chasebench {__version__}")
    p.add_argument("command", nargs="?", metavar="COMMAND", help="the command to run (listed below)")
    return p


def run(name: str, argv: Sequence[str]) -> None:
    """Run command ``name`` as its script would run with ``argv``; ends with its SystemExit."""
    command = COMMANDS[name]
    shown = f"chasebench {name}"
    if importlib.util.find_spec(command.module) is None:
        fail("chasebench", f"command {name!r} needs module {command.module}, which is not installed")
    sys.argv = [shown, *argv]
    with invoked_as(shown):
        runpy.run_module(command.module, run_name="__main__", alter_sys=True)


def main(argv: Sequence[str] | None = None) -> int:
    """``chasebench [--version|--help] COMMAND [options]``."""
    args = list(sys.argv[1:] if argv is None else argv)
    split = next((i for i, a in enumerate(args) if not a.startswith("-")), len(args))
    p = parser()
    name = p.parse_args(args[:split + 1]).command  # --help, --version and unknown options end here
    if name is None:
        p.error("give a COMMAND: 'chasebench --help' lists them")
    if name not in COMMANDS:
        p.error(f"unknown command {name!r}: known are {', '.join(COMMANDS)}")
    run(name, args[split + 1:])
    return 0
