"""Shared fixtures: the repository's golden CLI records and the ``spp-bench`` binary."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
GOLDEN = REPO / "tests" / "golden"


@pytest.fixture
def golden() -> Path:
    """The folder of golden CLI run records (``tests/golden``)."""
    return GOLDEN


@pytest.fixture
def spp_bench_bin() -> Path:
    """The ``spp-bench`` binary: ``$SPP_BENCH_BIN``, else the one on ``PATH``. CI sets it;
    a missing binary fails the test (it is part of the parity check), never skips it."""
    path = os.environ.get("SPP_BENCH_BIN") or shutil.which("spp-bench")
    assert path, "set SPP_BENCH_BIN to the spp-bench binary (scripts/test-all does)"
    return Path(path)
