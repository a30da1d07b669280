"""Regression: each built-in controller's metrics on a fixed-seed study match the stored goldens."""

import json
import math

import pytest
from golden_study import GOLDEN_FILE, SPEC, TOLERANCES, golden_metrics

from controllers.registry import BENCHMARK

GOLDENS = json.loads(GOLDEN_FILE.read_text())


def _mismatches(got: list[dict], want: list[dict]) -> list[str]:
    out = []
    for g, w in zip(got, want, strict=True):
        if g["termination"] != w["termination"]:
            out.append(f"episode {w['episode']}: termination {g['termination']} != {w['termination']}")
        for metric, (atol, rtol) in TOLERANCES.items():
            a, b = g[metric], w[metric]
            if math.isnan(a) and math.isnan(b):
                continue
            if not abs(a - b) <= atol + rtol * abs(b):
                out.append(f"episode {w['episode']}: {metric} {a:.4g} vs golden {b:.4g}")
    return out


def test_goldens_cover_every_builtin_with_the_current_spec():
    assert GOLDENS["spec"] == SPEC
    assert set(GOLDENS["controllers"]) == set(BENCHMARK)


@pytest.mark.parametrize("name", sorted(BENCHMARK))
def test_metrics_match_goldens(name):
    problems = _mismatches(golden_metrics(name), GOLDENS["controllers"][name])
    assert not problems, "; ".join(problems) + " (refresh: python tests/goldens/golden_study.py)"


def test_tolerances_catch_a_30_percent_gain_change():
    from controllers.pid import PidConfig

    changed = golden_metrics("pid", {"k_psi": PidConfig().k_psi * 1.3})
    assert _mismatches(changed, GOLDENS["controllers"]["pid"])
