"""A sweep on a two-node Ray cluster on this machine (``ray.cluster_utils.Cluster``: a head
and a worker node of one CPU each): trials spread over both nodes, the run folders land in
the shared sweep directory, and they equal the same sweep on a single local Ray."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

ray = pytest.importorskip("ray", reason="the sweep tests need ray[tune] (scripts/python-venv)")

# pytest-xdist (scripts/test-all runs `-n auto --dist loadgroup`): every test that starts a Ray
# cluster runs on one worker, one after another, never two clusters at once.
pytestmark = pytest.mark.xdist_group("ray")

from ray.cluster_utils import Cluster  # noqa: E402

from spp_bench import sweep  # noqa: E402

GRID = {
    "name": "cluster-test",
    "task": "line",
    "splits": ["train"],
    "agent": "random",
    "regime": "ours-std",
    "seed": [1, 2],
    "train_steps": 2000,
    "eval_every": 1000,
    "episodes": 6,
}


def test_a_sweep_runs_on_two_nodes_joined_by_address(tmp_path: Path) -> None:
    cluster = Cluster(
        initialize_head=True, head_node_args={"num_cpus": 1, "include_dashboard": False}
    )
    cluster.add_node(num_cpus=1)
    cluster.wait_for_nodes()
    try:
        grid = sweep.expand(GRID)
        result = sweep.run_sweep(grid, tmp_path / "sweep", address=cluster.address, printer=None)
        assert result.ok, result.trials
        assert not ray.is_initialized(), "run_sweep leaves the cluster connection it opened"
        nodes = {t["node_id"] for t in result.trials.values()}
        assert len(nodes) == 2, f"both trials ran on one node: {nodes}"
        for p in grid.points:
            run = json.loads((tmp_path / "sweep" / p.run_id / "run.json").read_text())
            assert run["status"] == "complete"
    finally:
        cluster.shutdown()
    # The same grid on one local Ray writes the same records.
    local = sweep.run_sweep(sweep.expand(GRID), tmp_path / "local", num_cpus=2, printer=None)
    assert local.ok
    for p in grid.points:
        for name in ("train.jsonl", "eval.jsonl"):
            a = (tmp_path / "sweep" / p.run_id / name).read_bytes()
            assert a == (tmp_path / "local" / p.run_id / name).read_bytes()
