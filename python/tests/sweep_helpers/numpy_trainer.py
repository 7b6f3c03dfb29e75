"""A Python trainer for sweep tests: a seeded random policy (numpy, no torch) that "trains"
by stepping until the run is done. ``agent_options.crash_at_step`` with ``marker`` makes its
first attempt crash there (a killed trial); the retry finds the marker and runs through.
``agent_options.resumable = "1"`` gives the run the trainer's ``save``/``load`` (its RNG state),
so the retry continues from the newest checkpoint instead of starting over."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from spp_bench.checkpoint import numpy_rng_io
from spp_bench.sweep import Trial


def train(trial: Trial) -> None:
    """Trains ``trial``'s point with a random policy drawn from a stream seeded by the run."""
    options = trial.agent_options
    crash_at = int(options.get("crash_at_step", 0))
    marker = Path(options["marker"]) if "marker" in options else None
    envs = trial.make_envs()
    rng = np.random.default_rng(trial.seed)
    io = {}
    if options.get("resumable") == "1":
        save, load = numpy_rng_io({"actions": rng})
        io = {"save": save, "load": load}
    run = trial.make_run(envs, "numpy-random", agent_params={"kind": "random"}, **io)
    run.reset(seed=trial.seed)
    n = int(envs.single_action_space.n)

    def policy(obs, seeds, first):
        return np.array([np.random.default_rng(int(s)).integers(n) for s in seeds])

    while not run.done:
        envs.step(rng.integers(n, size=envs.num_envs))
        run.after_step(policy)
        if crash_at and marker is not None and run.total_steps >= crash_at:
            if not marker.exists():
                marker.write_text("crashed once")
                raise RuntimeError(f"test crash at {run.total_steps} steps")
