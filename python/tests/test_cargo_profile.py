"""The generated crate lists of .cargo/config.toml (the crates only the rerun SDK pulls in, and
the build-time-only crates, both built unoptimised in the dev/test profile) match the dependency
tree: a new dependency that belongs in one fails this test until ``scripts/cargo-profile-lists``
is run (a missing name would cost build time silently, a stale one test speed)."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def test_the_generated_crate_lists_are_current() -> None:
    if shutil.which("cargo") is None:
        pytest.skip("no cargo on PATH")
    done = subprocess.run(
        [str(REPO / "scripts" / "cargo-profile-lists"), "--check"],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stdout + done.stderr
