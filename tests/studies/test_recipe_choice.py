"""The recipe rule: judged on the held-out episodes against the PID measured there, never on the case studies."""

import json
import shutil
from pathlib import Path

import pytest

from controllers.typed_config import ConfigError
from studies.training.ppo_confirmation import shipped_history, start_chain
from studies.training.recipe_choice import Baseline, chosen_run, read_baseline, recipe_rows

COMMITTED = Path(__file__).resolve().parents[2] / "docs" / "results" / "ppo" / "heldout_pid"


def run(recipe: str, changes: str, seed: int, kept: int, error: float) -> dict:
    return {"recipe": recipe, "changes": changes, "seed": seed, "selected_step": 50_000, "kept": f"{kept}/20",
            "mean_abs_error": error}


def test_committed_baseline_is_the_pid_on_the_selection_episodes():
    base = read_baseline(COMMITTED)
    # 12 of 20 and 1.18 m: the committed episodes.csv; the study is deterministic, so exact.
    assert (base.kept, base.episodes) == (12, 20)
    assert base.mean_abs_error == pytest.approx(1.1836, abs=1e-4)


def test_a_study_of_other_episodes_is_refused(tmp_path):
    folder = tmp_path / "study"
    shutil.copytree(COMMITTED, folder)
    config = folder / "config.yaml"
    config.write_text(config.read_text().replace("seed: 10000", "seed: 0", 1))
    with pytest.raises(ConfigError, match="not a study of the held-out episodes.*'seed': 0"):
        read_baseline(folder)


def test_the_closest_qualifying_recipe_is_chosen_and_keeping_more_earns_nothing_beyond_the_bar():
    bar = Baseline("pid", 12, 20, 1.2)
    runs = ([run("authors", "-", s, 20, 7.0 + s / 10) for s in range(3)]
            + [run("authors", "shaping=2", s, k, e) for s, k, e in [(0, 17, 4.4), (1, 12, 3.7), (2, 19, 4.8)]]
            + [run("authors", "shaping=8", s, k, 2.0) for s, k in [(0, 11), (1, 20), (2, 11)]]
            + [run("shaped", "-", 0, 20, 1.0)])
    rows = {(r["recipe"], r["changes"]): r for r in recipe_rows(runs, bar)}
    assert rows[("authors", "shaping=2")]["median_kept"] == 17
    assert rows[("authors", "shaping=2")]["median_mean_abs_error"] == 4.4
    assert not rows[("authors", "shaping=8")]["qualifies"]  # median kept 11 < the PID's 12
    assert not rows[("shaped", "-")]["qualifies"]  # one seed is not a recipe's result
    assert [k for k, r in rows.items() if r["chosen"]] == [("authors", "shaping=2")]
    shipped = chosen_run(runs, bar)
    assert (shipped["changes"], shipped["seed"]) == ("shaping=2", 2)  # its seed with most kept (19/20)
    # a bar of 20/20: only the recipe that keeps every held-out episode on every seed still qualifies
    assert chosen_run(runs, Baseline("pid", 20, 20, 1.2))["changes"] == "-"
    assert chosen_run(runs, Baseline("pid", 21, 20, 1.2)) is None


def test_a_recipe_with_a_selection_bar_ships_its_seed_by_that_bar():
    """Within the chosen recipe the seed scores by its run's own rule: past its bar only closeness counts."""
    bar = Baseline("pid", 12, 20, 1.2)
    runs = [dict(run("authors", "dw6, selection bar 0.6", s, k, e), bar=0.6)
            for s, k, e in [(0, 13, 2.84), (1, 14, 2.95), (2, 17, 3.18)]]
    assert chosen_run(runs, bar)["seed"] == 0  # 13/20 at 2.84 m: 17/20 at 3.18 m earns nothing for the extra 4
    assert chosen_run([{**r, "bar": 1.0} for r in runs], bar)["seed"] == 2  # most kept first without a bar


def test_the_shipped_cards_runs_reproduce_its_recorded_choice():
    """``ppo_runs.py --prior``: the rows a card recorded, judged again by the rule, give the card's verdict."""
    from studies.ppo_runs import prior_rows

    card = COMMITTED.parents[3] / "controllers" / "data" / "ppo_policy.json"
    recorded = json.loads(card.read_text())["training"]["recipe_choice"]
    rows = prior_rows(card)
    assert [r["run"] for r in rows] == [r["run"] for r in recorded["runs"]]
    assert all(r["bar"] == 1.0 or "selection bar" in r["changes"] for r in rows)
    base = Baseline(**recorded["baseline"])
    assert [(r["recipe"], r["changes"], r["chosen"]) for r in recipe_rows(rows, base)] == [
        (r["recipe"], r["changes"], r["chosen"]) for r in recorded["recipes"]]
    training = json.loads(card.read_text())["training"]
    stage_one = chosen_run(rows, base)
    # the confirmation (studies/confirm_ppo.py) re-flies the chosen recipe's best checkpoints on fresh
    # held-out episodes and may ship another seed of that recipe; without one, the rule's seed ships.
    # A fine-tune keeps what it started from under "start", down to the recipe's confirmation (the
    # deepest start; a fine-tune's seed is its own); a policy shipped over another keeps that one's
    # card under "replaces", and the oldest is the one the recipe choice shipped
    recipe_stage = start_chain(shipped_history(training)[-1])[0]
    confirmed = recipe_stage.get("confirmation", {}).get("chosen", {}).get("run", stage_one["run"])
    assert confirmed in {r["run"] for r in rows if (r["recipe"], r["changes"]) == (stage_one["recipe"],
                                                                                   stage_one["changes"])}
    assert recipe_stage["seed"] == next(r["seed"] for r in rows if r["run"] == confirmed)


def test_a_run_row_reads_its_bar_from_its_card(tmp_path):
    """A card written before the bar selected most-kept-first; one with a bar is another recipe row."""
    from studies.ppo_runs import run_row

    committed = COMMITTED.parent / "dw6" / "s2"
    before = run_row(committed)
    assert (before["bar"], before["selected_step"], before["kept"]) == (1.0, 1_000_000, "17/20")
    assert "selection bar" not in before["changes"]
    folder = tmp_path / "s2"
    shutil.copytree(committed, folder, ignore=shutil.ignore_patterns("projected", "full"))
    card = json.loads((folder / "policy.json").read_text())
    card["training"]["selection"]["bar"] = 0.6
    (folder / "policy.json").write_text(json.dumps(card))
    after = run_row(folder)
    # the same evaluations under the bar: 14/20 at 2.44 m (950k) beats 17/20 at 3.18 m
    assert (after["bar"], after["selected_step"], after["kept"]) == (0.6, 950_000, "14/20")
    assert after["changes"] == before["changes"] + ", selection bar 0.6"


def test_a_fine_tune_names_its_start_and_perception_and_the_projected_rule_refuses_it(tmp_path):
    """A fine-tune on the full pipeline selects on other episodes' figures than the PID's projected
    bar: its row says so, and the recipe rule will not judge it (the confirmation does)."""
    import subprocess

    import yaml
    from cli_scripts import command

    from studies.ppo_runs import run_row

    folder = tmp_path / "ppo_ft_s0"
    shutil.copytree(COMMITTED.parent / "dw6bar" / "s2", folder, ignore=shutil.ignore_patterns("projected", "full"))
    setup = yaml.safe_load((folder / "setup.yaml").read_text())
    setup.update(perception="yolo_kcf", init="docs/results/ppo/start/policy.pt", init_sha256="ab" * 32)
    (folder / "setup.yaml").write_text(yaml.safe_dump(setup))
    assert run_row(folder)["changes"].endswith("perception yolo_kcf, init start/policy.pt, selection bar 0.6")
    proc = subprocess.run([*command("ppo_runs.py"), str(folder), "--baseline", str(COMMITTED)],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "ppo_ft_s0 is not a projected run from scratch" in proc.stderr, proc.stderr
