"""``python -m spp_bench.bench``: env steps per second of a Python ``VectorEnv`` loop.

The loop is what a Python agent pays for: a numpy random policy, ``VectorEnv.step`` (Rust
steps and renders with the GIL released, observations come back as numpy arrays) and
Gymnasium's info dict. Compare with ``spp-bench bench harness`` on the same machine in the
same minutes (the Rust random agent, no Python).
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np

from spp_bench.vector import VectorEnv


def measure(
    task: str,
    num_envs: int,
    obs_mode: str,
    steps: int,
    threads: int,
    regime: str,
    autoreset: str,
    options: dict[str, str] | None = None,
) -> float:
    """Env steps per second over ``steps`` env steps (after one warm-up lockstep);
    ``options`` are task options (``{"camera_px": "64"}``)."""
    envs = VectorEnv(
        task,
        num_envs,
        obs_mode=obs_mode,
        threads=threads,
        regime=regime,
        autoreset_mode=autoreset,
        options=options,
    )
    rng = np.random.default_rng(0)
    space = envs.single_action_space
    n = getattr(space, "n", None)
    nvec = getattr(space, "nvec", None)

    def actions() -> np.ndarray:
        if n is not None:
            return rng.integers(0, int(n), size=num_envs)
        return rng.integers(0, nvec, size=(num_envs, len(nvec)))

    envs.reset(seed=0)
    envs.step(actions())
    start_steps = envs.total_steps
    start = time.perf_counter()
    while envs.total_steps - start_steps < steps:
        envs.step(actions())
    elapsed = time.perf_counter() - start
    done = envs.total_steps - start_steps
    envs.close()
    return done / elapsed


def main(argv: list[str] | None = None) -> None:
    """Command line: prints one line per repeat and the median, and a JSON summary."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--task", default="spp")
    p.add_argument("--envs", type=int, default=16)
    p.add_argument("--obs-mode", default="state", choices=["state", "rgb"])
    p.add_argument("--steps", type=int, default=50_000)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--regime", default="ours-std")
    p.add_argument("--autoreset", default="same-step", choices=["same-step", "next-step"])
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--option", action="append", default=[], metavar="KEY=VALUE", help="task option")
    a = p.parse_args(argv)
    bad = [o for o in a.option if "=" not in o]
    if bad:
        p.error(f"--option {bad[0]!r}; accepted: KEY=VALUE (e.g. camera_px=64)")
    options = dict(o.split("=", 1) for o in a.option)
    rates = []
    for r in range(a.repeats):
        rate = measure(
            a.task, a.envs, a.obs_mode, a.steps, a.threads, a.regime, a.autoreset, options
        )
        rates.append(rate)
        print(f"repeat {r + 1}: {rate:,.0f} env steps/s")
    median = statistics.median(rates)
    shown = "".join(f" {k}={v}" for k, v in options.items())
    print(
        f"{a.task} {a.obs_mode}{shown} K={a.envs} threads={a.threads}: "
        f"median {median:,.0f} env steps/s"
    )
    print(
        json.dumps(
            {
                "task": a.task,
                "obs_mode": a.obs_mode,
                "envs": a.envs,
                "threads": a.threads,
                "options": options,
                "steps_per_s": rates,
                "median": median,
            }
        )
    )


if __name__ == "__main__":
    main()
