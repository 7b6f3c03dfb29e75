"""The claims' numbers cannot drift from their records: every generated table of
docs/claims.md (``scripts/claims-table --check``) and every number of README's "Results at a
glance" table is recomputed from the committed run records under docs/claims/v3/runs."""

from __future__ import annotations

import importlib.machinery
import importlib.util
import json
import re
from pathlib import Path
from types import ModuleType

ROOT = Path(__file__).resolve().parents[2]
RUNS = ROOT / "docs" / "claims" / "v3" / "runs"


def _claims_table() -> ModuleType:
    path = ROOT / "scripts" / "claims-table"
    loader = importlib.machinery.SourceFileLoader("claims_table", str(path))
    spec = importlib.util.spec_from_loader("claims_table", loader)
    assert spec is not None
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


def test_every_generated_table_of_the_claims_matches_its_records() -> None:
    ct = _claims_table()
    text = (ROOT / "docs" / "claims.md").read_text()
    assert text.count(ct.OPEN) >= 4, "docs/claims.md lost its generated tables"
    _, diffs = ct.regenerate(text, "docs/claims.md")
    assert diffs == []


def test_the_check_finds_a_changed_number() -> None:
    ct = _claims_table()
    text = (ROOT / "docs" / "claims.md").read_text()
    row = "| spp-ppo-ours-std-s1 | complete | 0.58"
    changed = text.replace(f"{row}5", f"{row}6", 1)
    assert changed != text
    _, diffs = ct.regenerate(changed, "claims.md")
    assert len(diffs) == 1 and "0.586" in diffs[0] and "0.585" in diffs[0]


def _evals(run: str, split: str) -> list[dict]:
    lines = (RUNS / run / "eval.jsonl").read_text().splitlines()
    return [e for e in map(json.loads, filter(None, lines)) if e["split"] == split]


def _numbers(cell: str) -> list[float]:
    """The leading comma-separated numbers of a cell (before any parenthesis)."""
    head = cell.split("(")[0]
    return [float(x.replace(",", "")) for x in re.findall(r"\d[\d,]*\.?\d*", head)]


def _glance_rows() -> list[list[str]]:
    text = (ROOT / "README.md").read_text()
    section = text.split("## Results at a glance", 1)[1].split("\n## ", 1)[0]
    lines = section.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("| task | regime"))
    rows = []
    for line in lines[start + 2 :]:  # the first table: the state track's
        if not line.startswith("|"):
            break
        rows.append([c.strip() for c in line.strip("|").split("|")])
    return rows


def test_the_readme_results_at_a_glance_match_the_records() -> None:
    checked = 0
    for task, regime_seeds, steps, resets, train, ood in _glance_rows():
        m = re.fullmatch(r"([\w-]+) \(s1, s2, s3\)", regime_seeds)
        if m is None:
            continue  # a summary row over several regimes
        regime = m.group(1)
        total = int(float(steps.rstrip("M")) * 1_000_000)
        first, second = ("train", "pos-ood") if task == "SPP" else ("in-domain", "novel-box")
        for i, seed in enumerate((1, 2, 3)):
            run = (
                f"spp-ppo-{regime}-s{seed}"
                if task == "SPP"
                else f"sawyer-peg-ppo-{regime}-3m-s{seed}"
            )
            for split, cell in ((first, train), (second, ood)):
                at = [e for e in _evals(run, split) if e["total_steps"] >= total][0]
                shown = _numbers(cell)[i]
                assert f"{at['success_rate']:.3f}" == f"{shown:.3f}", (run, split, cell)
                if split == first:
                    assert at["total_resets"] == _numbers(resets)[i], (run, resets)
            checked += 1
    assert checked >= 40, f"only {checked} runs checked: the table's layout changed"
