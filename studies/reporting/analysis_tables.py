"""Tables of the control analysis and the latency study, from their committed summaries."""

from __future__ import annotations

from pathlib import Path

from studies.harness.intervals import wilson
from studies.reporting.formats import median_iqr, num, table
from studies.reporting.sources import SourceError, read_json

AXES = {"horizontal": "horizontal (yaw + lateral)", "vertical": "vertical"}


def margins_table(summary_path: Path) -> str:
    """Gain and phase margins and crossover of each loop, without and with one step of delay."""
    margins = read_json(summary_path)["margins"]
    delayed = {(m["controller"], m["axis"]): m for m in margins if m["delay_steps"] == 1}
    rows = []
    for m in (m for m in margins if m["delay_steps"] == 0):
        d = delayed[(m["controller"], m["axis"])]
        rows.append([m["controller"], AXES.get(m["axis"], m["axis"]), f"{m['gain_margin_db']:.1f} dB",
                     f"{m['phase_margin_deg']:.1f} deg", f"{m['crossover_hz']:.2f} Hz",
                     f"{d['gain_margin_db']:.1f} dB, {d['phase_margin_deg']:.1f} deg"])
    return table(["controller", "loop", "gain margin", "phase margin", "crossover", "with a 1-step delay"], rows)


def latency_check_table(summary_path: Path) -> str:
    """The one-step-latency check: the horizontal loop's phase margin with a step of delay, against
    the episodes kept with no latency and at ``rpi5``."""
    lat = read_json(summary_path)["latency"]
    n = lat["episodes"]
    rows = [[name, f"{pm:.1f} deg", f"{lat['kept'][name]['none']}/{n}", f"{lat['kept'][name]['rpi5']}/{n}"]
            for name, pm in lat["phase_margin_deg"].items()]
    return table(["controller", "horizontal phase margin, 1-step delay", "kept, no latency", "kept, rpi5"], rows)


def latency_kept_table(folders: dict[str, Path]) -> str:
    """Episodes kept to the end per controller and distribution, one count per compute profile."""
    studies = {dist: read_json(folder / "latency_summary.json") for dist, folder in folders.items()}
    first = next(iter(studies.values()))
    profiles = list(first)
    controllers = list(first[profiles[0]]["tracked"])
    rows = [[c, *(" / ".join(str(studies[d][p]["tracked"][c]) for p in profiles) for d in studies)]
            for c in controllers]
    episodes = len(first[profiles[0]]["lengths"][controllers[0]])
    half = wilson(episodes // 2, episodes)
    note = (f"\nEach count is of {episodes} episodes ({', '.join(p.split('__')[-1] for p in profiles)}); "
            f"at {episodes // 2}/{episodes} the Wilson 95 % interval is {half[0]:.2f}-{half[1]:.2f}, so only "
            f"differences of several episodes mean anything.\n")
    return table(["controller", *studies], rows) + note


def front_end_latency_table(summary_path: Path) -> str:
    """Per controller and front-end, one cell per compute profile: length median [IQR], kept, and for
    a profile with latency the frames dropped and the perception age (medians)."""
    cells = read_json(summary_path)
    keys = list(cells)
    front_ends = list(dict.fromkeys(k.split("__")[0] for k in keys))
    profiles = list(dict.fromkeys(k.split("__")[1] for k in keys))
    controllers = list(cells[keys[0]]["tracked"])
    episodes = len(cells[keys[0]]["lengths"][controllers[0]])
    rows = []
    for c in controllers:
        for fe in front_ends:
            row = [c, fe]
            for hw in profiles:
                cell = cells[f"{fe}__{hw}"]
                m = cell["cells"][c]
                text = f"{median_iqr(m['length'])}, {cell['tracked'][c]}/{episodes}"
                if hw != "none":
                    dropped, age = m["frames_dropped"]["median"], m["perception_age_s"]["median"]
                    text += f"; {100 * dropped:.0f} % dropped, age {num(age)} s"
                row.append(text)
            rows.append(row)
    return table(["controller", "front-end", *profiles], rows)


def benchmark_table(path: Path) -> str:
    """The table of a benchmark's committed output (``benchmarks/*.py ... > results/benchmarks/*.txt``)."""
    if not path.is_file():
        raise SourceError(f"{path} is missing")
    lines = [line for line in path.read_text().splitlines() if line.startswith("|")]
    if not lines:
        raise SourceError(f"{path} holds no table")
    return "\n".join(lines) + "\n"
