"""The generated tables of README.md and the docs pages are the committed results: ``report.py --check``
holds them together, across every file that carries a block."""

import json
import subprocess
from pathlib import Path

import pytest
from cli_scripts import ROOT, command

from studies.reporting.experiments import experiments
from studies.reporting.readme_blocks import BlockError, block_text, replace_blocks
from studies.reporting.sections import sections

SECTIONS = sections(ROOT)


def _check(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(command("report.py", "--check", *args), capture_output=True, text=True, timeout=600)


def _block(name: str, body: str) -> str:
    return f"<!-- report:{name} -->\n{body}<!-- /report:{name} -->\n"


@pytest.fixture(scope="module")
def fresh() -> dict[str, str]:
    return {name: make(ROOT) for name, make in SECTIONS.items()}


@pytest.fixture()
def pages(tmp_path, fresh) -> Path:
    """A README with the headline and the first half of the blocks, a nested docs page with the rest."""
    names = list(fresh)
    half = names[: len(names) // 2]
    readme = "# x\n\n" + "".join(_block(n, fresh[n]) + "\nprose\n" for n in half)
    (tmp_path / "README.md").write_text(readme)
    (tmp_path / "docs" / "results").mkdir(parents=True)
    (tmp_path / "docs" / "index.md").write_text("# no blocks here\n")
    page = "# results\n\n" + "".join(_block(n, fresh[n]) for n in names[len(half):])
    (tmp_path / "docs" / "results" / "page.md").write_text(page)
    return tmp_path


def test_the_repository_pages_match_the_committed_results():
    proc = _check()
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "generated blocks match" in proc.stdout


def test_blocks_spread_over_the_readme_and_a_docs_page_are_checked_together(pages):
    proc = _check("--pages", str(pages), "--root", str(ROOT))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert f"3 files, {len(SECTIONS)} generated blocks match" in proc.stdout


def test_a_number_typed_into_a_docs_page_is_caught_and_the_file_and_block_named(pages, fresh):
    page = pages / "docs" / "results" / "page.md"
    text = page.read_text()
    name = next(n for n in block_text(text) if "| pid |" in fresh[n])
    row = next(line for line in fresh[name].splitlines() if "| pid |" in line)
    edited = row.replace("| pid | ", "| pid | 1", 1)  # a count typed by hand
    page.write_text(replace_blocks(text, {name: fresh[name].replace(row, edited)}))
    proc = _check("--pages", str(pages), "--root", str(ROOT))
    assert proc.returncode == 1
    assert f"docs/results/page.md: block {name!r} differs" in proc.stdout and edited in proc.stdout


def test_rewriting_restores_only_the_file_that_differs(pages, fresh):
    page, readme = pages / "docs" / "results" / "page.md", pages / "README.md"
    text, before = page.read_text(), readme.read_text()
    name = next(iter(block_text(text)))
    page.write_text(replace_blocks(text, {name: "| stale |\n"}))
    proc = subprocess.run(command("report.py", "--pages", str(pages), "--root", str(ROOT), "--no-figures"),
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    assert page.read_text() == text and readme.read_text() == before
    assert "docs/results/page.md: 1 of" in proc.stdout and "README.md:" not in proc.stdout


def test_an_unknown_block_names_its_file_and_a_block_in_no_file_is_refused(pages):
    page = pages / "docs" / "results" / "page.md"
    text = page.read_text()
    page.write_text(text + _block("nosuch", "| x |\n"))
    proc = _check("--pages", str(pages), "--root", str(ROOT))
    assert proc.returncode == 2 and "page.md: block 'nosuch' has no generator" in proc.stderr
    assert proc.stderr.count("\n") == 1
    gone = next(iter(block_text(text)))
    spans = text.split(f"<!-- report:{gone} -->")
    page.write_text(spans[0] + spans[1].split(f"<!-- /report:{gone} -->\n", 1)[1])
    proc = _check("--pages", str(pages), "--root", str(ROOT))
    assert proc.returncode == 2 and f"no file holds the block {gone!r}" in proc.stderr


def test_block_markers():
    text = "a\n<!-- report:t -->\nold\n<!-- /report:t -->\nb\n"
    assert block_text(text) == {"t": "old\n"}
    assert replace_blocks(text, {"t": "new\nrows\n"}) == "a\n<!-- report:t -->\nnew\nrows\n<!-- /report:t -->\nb\n"
    with pytest.raises(BlockError, match="no closing"):
        block_text("<!-- report:t -->\nx\n")
    with pytest.raises(BlockError, match="appears twice"):
        block_text(text + text)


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


def test_every_experiment_file_has_its_fields_and_one_row_in_the_experiments_block(fresh):
    found = experiments(ROOT)
    assert len(found) == len(fresh["experiments"].splitlines()) - 2
    for e in found:
        assert f"| {e['name']} | {e['kind']} |" in fresh["experiments"]


def test_the_experiment_that_made_the_shipped_weights_is_the_card_s_run():
    """The shipped card's command names the run folder that produced the weights; exactly one experiment
    file claims the shipped policy, and it is that run's experiment and seed."""
    from controllers.ppo import SHIPPED_POLICY

    command_line = json.loads(SHIPPED_POLICY.with_suffix(".json").read_text())["training"]["command"]
    claims = [e for e in experiments(ROOT) if "shipped_policy" in e["result"]]
    assert len(claims) == 1
    e = claims[0]
    seed = e["result"]["shipped_policy"]["seed"]
    assert f"--out runs/{e['name']}_s{seed} " in command_line
    assert e["result"]["shipped_policy"]["path"] == "controllers.ppo.SHIPPED_POLICY"


def test_a_cut_short_results_file_is_named_with_its_position(tmp_path):
    from studies.harness.results_files import ResultsFileError
    from studies.reporting.sources import read_json

    path = tmp_path / "summary.json"
    path.write_text('{"pid": {"kept": ')
    with pytest.raises(ResultsFileError, match=r"summary\.json is not valid JSON at line 1, column 18 \(the file is "
                                               r"cut short\)"):
        read_json(path)


def test_the_reference_table_pairs_each_controller_with_the_reference_seed_by_seed():
    """Its counts are the study's own: a controller's kept = the reference's - reference only + controller
    only, on every seed both flew; a study without the reference is named, not read as zero."""
    from studies.reporting.case_tables import reference_table
    from studies.reporting.sources import SourceError, study_summary

    folder = ROOT / "results/projected/nominal"
    summary = study_summary(folder)["controllers"]
    lines = reference_table({"nominal": folder}).splitlines()[2:]
    rows = [[c.strip() for c in line.strip("|").split("|")] for line in lines]
    assert [r[1] for r in rows] == [n for n in summary if n != "oracle"]
    for _, name, kept, ref, only, p in rows:
        (k, n), (rk, rn) = map(int, kept.split("/")), map(int, ref.split("/"))
        ref_only, ctl_only = map(int, only.split(" / "))
        assert n == rn == summary[name]["episodes"] and k == summary[name]["kept_to_end"]["count"]
        assert k == rk - ref_only + ctl_only and (p == "<0.001" or 0.0 <= float(p) <= 1.0)
    with pytest.raises(SourceError, match="results/full/nominal: the reference 'oracle' was not flown"):
        reference_table({"nominal": ROOT / "results/full/nominal"})
