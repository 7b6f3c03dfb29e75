"""Python-driven runs survive: a run stopped at any moment (kill -9, an exception, Ctrl-C)
continues from its newest checkpoint and writes the records of a run never stopped, byte for
byte; a resume with other settings, a damaged checkpoint, a failing ``save`` and a second
writer are handled as the CLI handles them."""

from __future__ import annotations

import _thread
import json
import os
import random
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from resume_helpers import driver
from resume_helpers.driver import drive
from resume_helpers.folders import checkpoints as _checkpoints
from resume_helpers.folders import records as _records
from resume_helpers.folders import steps_of as _steps
from resume_helpers.folders import stop_at as _stop_at

import spp_bench

AGENTS = ["rust-random", "numpy"]
DRIVER = Path(driver.__file__)


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> dict[str, tuple[bytes, bytes]]:
    """Each agent's records from a run never stopped."""
    out = tmp_path_factory.mktemp("reference")
    return {a: _records(drive(out, f"ref-{a}", a, resume=False)) for a in AGENTS}


@pytest.mark.parametrize("agent", AGENTS)
def test_a_run_stopped_between_checkpoints_resumes_to_the_same_bytes(
    tmp_path: Path, reference: dict[str, tuple[bytes, bytes]], agent: str
) -> None:
    path = _stop_at(tmp_path, "r", agent, 9_300)
    assert 8_000 <= _steps(_checkpoints(path)[-1]) < 9_300  # stopped between checkpoints
    done = drive(tmp_path, "r", agent)
    assert _records(done) == reference[agent]
    record = json.loads((done / "run.json").read_text())
    assert record["status"] == "complete" and len(record["command_lines"]) == 2


def test_resume_true_continues_and_reports_where(tmp_path: Path) -> None:
    newest = _checkpoints(_stop_at(tmp_path, "r", "rust-random", 5_000))[-1]
    envs = driver.make_envs()
    run = driver.make_run(
        tmp_path,
        envs,
        "rust-random",
        run_id="r",
        resume=True,
    )
    obs, info = run.reset()
    assert run.resumed_at_step == info["resumed_at_step"] == _steps(newest) >= 4_000
    assert info["checkpoint"] == str(newest)
    assert envs.total_steps == _steps(newest) and envs.seed == driver.SEED
    assert obs["proprio"].shape == (driver.NUM_ENVS, 1)
    assert len(run.evaluations) == 2 * len(driver.SPLITS)
    envs.close()


def _child_env() -> dict[str, str]:
    """The environment of a driver process: this one's, with spp_bench importable."""
    package = str(Path(spp_bench.__file__).resolve().parent.parent)
    path = os.environ.get("PYTHONPATH")
    return dict(os.environ, PYTHONPATH=package if not path else f"{package}{os.pathsep}{path}")


# Long enough that 20 kills land before the run ends, with room for a fast machine: at 400k
# steps the Rust random agent's run once completed after 17 kills on a quiet machine (its
# actions step at 37k-50k env steps/s, the NumPy agent at 16k-25k). On a faster machine the
# run is made longer (:func:`_kill_run_steps`).
KILL_RUN_STEPS = {"rust-random": 800_000, "numpy": 480_000}
# The most stepping 20 lives of at most 1.2 s each can do, with a margin: a run that needs
# this many seconds of stepping outlasts every kill whatever the machine's speed.
KILL_RUN_SECONDS = 30.0


def _kill_run_steps(tmp: Path, agent: str) -> int:
    """The kill test's run length: :data:`KILL_RUN_STEPS`, or more where this machine steps
    ``agent``'s run fast enough to finish it within 20 kills (measured on a short run)."""
    probe = 20_000
    start = time.perf_counter()
    drive(tmp, f"probe-{agent}", agent, resume=False, train_steps=probe)
    rate = probe / (time.perf_counter() - start)
    needed = int(rate * KILL_RUN_SECONDS)
    every = driver.EVAL_EVERY
    return max(KILL_RUN_STEPS[agent], (needed + every - 1) // every * every)


def _kill_loop(out: Path, run_id: str, agent: str, kills: int, seed: int, steps: int) -> int:
    """Starts the driver script (a run of ``steps``) again and again, killing it (SIGKILL)
    after a random delay (import, reset, stepping, evaluating or checkpointing), until
    ``kills`` kills have landed or the run completed; returns how many landed."""
    rng = random.Random(seed)
    env = _child_env()
    landed = 0
    command = [sys.executable, str(DRIVER), str(out), run_id, agent, str(steps)]
    while landed < kills:
        proc = subprocess.Popen(command, env=env, stderr=subprocess.PIPE)
        time.sleep(rng.uniform(0.3, 1.2))
        if proc.poll() is None:
            proc.send_signal(signal.SIGKILL)
            landed += 1
        _, err = proc.communicate()
        if proc.returncode == 0:
            break  # the run completed between kills
        assert proc.returncode == -signal.SIGKILL, err.decode()
    return landed


@pytest.mark.parametrize("agent", AGENTS)
def test_twenty_kill_9s_at_random_moments_leave_the_records_of_an_unbroken_run(
    tmp_path: Path, agent: str
) -> None:
    steps = _kill_run_steps(tmp_path, agent)
    landed = _kill_loop(tmp_path, "k", agent, kills=20, seed=11 + AGENTS.index(agent), steps=steps)
    assert landed == 20, f"only {landed} kills landed before the run of {steps} steps completed"
    record = json.loads((tmp_path / "k" / "run.json").read_text())
    assert record["status"] == "running" and len(record["command_lines"]) > 1
    done = drive(tmp_path, "k", agent, train_steps=steps)
    unbroken = drive(tmp_path, "unbroken", agent, resume=False, train_steps=steps)
    assert _records(done) == _records(unbroken)


def test_ctrl_c_at_random_moments_leaves_a_resumable_folder(
    tmp_path: Path, reference: dict[str, tuple[bytes, bytes]]
) -> None:
    # Ctrl-C as a plain interpreter takes it: pytest-xdist's workers ignore SIGINT (their
    # controller handles it), and `interrupt_main` does nothing while SIGINT is ignored.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        interrupted = _interrupt_runs(tmp_path)
    finally:
        signal.signal(signal.SIGINT, previous)
    assert interrupted >= 1
    record = tmp_path / "c" / "run.json"
    complete = record.exists() and json.loads(record.read_text())["status"] == "complete"
    done = tmp_path / "c" if complete else drive(tmp_path, "c", "numpy")
    assert _records(done) == reference["numpy"]


def _interrupt_runs(tmp_path: Path) -> int:
    """Interrupts the run at random moments until one completes; returns how many were cut."""
    rng = random.Random(3)
    interrupted = 0
    # Early moments (within the first tenth of a second: the start, the reset, the first
    # checkpoints): a fast machine finishes the whole 40k-step run in well under half a second.
    record = tmp_path / "c" / "run.json"
    for _ in range(6):
        if record.exists() and json.loads(record.read_text())["status"] == "complete":
            break  # an interrupt that came just after the run completed
        timer = threading.Timer(rng.uniform(0.005, 0.1), _thread.interrupt_main)
        timer.start()
        try:
            drive(tmp_path, "c", "numpy")
            timer.cancel()
            break
        except KeyboardInterrupt:
            interrupted += 1
        finally:
            timer.join()
    return interrupted


@pytest.mark.parametrize(
    ("field", "change"),
    [
        ("regime", {"regime": "periodic-1k"}),
        ("seed", {"seed": 6}),
        ("num_envs", {"num_envs": 2}),
        ("agent_name", {"agent_name": "other"}),
        ("train_steps", {"train_steps": 50_000}),
        ("obs_mode", {"obs_mode": "rgb"}),
    ],
)
def test_a_resume_with_other_settings_is_refused_naming_the_field(
    tmp_path: Path, field: str, change: dict
) -> None:
    _stop_at(tmp_path, "m", "rust-random", 3_000)
    before = _records(tmp_path / "m")
    envs = spp_bench.VectorEnv(
        "line",
        change.get("num_envs", driver.NUM_ENVS),
        regime=change.get("regime", "ours-std"),
        obs_mode=change.get("obs_mode", "state"),
        seed=driver.SEED,
    )
    run = driver.make_run(
        tmp_path,
        envs,
        change.get("agent_name", "rust-random"),
        train_steps=change.get("train_steps", driver.TRAIN_STEPS),
        run_id="m",
        resume=True,
    )
    with pytest.raises(ValueError, match=f"`{field}`"):
        run.reset(seed=change.get("seed", driver.SEED))
    envs.close()
    assert _records(tmp_path / "m") == before


def test_a_damaged_checkpoint_is_passed_over(
    tmp_path: Path, reference: dict[str, tuple[bytes, bytes]]
) -> None:
    path = _stop_at(tmp_path, "d", "numpy", 7_000)
    newest = _checkpoints(path)[-1]
    (newest / "agent" / "numpy_agent.json").write_text("{}")
    with pytest.warns(UserWarning, match="damaged checkpoint"):
        done = drive(tmp_path, "d", "numpy")
    assert _records(done) == reference["numpy"]


def test_a_save_that_raises_leaves_the_previous_checkpoint_whole(
    tmp_path: Path, reference: dict[str, tuple[bytes, bytes]]
) -> None:
    class Boom(Exception):
        pass

    calls = []

    def save(folder: str) -> None:
        calls.append(folder)
        if len(calls) == 2:
            raise Boom("disk full")
        (Path(folder) / "numpy_agent.json").write_text("{}")

    envs = driver.make_envs()
    run = driver.make_run(
        tmp_path,
        envs,
        "numpy",
        run_id="s",
        save=save,
    )
    run.reset(seed=driver.SEED)
    with pytest.raises(Boom, match="disk full"):
        while not run.done:
            envs.step(envs.sample_agent_actions())
            run.after_step("random")
    envs.close()
    (kept,) = _checkpoints(tmp_path / "s")  # the first; the second's save raised
    # The sealed checkpoint is intact: a resume with a loader starts from it.
    seen = []
    envs = driver.make_envs()
    run = driver.make_run(
        tmp_path,
        envs,
        "numpy",
        run_id="s",
        load=seen.append,
        resume=True,
    )
    run.reset()
    assert run.resumed_at_step == _steps(kept) and seen == [str(kept / "agent")]
    envs.close()


def test_a_checkpoint_with_an_agent_part_needs_load(tmp_path: Path) -> None:
    _stop_at(tmp_path, "a", "numpy", 3_000)
    envs = driver.make_envs()
    run = driver.make_run(
        tmp_path,
        envs,
        "numpy",
        run_id="a",
        resume=True,
    )
    with pytest.raises(ValueError, match="give `load`"):
        run.reset()
    envs.close()


def test_a_second_writer_of_one_run_folder_is_refused(tmp_path: Path) -> None:
    first = driver.make_envs()
    run = driver.make_run(
        tmp_path,
        first,
        "rust-random",
        run_id="w",
    )
    run.reset(seed=driver.SEED)
    for _ in range(600):
        first.step(first.sample_agent_actions())
        run.after_step("random")
    # Another process: refused while this one holds the folder.
    env = _child_env()
    other = subprocess.run(
        [sys.executable, str(DRIVER), str(tmp_path), "w", "rust-random"],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert other.returncode != 0
    assert str(os.getpid()) in other.stderr, other.stderr
    # A second env in this process: refused too.
    second = driver.make_envs()
    again = driver.make_run(
        tmp_path,
        second,
        "rust-random",
        run_id="w",
        resume=True,
    )
    with pytest.raises(Exception, match=str(os.getpid())):
        again.reset()
    second.close()
    first.close()


def test_a_run_last_written_by_another_build_needs_allow_commit_change(
    tmp_path: Path, reference: dict[str, tuple[bytes, bytes]]
) -> None:
    path = _stop_at(tmp_path, "g", "rust-random", 3_000)
    record = json.loads((path / "run.json").read_text())
    record["commits"][-1] = "0" * 40
    (path / "run.json").write_text(json.dumps(record))
    with pytest.raises(ValueError, match="allow_commit_change=True"):
        drive(tmp_path, "g", "rust-random")
    done = drive(tmp_path, "g", "rust-random", allow_commit_change=True)
    assert _records(done) == reference["rust-random"]
    commits = json.loads((done / "run.json").read_text())["commits"]
    assert commits[0] == "0" * 40 and len(commits) == 2
