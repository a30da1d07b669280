"""The PPO tables: the training runs and the recipe rule (from the shipped card), and the shipped
recipe's training seeds against the PID, with intervals over seeds x episodes."""

from __future__ import annotations

import statistics
from collections.abc import Collection
from pathlib import Path
from typing import Any

from studies.harness.intervals import iqm_ci, probability_of_improvement
from studies.harness.results import kept_cell as kept
from studies.harness.results import read_episodes
from studies.harness.rollout import EpisodeResult
from studies.reporting.formats import num, table
from studies.reporting.sources import SourceError, read_json, study_summary
from studies.training.ppo_confirmation import candidate_name, shipped_history, start_chain

RUN_COLUMNS = ("run", "recipe", "changes", "seed", "steps", "wall_min", "evaluations", "selected_step", "kept",
               "mean_abs_error")


def _choice(card: Path) -> dict[str, Any]:
    training = read_json(card).get("training", {})
    if "recipe_choice" not in training:
        raise SourceError(f"{card} records no recipe choice (studies/ppo_runs.py --ship writes it)")
    return training["recipe_choice"]


def runs_table(card: Path) -> str:
    """Every training run the recipe rule judged, as ``ppo_runs.py`` recorded them in the card."""
    return table(list(RUN_COLUMNS), [[str(r[c]) for c in RUN_COLUMNS] for r in _choice(card)["runs"]])


def recipe_table(card: Path) -> str:
    """The rule's verdict per recipe, and the bar it was held to."""
    choice = _choice(card)
    rows = []
    for r in choice["recipes"]:
        seeds = len(r["seeds"].split(","))
        qualifies = "yes" if r["qualifies"] else ("no (1 seed)" if seeds == 1 and r["median_kept"] >= choice[
            "baseline"]["kept"] else "no")
        rows.append([r["recipe"], r["changes"], r["seeds"], num(r["median_kept"]), num(r["median_mean_abs_error"]),
                     qualifies, "**yes**" if r["chosen"] else "no"])
    b = choice["baseline"]
    note = (f"\nThe bar: the {b['controller']} kept {b['kept']}/{b['episodes']} of the same held-out episodes "
            f"(mean \\|d - d*\\| {b['mean_abs_error']:.2f} m).\n")
    return table(["recipe", "changes", "seeds", "median kept", "median mean |d - d*| (m)", "qualifies", "chosen"],
                 rows) + note


def seed_rows_table(runs: dict[str, Path], baseline: dict[str, Path], card: Path) -> str:
    """One row per training seed of the shipped recipe, and the PID: held-out score, then per
    distribution the episodes kept (Wilson 95 % interval) and the median average distance. The
    shipped row (bold) is the card's own run, so the label cannot drift from the weights."""
    choice = _choice(card)
    held = {r["run"]: r for r in choice["runs"]}
    shipped = shipped_run(card)
    rows = []
    for name, run in runs.items():
        r = _held_out(held, run)
        rows.append([_label(name, r["run"] == shipped), f"{r['kept']}, {r['mean_abs_error']:.2f} m",
                     *(_kept_and_distance(run / "projected" / d, "ppo") for d in baseline)])
    b = choice["baseline"]
    rows.append([b["controller"], f"{b['kept']}/{b['episodes']}, {b['mean_abs_error']:.2f} m",
                 *(_kept_and_distance(folder, "pid") for folder in baseline.values())])
    return table(["policy", "held-out kept, mean |d - d*|",
                  *(f"{d}: kept (95 % CI), median avg distance" for d in baseline)], rows)


def shipped_run(card: Path) -> str:
    """The name of the run whose weights the card describes: the chosen recipe's run at the card's seed,
    for a fine-tune (a card with a ``start``) the run its confirmation chose, and for a policy shipped by
    the second look (``reconfirm_ppo.py --ship``) the run it names."""
    training = read_json(card)["training"]
    if "reconfirmation" in training:
        return str(training["reconfirmation"]["run"])
    if "start" in training:
        return str(training["confirmation"]["chosen"]["run"])
    choice = _choice(card)
    seed = read_json(card)["training"]["seed"]
    chosen = [(r["recipe"], r["changes"]) for r in choice["recipes"] if r["chosen"]]
    matches = [r["run"] for r in choice["runs"] if (r["recipe"], r["changes"]) in chosen and r["seed"] == seed]
    if len(matches) != 1:
        raise SourceError(f"{card}: expected one run of the chosen recipe at seed {seed}, found {matches}")
    return matches[0]


def seed_full_table(runs: dict[str, Path], baseline: dict[str, Path], projected: dict[str, Path], card: Path) -> str:
    """Per training seed (``runs``: label -> run results folder, ``<folder>/full/<dist>``), the full
    pipeline's case-study figures per distribution, and the same seed's projected nominal episodes
    cut to the full pipeline's seeds (a front-end comparison on the same episodes). The shipped
    run's full-pipeline figures are the headline study's (``baseline``, whose pid rows close the
    table, beside the headline projected study's, ``projected``), flown once."""
    choice = _choice(card)
    held = {r["run"]: r for r in choice["runs"]}
    shipped = shipped_run(card)
    rows = []
    for name, run in runs.items():
        mine = _held_out(held, run)["run"] == shipped
        folders = baseline if mine else {d: run / "full" / d for d in baseline}
        if not mine and not all((f / "summary.json").exists() for f in folders.values()):
            continue  # a seed never flown with the full pipeline
        seeds = {r.seed for r in read_episodes(folders["nominal"] / "episodes.csv") if r.controller == "ppo"}
        rows.append([_label(name, mine),
                     *(_kept_and_distance(folder, "ppo") for folder in folders.values()),
                     _subset_cell(run / "projected" / "nominal" / "episodes.csv", "ppo", seeds)])
    pid_seeds = {r.seed for r in read_episodes(baseline["nominal"] / "episodes.csv") if r.controller == "pid"}
    rows.append(["pid", *(_kept_and_distance(folder, "pid") for folder in baseline.values()),
                 _subset_cell(projected["nominal"] / "episodes.csv", "pid", pid_seeds)])
    return table(["policy", *(f"{d}: kept (95 % CI), median avg distance" for d in baseline),
                  "nominal, projected perception, same seeds: kept, median avg distance"], rows)


def _subset_cell(episodes: Path, controller: str, seeds: set[int]) -> str:
    rows = on_seeds(read_episodes(episodes), controller, seeds, episodes)
    kept_n = sum(r.termination == "max_steps" for r in rows)
    return f"{kept_n}/{len(rows)}, {num(statistics.median(r.metrics['avg_distance'] for r in rows))} m"


def shipped_recipe(card: Path) -> str:
    """The results folder key of the shipped run (``ppo_dw6_s2`` -> ``dw6``: runs are named
    ``ppo_<key>_s<seed>``, and ``docs/results/ppo/<key>/s<seed>`` holds each one's results)."""
    run = shipped_run(card)
    key, _, seed = run.removeprefix("ppo_").rpartition("_s")
    if not key or not seed.isdigit():
        raise SourceError(f"{card}: the shipped run {run!r} is not named ppo_<recipe>_s<seed>")
    return key


def _label(name: str, shipped: bool) -> str:
    return f"**{name} (shipped)**" if shipped else name


def _held_out(held: dict[str, dict[str, Any]], run: Path) -> dict[str, Any]:
    """The card's row of the run whose folder name ends like ``run`` (``shape2/s2`` -> ``ppo_shape2_s2``)."""
    name = f"ppo_{run.parent.name}_{run.name}"
    if name in held:
        return held[name]
    card = run / "policy.json"
    if not card.exists():  # a fine-tune's run is judged by its confirmation, not the recipe choice
        raise SourceError(f"the shipped card records no run {name!r} for {run}, and {card} is missing")
    best = read_json(card)["training"]["selection"]["selected"]
    return {"run": name, "kept": f"{best['kept']}/{best['episodes']}", "mean_abs_error": best["mean_abs_error"]}


def _kept_and_distance(folder: Path, controller: str) -> str:
    e = study_summary(folder)["controllers"][controller]
    return f"{kept(e)}, {num(e['metrics']['avg_distance']['median'])} m"


def _by_seed(results: list[EpisodeResult], controller: str) -> dict[int, EpisodeResult]:
    return {r.seed: r for r in results if r.controller == controller and not r.failed}


def seed_table(runs: dict[str, Path], baseline: dict[str, Path], seed: int = 0) -> str:
    """Per distribution, over the training seeds' episodes: the interquartile mean of episode length
    and of mean |d - d*| (stratified bootstrap interval), and the probability that the policy does
    better than the PID on the same episode seed (outlasts it; stays closer to d*)."""
    rows = []
    for i, (dist, pid_folder) in enumerate(baseline.items()):
        pid = _by_seed(read_episodes(pid_folder / "episodes.csv"), "pid")
        lengths, errors, longer, closer = [], [], [], []
        seeds: list[int] = []
        for run in runs.values():
            mine = _by_seed(read_episodes(run / "projected" / dist / "episodes.csv"), "ppo")
            if not set(mine) <= set(pid) or (seeds and sorted(mine) != seeds):
                raise SourceError(f"{run}/projected/{dist} flew other seeds than the PID study {pid_folder} "
                                  "or the other training seeds")
            seeds = sorted(mine)
            lengths.append([mine[s].metrics["length"] for s in seeds])
            errors.append([mine[s].metrics["mean_range_error"] for s in seeds])
            longer.append([mine[s].metrics["length"] - pid[s].metrics["length"] for s in seeds])
            closer.append([pid[s].metrics["mean_range_error"] - mine[s].metrics["mean_range_error"] for s in seeds])
        pid_len = [[pid[s].metrics["length"] for s in seeds]]
        pid_err = [[pid[s].metrics["mean_range_error"] for s in seeds]]
        rows.append([dist, f"{len(runs)} x {len(lengths[0])}", _iqm(lengths, [seed, i, 0]), _iqm(pid_len, [seed, i, 1]),
                     _iqm(errors, [seed, i, 2]), _iqm(pid_err, [seed, i, 3]), _poi(longer, [seed, i, 4]),
                     _poi(closer, [seed, i, 5])])
    return table(["distribution", "seeds x episodes", "IQM length, ppo (95 % CI)", "IQM length, pid",
                  "IQM mean |d - d*| (m), ppo", "IQM mean |d - d*|, pid", "P(ppo outlasts pid)",
                  "P(ppo closer to d*)"], rows)


def _iqm(per_seed: list[list[float]], seed: list[int]) -> str:
    r = iqm_ci(per_seed, seed)
    return f"{num(r['iqm'])} ({num(r['ci95'][0])}-{num(r['ci95'][1])})"


def _poi(per_seed: list[list[float]], seed: list[int]) -> str:
    r = probability_of_improvement(per_seed, seed)
    return f"{r['probability']:.2f} ({r['ci95'][0]:.2f}-{r['ci95'][1]:.2f})"


BAR_DISTANCE_M = {"nominal": 10.0, "low_amp": 9.0}  # issue 16's bar: median average distance at most this


def bar_table(fronts: dict[str, dict[str, Path]], seeds: range) -> str:
    """The shipped policy against this project's bar, per front-end (label -> distribution -> headline
    study), on ``seeds``: episodes kept against the PID's on the same episodes, and the median average
    distance against the bar's limit. Bold marks a miss; high_amp is reported, not judged."""
    rows = []
    for label, folders in fronts.items():
        cells, met = [], True
        for dist, limit in BAR_DISTANCE_M.items():
            episodes = read_episodes(folders[dist] / "episodes.csv")
            ppo, pid = (on_seeds(episodes, c, seeds, folders[dist]) for c in ("ppo", "pid"))
            kept_ppo, kept_pid = (sum(r.termination == "max_steps" for r in x) for x in (ppo, pid))
            median = statistics.median(r.metrics["avg_distance"] for r in ppo)
            ok_kept, ok_distance = kept_ppo >= kept_pid, median <= limit
            met = met and ok_kept and ok_distance
            cells += [_bold(f"{kept_ppo}/{len(ppo)}", not ok_kept) + f" ({kept_pid}/{len(pid)})",
                      _bold(f"{num(median)} m", not ok_distance) + f" (bar {limit:g})"]
        rows.append([label, *cells, "yes" if met else "no"])
    return table(["shipped policy, seeds " + f"{seeds.start}-{seeds.stop - 1}", "nominal kept (PID)",
                  "nominal median avg distance", "low_amp kept (PID)", "low_amp median avg distance", "meets"], rows)


def on_seeds(episodes: list[EpisodeResult], controller: str, seeds: Collection[int], source: Path
              ) -> list[EpisodeResult]:
    """``controller``'s episodes on exactly ``seeds``, every one finished, or a SourceError naming the gap."""
    rows = [r for r in episodes if r.controller == controller and r.seed in seeds and not r.failed]
    missing = sorted(set(seeds) - {r.seed for r in rows})
    if missing or len(rows) != len(set(seeds)):
        raise SourceError(f"{source} lacks finished {controller} episodes for seeds {missing}")
    return rows


def _bold(text: str, bold: bool) -> str:
    return f"**{text}**" if bold else text


CONFIRMATION_COLUMNS = ("run", "seed", "step", "selection kept", "selection mean |d - d*| (m)",
                        "confirmation kept", "confirmation mean |d - d*| (m)", "paired against the chosen one")


def confirmation_chain(card: Path, replaced: int = 0) -> list[dict[str, Any]]:
    """The confirmations behind the shipped policy, the recipe's first (``start_chain``), or behind the
    policy it replaced ``replaced`` ships ago (``reconfirm_ppo.py --ship`` keeps it under ``replaces``)."""
    history = shipped_history(read_json(card).get("training", {}))
    if not 0 <= replaced < len(history):
        raise SourceError(f"{card} records {len(history) - 1} replaced policies, not one {replaced} ships ago")
    return [t["confirmation"] for t in start_chain(history[replaced]) if "confirmation" in t]


def confirmation_table(card: Path, studies: Path, level: int = 0, replaced: int = 0) -> str:
    """A confirmation the shipped card records (``level`` 0: the recipe's, which judged the chosen
    recipe's seeds; ``level`` k: the k-th fine-tune's, which judged its seeds and its start; of the
    policy shipped ``replaced`` ships before the current one): every candidate's two scores, the chosen
    one bold, and each other candidate against it on the same 100 episodes (Wilcoxon signed-rank on the
    per-episode mean |d - d*|; ``studies/<run>_<step>/nominal`` holds each candidate's study)."""
    from scipy.stats import wilcoxon

    chain = confirmation_chain(card, replaced)
    if not 0 <= level < len(chain):
        raise SourceError(f"{card} records {len(chain)} confirmation(s), not one at level {level} "
                          f"(studies/confirm_ppo.py --ship writes them)")
    c = chain[level]

    def errors(x: dict[str, Any]) -> dict[int, float]:
        folder = studies / candidate_name(x) / "nominal"
        return {r.seed: r.metrics["mean_range_error"] for r in read_episodes(folder / "episodes.csv")
                if r.controller == "ppo"}

    chosen = errors(c["chosen"])
    rows = []
    for x in c["candidates"]:
        shipped = {"run": x["run"], "timesteps": x["timesteps"]} == c["chosen"] and not x.get("start")
        if shipped:
            paired = "-"
        else:
            mine = errors(x)
            seeds = sorted(chosen)
            if sorted(mine) != seeds:
                raise SourceError(f"{studies}: {x['run']} at {x['timesteps']} flew other episodes than the chosen one")
            diff = [mine[k] - chosen[k] for k in seeds]
            paired = f"{statistics.median(diff):+.2f} m median, p = {wilcoxon(diff).pvalue:.2g}"
        rows.append([_bold(x["run"], shipped), str(x["seed"]), str(x["timesteps"]),
                     f"{x['selection_kept']}/{x['selection_episodes']}", f"{x['selection_error']:.2f}",
                     f"{x['kept']}/{x['episodes']}", _bold(f"{x['mean_abs_error']:.2f}", shipped), paired])
    b = c["baseline"]
    note = (f"\nThe bar: the {b['controller']} kept {b['kept']}/{b['episodes']} of the confirmation episodes "
            f"(mean \\|d - d*\\| {b['mean_abs_error']:.2f} m).\n")
    return table(list(CONFIRMATION_COLUMNS), rows) + note
