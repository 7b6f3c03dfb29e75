"""The end of a sweep: a table of every trial's final evaluation (printed and written as
``summary.md``) and ``spp-bench report``'s plots and tables for the sweep (``report/``)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from spp_bench import _native
from spp_bench.sweep.state import SweepState
from spp_bench.sweep.trial import read_evals


def _final_records(root: Path) -> list[dict[str, Any]]:
    records = read_evals(root)
    if not records:
        return []
    last = records[-1]["checkpoint"]
    return [r for r in records if r["checkpoint"] == last]


def summary_rows(state: SweepState) -> list[dict[str, Any]]:
    """One row per trial: run id, state, env steps, resets, final success per split."""
    rows = []
    for rid, trial in state.data["trials"].items():
        finals = _final_records(state.root / rid)
        row: dict[str, Any] = {
            "run": rid,
            "state": trial["state"],
            "env_steps": finals[0]["total_steps"] if finals else 0,
            "resets": finals[0]["total_resets"] if finals else 0,
        }
        for r in finals:
            row[r["split"]] = r["success_rate"]
        rows.append(row)
    return rows


def summary_markdown(rows: list[dict[str, Any]]) -> str:
    """The rows as a Markdown table (a column per split seen)."""
    splits: list[str] = []
    for r in rows:
        for k in r:
            if k not in ("run", "state", "env_steps", "resets") and k not in splits:
                splits.append(k)
    head = ["run", "state", "env steps", "resets", *(f"success {s}" for s in splits)]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        cells = [r["run"], r["state"], f"{r['env_steps']:,}", f"{r['resets']:,}"]
        cells += [f"{r[s]:.3f}" if s in r else "-" for s in splits]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def write_summary(state: SweepState, report: bool = True) -> tuple[str, Path | None]:
    """Writes ``summary.md`` and, when any run has evaluations and ``report``, the report
    (``report/index.md`` with the success-versus-resets and -steps plots). Returns the table
    and the report's index (``None`` when no report was made)."""
    table = summary_markdown(summary_rows(state))
    (state.root / "summary.md").write_text(f"# Sweep {state.data['name']}\n\n{table}")
    if not report:
        return table, None
    runs = [str(state.root / rid) for rid in state.data["trials"] if read_evals(state.root / rid)]
    if not runs:
        return table, None
    index = _native.write_report(runs, str(state.root / "report"))
    return table, Path(index)
