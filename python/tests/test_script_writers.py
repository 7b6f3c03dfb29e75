"""The scripts that write a user-given path leave the user's files alone: ``speed-table``
refuses a folder or a file it did not write (before it measures anything), ``unpack-log``
never overwrites a log and leaves no temporary file when unpacking fails."""

from __future__ import annotations

import lzma
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _script(
    name: str, *args: str, env: dict[str, str] | None = None
) -> subprocess.CompletedProcess[str]:
    full = {**os.environ, "PYTHON": sys.executable, **(env or {})}
    return subprocess.run(
        [str(ROOT / "scripts" / name), *args], capture_output=True, text=True, env=full, timeout=60
    )


def test_speed_table_refuses_a_folder_and_a_file_it_did_not_write(tmp_path: Path) -> None:
    notes = tmp_path / "notes.txt"
    notes.write_text("mine")
    for out, words in ((tmp_path, "is a folder"), (notes, "not a table this script wrote")):
        done = _script("speed-table", str(out), env={"SPP_BENCH_BIN": "/nonexistent"})
        assert done.returncode == 2 and words in done.stderr, done.stderr
    assert notes.read_text() == "mine"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]


def test_unpack_log_keeps_a_log_and_leaves_no_temporary_file(tmp_path: Path) -> None:
    run = tmp_path / "run"
    run.mkdir()
    (run / "train.jsonl.xz").write_bytes(lzma.compress(b'{"phase": 0}\n'))
    assert _script("unpack-log", str(run)).returncode == 0
    assert (run / "train.jsonl").read_bytes() == b'{"phase": 0}\n'
    (run / "train.jsonl").write_text("the user's log")
    assert _script("unpack-log", str(run)).returncode == 0
    assert (run / "train.jsonl").read_text() == "the user's log", "a log is never overwritten"
    (run / "train.jsonl").unlink()
    (run / "train.jsonl.xz").write_bytes(b"not xz")
    assert _script("unpack-log", str(run)).returncode != 0
    assert sorted(p.name for p in run.iterdir()) == ["train.jsonl.xz"], "a temporary file was left"
