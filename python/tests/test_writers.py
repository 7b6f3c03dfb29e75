"""The Python side removes or replaces only what it wrote: a ``Run`` next to a user's file,
over a file, or over a start another live process holds; a sweep over a folder of other
files; a sweep trial's clean-up of its own unfinished folder. Each refusal names the path and
leaves the user's files as they were."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import pytest

import spp_bench
from spp_bench import _folders, sweep


def _run(out: Path, run_id: str = "r", resume: bool | str = False) -> spp_bench.Run:
    envs = gym.make_vec("spp_bench/Line-v1", num_envs=2)
    return spp_bench.Run(out, envs, "x", ["far"], 200, 400, run_id=run_id, resume=resume)


def test_a_run_refuses_a_folder_with_a_user_file_and_a_file(tmp_path: Path) -> None:
    (tmp_path / "r").mkdir()
    (tmp_path / "r" / "thesis.tex").write_text("mine")
    for resume in (False, "auto"):
        with pytest.raises(ValueError, match="thesis.tex"):
            _run(tmp_path, resume=resume).reset(seed=0)
    assert (tmp_path / "r" / "thesis.tex").read_text() == "mine"
    afile = tmp_path / "afile"
    afile.write_text("mine")
    with pytest.raises(OSError, match="afile"):
        _run(afile).reset(seed=0)
    assert afile.read_text() == "mine"


def test_a_torn_start_held_by_a_live_process_is_not_removed(tmp_path: Path) -> None:
    root = tmp_path / "r"
    root.mkdir()
    holder = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        (root / ".lock").write_text(str(holder.pid))
        (root / "train.jsonl").write_text("")
        with pytest.raises(ValueError, match="no run.json"):
            _run(tmp_path, resume="auto").reset(seed=0)
        assert (root / ".lock").read_text() == str(holder.pid)
        with pytest.raises(RuntimeError, match=f"process {holder.pid}"):
            _folders.remove_run_folder(root)
    finally:
        holder.kill()
        holder.wait()
    # once its process is gone, the torn start is cleared and the run starts there
    run = _run(tmp_path, resume="auto")
    run.reset(seed=0)
    assert run.path == root
    run.env.close()


def test_a_run_folder_with_foreign_files_is_never_removed(tmp_path: Path) -> None:
    root = tmp_path / "r"
    (root / "ckpt-200").mkdir(parents=True)
    (root / "run.json").write_text("{}")
    (root / "notes.txt").write_text("mine")
    with pytest.raises(FileExistsError, match="notes.txt"):
        _folders.remove_run_folder(root)
    assert (root / "notes.txt").read_text() == "mine"
    (root / "notes.txt").unlink()
    _folders.remove_run_folder(root)
    assert not root.exists()


def test_a_sweep_refuses_a_folder_of_other_files_and_a_file(tmp_path: Path) -> None:
    grid = sweep.expand(
        {"task": "line", "splits": ["far"], "regime": "episodic", "agent": "random"}
    )
    mine = tmp_path / "mydocs"
    mine.mkdir()
    (mine / "thesis.tex").write_text("mine")
    with pytest.raises(sweep.GridError, match="thesis.tex"):
        sweep.prepare(grid, mine, resume=False)
    assert sorted(p.name for p in mine.iterdir()) == ["thesis.tex"]
    afile = tmp_path / "afile"
    afile.write_text("mine")
    with pytest.raises(sweep.GridError, match="is a file"):
        sweep.prepare(grid, afile, resume=False)
    assert afile.read_text() == "mine"
    # A new sweep records Ray's version: the rest needs ray[tune].
    pytest.importorskip(
        "ray", reason="a new sweep records ray's version (pip install spp_bench[sweep])"
    )
    state = sweep.prepare(grid, tmp_path / "new", resume=False)
    assert (tmp_path / "new" / "sweep.json").exists() and state is not None
    sweep.prepare(grid, tmp_path / "new", resume=False)  # its own folder: re-opened
