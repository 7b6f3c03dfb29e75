"""``sweep.json``: the grid of a sweep directory, the versions that ran it and each trial's
state, rewritten atomically (temp file, then rename) whenever a trial changes state."""

from __future__ import annotations

import json
import os
import tempfile
import time
from pathlib import Path
from typing import Any

from spp_bench.sweep.grid import Grid, GridError, Point

SWEEP_FILE = "sweep.json"
SCHEMA_VERSION = 1


def write_json_atomic(path: Path, value: Any) -> None:
    """Writes ``value`` as JSON to ``path`` through a temporary file and a rename."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.tmp-")
    try:
        with os.fdopen(fd, "w") as f:
            json.dump(value, f, indent=2, sort_keys=True)
            f.write("\n")
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


class SweepState:
    """The contents of ``sweep.json`` and the updates a running sweep makes to it."""

    def __init__(self, root: Path, data: dict[str, Any]) -> None:
        self.root, self.data = root, data

    @staticmethod
    def create(root: Path, grid: Grid, versions: dict[str, str]) -> SweepState:
        """A new sweep directory's state (every trial pending)."""
        data = {
            "schema_version": SCHEMA_VERSION,
            "name": grid.name,
            "grid": grid.spec,
            "grid_base": str(grid.base),
            "fingerprint": grid.fingerprint(),
            "versions": versions,
            "created_at": int(time.time()),
            "trials": {
                p.run_id: {"point": p.to_json(), "state": "PENDING", "attempts": 0}
                for p in grid.points
            },
        }
        state = SweepState(root, data)
        state.save()
        return state

    @staticmethod
    def load(root: Path) -> SweepState:
        """The state of an existing sweep directory.

        Raises:
            GridError: no ``sweep.json`` there, or one this version cannot read.
        """
        path = root / SWEEP_FILE
        try:
            data = json.loads(path.read_text())
        except FileNotFoundError as e:
            raise GridError(f"{root}: not a sweep directory (no {SWEEP_FILE})") from e
        except json.JSONDecodeError as e:
            raise GridError(f"{path}: malformed: {e}") from e
        if data.get("schema_version") != SCHEMA_VERSION:
            raise GridError(
                f"{path}: schema version {data.get('schema_version')!r}; this spp_bench reads "
                f"{SCHEMA_VERSION}"
            )
        return SweepState(root, data)

    def check_same_grid(self, grid: Grid) -> None:
        """Refuses to continue this sweep with another grid.

        Raises:
            GridError: the grids' points differ.
        """
        if self.data["fingerprint"] != grid.fingerprint():
            raise GridError(
                f"{self.root} holds the sweep {self.data['name']!r} of another grid "
                f"(fingerprint {self.data['fingerprint']}, this grid {grid.fingerprint()}); "
                "give a new --out, or --resume it with its own grid"
            )

    def points(self) -> list[Point]:
        """The grid points, in grid order."""
        return [Point.from_json(t["point"]) for t in self.data["trials"].values()]

    def update(self, run_id: str, **fields: Any) -> None:
        """Sets fields of one trial's entry and saves."""
        entry = self.data["trials"][run_id]
        entry.update(fields)
        self.save()

    def save(self) -> None:
        """Writes ``sweep.json``."""
        self.root.mkdir(parents=True, exist_ok=True)
        write_json_atomic(self.root / SWEEP_FILE, self.data)
