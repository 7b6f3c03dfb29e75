"""What a run folder may hold, so that the Python side removes only folders it wrote: a sweep
clears a trial's own unfinished folder, ``Run(resume="auto")`` a start torn before its
``run.json``; a folder with anything else in it, or one a live process holds the lock of, is
refused with an error naming it and what is there."""

from __future__ import annotations

import fnmatch
import os
import shutil
from pathlib import Path

LOCK = ".lock"
"""The run folder's lock file (the writing process's pid)."""

RUN_FILES = ("run.json", "train.jsonl", "eval.jsonl", "train.jsonl.xz", "train-summary.json", LOCK)
"""The files a run writes at its top level."""

RUN_PATTERNS = ("ckpt-*", ".tmp-ckpt-*", ".*.tmp-*")
"""Checkpoint folders, their temporary folders, and atomic writes' temporary files."""


def foreign_entries(root: Path) -> list[str]:
    """The names in ``root`` that no run writes (sorted)."""
    return sorted(
        e.name
        for e in root.iterdir()
        if e.name not in RUN_FILES and not any(fnmatch.fnmatch(e.name, p) for p in RUN_PATTERNS)
    )


def live_lock_holder(root: Path) -> int | None:
    """The pid in ``root/.lock`` if that process is running (``None``: no lock, or its
    process is gone, or the file is cut short)."""
    try:
        pid = int((root / LOCK).read_text().strip())
    except (OSError, ValueError):
        return None
    if pid == os.getpid():
        return pid
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return None
    except PermissionError:
        return pid  # it exists, owned by someone else
    return pid


def check_removable(root: Path) -> None:
    """Refuses to remove ``root`` unless it is a run folder nobody is writing.

    Raises:
        FileExistsError: it holds files no run writes (named) or is not a folder.
        RuntimeError: a live process holds its lock.
    """
    if not root.is_dir():
        raise FileExistsError(f"{root} is a file, not a run folder; nothing was changed")
    foreign = foreign_entries(root)
    if foreign:
        more = f" and {len(foreign) - 5} more" if len(foreign) > 5 else ""
        shown = ", ".join(foreign[:5]) + more
        raise FileExistsError(
            f"{root} holds files no run writes ({shown}); nothing was changed: move them, or "
            "give the run another id or folder"
        )
    holder = live_lock_holder(root)
    if holder is not None:
        raise RuntimeError(
            f"{root} is being written by process {holder} (lock file {LOCK}); nothing was "
            "changed: wait for it to finish or stop it"
        )


def remove_run_folder(root: Path) -> None:
    """Removes the run folder ``root`` after :func:`check_removable` allows it."""
    check_removable(root)
    shutil.rmtree(root)
