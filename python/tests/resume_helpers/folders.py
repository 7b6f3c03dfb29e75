"""Helpers the resume tests share: a run folder's records, its checkpoints in step order and
a run dropped at a given step (a crash)."""

from __future__ import annotations

from pathlib import Path

from resume_helpers.driver import drive


def records(path: Path) -> tuple[bytes, bytes]:
    """The run's ``train.jsonl`` and ``eval.jsonl`` bytes."""
    return (path / "train.jsonl").read_bytes(), (path / "eval.jsonl").read_bytes()


def steps_of(checkpoint: Path) -> int:
    """The env steps of a checkpoint folder (``ckpt-<steps>``)."""
    return int(checkpoint.name.split("-")[1])


def checkpoints(root: Path) -> list[Path]:
    """The run's checkpoint folders, oldest first."""
    return sorted(root.glob("ckpt-*"), key=steps_of)


def stop_at(out: Path, run_id: str, agent: str, steps: int) -> Path:
    """Drives the run to ``steps`` env steps and drops it without closing it (a crash)."""
    return drive(out, run_id, agent, stop_at=steps)
