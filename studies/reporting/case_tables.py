"""The case-study tables: per controller with intervals, the paired comparisons, and what the
episode counts can resolve."""

from __future__ import annotations

import statistics
from pathlib import Path

from controllers.registry import REFERENCE
from studies.harness.paired_tests import holm, mcnemar_exact
from studies.harness.power import episodes_needed, smallest_detectable
from studies.harness.results import kept_cell as kept
from studies.harness.study_folder import load_study
from studies.harness.survival import kept_to_end
from studies.reporting.formats import duration_ms, median_ci, median_iqr, num, pvalue, table
from studies.reporting.sources import SourceError, study_summary

DISCORDANCE = (0.2, 0.3, 0.4)
PLANES = ("xy", "yz")
DIFFERENCE = 0.15


def case_table(folders: dict[str, Path]) -> str:
    """One row per distribution and controller; with the privileged reference flown, each
    controller's episodes kept of the feasible ones, and the reference marked apart."""
    summaries = {dist: study_summary(folder) for dist, folder in folders.items()}
    feasible = any("feasible" in s for s in summaries.values())
    rows = []
    for dist, summary in summaries.items():
        for name, e in summary["controllers"].items():
            m = e["metrics"]
            label = f"{name} (reference)" if name == REFERENCE else name
            extra = [kept(e, "kept_of_feasible")] if feasible else []
            rows.append([dist, label, kept(e), *extra, median_iqr(m["length"]), median_ci(m["avg_distance"]),
                         median_iqr(m["in_view_fraction"]), duration_ms(m["act_median_ms"]["median"])])
    return table(["distribution", "controller", "kept to the end (95 % CI)",
                  *(["kept of feasible (95 % CI)"] if feasible else []), "episode length, median [IQR]",
                  "average distance (m), median (95 % CI)", "in-view fraction, median [IQR]", "act() median"], rows)


def comparison_table(folders: dict[str, Path]) -> str:
    """Every pair on the same seeds; p-values Holm-corrected within each distribution's study."""
    rows = []
    for dist, folder in folders.items():
        for c in study_summary(folder)["comparisons"]:
            if "length" not in c:
                continue
            k, d, s = c["kept_to_end"], c["avg_distance"], c["survival"]
            rows.append([dist, f"{c['a']} vs {c['b']}", f"{k['a_only']} / {k['b_only']}", pvalue(k["p_holm"]),
                         pvalue(s["p_holm"]), f"{d['median_difference']:+.2f} (r {d['rank_biserial']:+.2f})",
                         pvalue(d["p_holm"])])
    return table(["distribution", "a vs b", "kept by only a / only b", "McNemar p", "log-rank p",
                  "avg distance b - a (m), median (rank-biserial r)", "Wilcoxon p"], rows)


def plane_table(folders: dict[str, Path]) -> str:
    """Episodes kept to the end per maneuver plane (a sine in the horizontal XY or the vertical YZ plane)."""
    rows = []
    for dist, folder in folders.items():
        config, episodes = load_study(folder)
        for name in config["study"]["controllers"]:
            cells = []
            for plane in PLANES:
                mine = [r for r in episodes if r.controller == name and r.maneuver["plane"] == plane]
                cells.append(f"{sum(kept_to_end(r) for r in mine)}/{len(mine)}" if mine else "-")
            rows.append([dist, name, *cells])
    return table(["distribution", "controller", *(f"kept, {p.upper()} sines" for p in PLANES)], rows)


def _ablation_rows(variant: Path, default: Path) -> tuple[list[list[str]], list[dict[str, float]]]:
    config, varied = load_study(variant)
    _, base = load_study(default)
    rows, tests = [], []
    for name in config["study"]["controllers"]:
        a = {r.seed: r for r in varied if r.controller == name}
        b = {r.seed: r for r in base if r.controller == name}
        seeds = sorted(set(a) & set(b))
        t = mcnemar_exact([kept_to_end(a[s]) for s in seeds], [kept_to_end(b[s]) for s in seeds])
        tests.append(t)
        rows.append([name, f"{sum(kept_to_end(a[s]) for s in seeds)}/{len(seeds)}",
                     f"{sum(kept_to_end(b[s]) for s in seeds)}/{len(seeds)}", f"{t['a_only']} / {t['b_only']}"])
    return rows, tests


def ablation_table(variant: Path, default: Path, label: str) -> str:
    """Kept to the end by each controller of ``variant`` against the same controller in ``default``,
    paired by seed (exact McNemar, Holm over the controllers)."""
    return ablations_table({"": (variant, default)}, label)


def ablations_table(pairs: dict[str, tuple[Path, Path]], label: str, baseline: str = "default") -> str:
    """``ablation_table`` over several distributions (``pairs``: distribution -> (variant, default)
    studies), Holm over every controller and distribution; one unnamed distribution has no column.
    ``baseline`` names the default's column."""
    rows, tests = [], []
    for dist, (variant, default) in pairs.items():
        mine, found = _ablation_rows(variant, default)
        rows += [[dist, *row] if dist else row for row in mine]
        tests += found
    for row, p in zip(rows, holm([t["p"] for t in tests]), strict=True):
        row.append(pvalue(p))
    head = ["controller", f"kept, {label}", f"kept, {baseline}", f"kept by only one: {label} / {baseline}",
            "McNemar p (Holm)"]
    return table(["distribution", *head] if any(pairs) else head, rows)


def reference_table(folders: dict[str, Path]) -> str:
    """Each controller against the privileged reference on the same seeds (exact McNemar, Holm over the
    controllers of a distribution): the reference stays out of a study's own Holm family, so whether a
    controller keeps fewer than what was possible is tested here, apart. As in a study's own tests, a
    seed where either episode failed (its controller raised or hung) is left out of the pair."""
    rows, tests = [], []
    for dist, folder in folders.items():
        config, episodes = load_study(folder)
        ref = {r.seed: kept_to_end(r) for r in episodes if r.controller == REFERENCE and not r.failed}
        if not ref:
            raise SourceError(f"{folder}: the reference {REFERENCE!r} was not flown there")
        found = []
        for name in config["study"]["controllers"]:
            if name == REFERENCE:
                continue
            mine = {r.seed: kept_to_end(r) for r in episodes if r.controller == name and not r.failed}
            seeds = sorted(set(mine) & set(ref))
            if not seeds:
                raise SourceError(f"{folder}: {name!r} and the reference {REFERENCE!r} share no seed that "
                                  f"both flew without failing")
            t = mcnemar_exact([ref[s] for s in seeds], [mine[s] for s in seeds])
            found.append(t["p"])
            rows.append([dist, name, f"{sum(mine[s] for s in seeds)}/{len(seeds)}",
                         f"{sum(ref[s] for s in seeds)}/{len(seeds)}", f"{t['a_only']} / {t['b_only']}"])
        tests += holm(found)
    for row, p in zip(rows, tests, strict=True):
        row.append(pvalue(p))
    return table(["distribution", "controller", "kept", f"kept by {REFERENCE}",
                  f"kept by only one: {REFERENCE} / controller", "McNemar p (Holm)"], rows)


def discordance(folders: dict[str, Path]) -> list[float]:
    """Per pair: the fraction of paired episodes that only one of the two kept."""
    out = []
    for folder in folders.values():
        for c in study_summary(folder)["comparisons"]:
            if c.get("kept_to_end") and c["episodes"]:
                out.append((c["kept_to_end"]["a_only"] + c["kept_to_end"]["b_only"]) / c["episodes"])
    return out


def _detectable(episodes: int, psi: float) -> str:
    d = smallest_detectable(episodes, psi)
    return f"none up to {psi:.2f}" if d != d else f"{d:.2f}"


def tests_per_study(folder: Path) -> int:
    """How many p-values one study's Holm correction covers."""
    return sum(isinstance(t, dict) and "p_holm" in t for c in study_summary(folder)["comparisons"] for t in c.values())


def power_table(folders: dict[str, Path]) -> str:
    """Episodes a 15-point kept-to-end difference needs at 80 % power, and the smallest difference 25
    and 100 episodes detect, at the discordance the studies show."""
    seen = discordance(folders)
    tests = max(tests_per_study(f) for f in folders.values())
    rows = []
    for psi in DISCORDANCE:
        rows.append([f"{psi:.1f}", str(episodes_needed(DIFFERENCE, psi)),
                     str(episodes_needed(DIFFERENCE, psi, alpha=0.05 / tests)),
                     _detectable(25, psi), _detectable(100, psi)])
    header = ["only one kept (fraction of pairs)", "episodes for a 15-point difference, one test",
              f"the same, Holm's first step over {tests} tests",
              "smallest difference 25 episodes detect", "the same, 100 episodes"]
    note = (f"\nThe pairs of the studies above: only one controller kept the target in a median "
            f"{statistics.median(seen):.2f} of paired episodes (range {min(seen):.2f}-{max(seen):.2f}, "
            f"{len(seen)} pairs).\n")
    return table(header, rows) + note


def headline_table(folders: dict[str, Path]) -> str:
    """One row per controller, one column per distribution (``folders``: distribution -> study): the
    episodes kept to the end (Wilson 95 % interval) and the median average distance (bootstrap 95 %)."""
    summaries = {dist: study_summary(folder)["controllers"] for dist, folder in folders.items()}
    names = list(dict.fromkeys(n for s in summaries.values() for n in s))
    rows = []
    for name in names:
        cells = []
        for s in summaries.values():
            e = s.get(name)
            if e is None:
                cells.append("-")
                continue
            m = e["metrics"]["avg_distance"]
            low, high = m["median_ci"]
            cells.append(f"{kept(e)}; {num(m['median'])} m ({num(low)}-{num(high)})")
        rows.append([name, *cells])
    return table(["controller", *(f"{d}: kept (95 % CI); median avg distance (95 % CI)" for d in folders)], rows)
