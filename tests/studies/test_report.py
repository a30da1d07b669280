"""The README's results tables are the committed results: ``report.py --check`` holds them together."""

import json
import subprocess

import pytest
from cli_scripts import ROOT, command

from studies.reporting.readme_blocks import BlockError, block_text, replace_blocks


def _check(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(command("report.py", "--check", *args), capture_output=True, text=True, timeout=600)


def test_the_readme_matches_the_committed_results():
    proc = _check()
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "generated blocks match" in proc.stdout


def test_a_number_typed_into_a_table_is_caught_and_named(tmp_path):
    readme = (ROOT / "README.md").read_text()
    body = block_text(readme)["case_full"]
    row = next(line for line in body.splitlines() if line.startswith("| nominal | pid |"))
    edited = row.replace("| nominal | pid | ", "| nominal | pid | 1", 1)  # a count typed by hand
    (tmp_path / "README.md").write_text(replace_blocks(readme, {"case_full": body.replace(row, edited)}))
    proc = _check("--readme", str(tmp_path / "README.md"), "--root", str(ROOT))
    assert proc.returncode == 1
    assert "README block 'case_full' differs" in proc.stdout and edited in proc.stdout


def test_unknown_or_missing_blocks_are_refused(tmp_path):
    readme = (ROOT / "README.md").read_text()
    (tmp_path / "README.md").write_text(readme + "\n<!-- report:nosuch -->\n| x |\n<!-- /report:nosuch -->\n")
    proc = _check("--readme", str(tmp_path / "README.md"), "--root", str(ROOT))
    assert proc.returncode == 2 and "block 'nosuch' has no generator" in proc.stderr
    assert proc.stderr.count("\n") == 1


def test_block_markers():
    text = "a\n<!-- report:t -->\nold\n<!-- /report:t -->\nb\n"
    assert block_text(text) == {"t": "old\n"}
    assert replace_blocks(text, {"t": "new\nrows\n"}) == "a\n<!-- report:t -->\nnew\nrows\n<!-- /report:t -->\nb\n"
    with pytest.raises(BlockError, match="no closing"):
        block_text("<!-- report:t -->\nx\n")
    with pytest.raises(BlockError, match="appears twice"):
        block_text(text + text)


def test_the_bold_shipped_row_is_the_run_that_made_the_shipped_weights():
    """The card's own command names the run folder that produced the weights; the README's bold row
    must be that run (a hand-typed seed once labelled seed 0 while seed 2's weights shipped)."""
    from studies.reporting.ppo_tables import shipped_recipe, shipped_run
    from studies.reporting.sections import CARD

    card = ROOT / CARD
    run = shipped_run(card)
    assert f"--out runs/{run} " in json.loads(card.read_text())["training"]["command"]
    seed = run.rsplit("_s", 1)[1]
    assert f"| **{shipped_recipe(card)} seed {seed} (shipped)** |" in (ROOT / "README.md").read_text()


def test_an_ablation_over_distributions_corrects_over_every_row():
    """Two distributions in one table: Holm runs over all their controllers' McNemar tests, so no
    row's p is below the same row's in a table of its distribution alone."""
    from studies.reporting.case_tables import ablation_table, ablations_table

    variant, default = ROOT / "results/ablations/full_flowchart/nominal", ROOT / "results/full/nominal"

    def rows(text: str) -> list[list[str]]:
        return [[c.strip() for c in line.strip("|").split("|")] for line in text.splitlines()[2:] if line]

    alone = rows(ablation_table(variant, default, "flowchart"))
    both = rows(ablations_table({"a": (variant, default), "b": (variant, default)}, "flowchart"))
    assert [r[1:-1] for r in both] == [r[:-1] for r in alone] * 2  # same counts, a distribution column
    assert [r[0] for r in both] == ["a"] * len(alone) + ["b"] * len(alone)
    def p(cell: str) -> float:
        return 0.0 if cell == "<0.001" else float(cell)

    assert all(p(joint[-1]) >= p(single[-1]) for single, joint in zip(alone * 2, both, strict=True))
    assert any(p(joint[-1]) > p(single[-1]) for single, joint in zip(alone * 2, both, strict=True))
