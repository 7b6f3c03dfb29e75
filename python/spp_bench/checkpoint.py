"""The agent's part of a checkpoint: ``save(dir)`` / ``load(dir)`` pairs for :class:`Run`.

A run's checkpoint holds the harness's state (envs, regime, measures, counters, RNG streams)
and an ``agent/`` folder that the agent's ``save`` fills; the manifest seals both. These
helpers make the pair for the common cases::

    save, load = spp_bench.checkpoint.torch_io({"net": net, "opt": optimizer},
                                               extra=lambda: {"update": agent.update})
    run = spp_bench.Run(..., save=save, load=load, resume="auto")
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

AgentIO = Callable[[str], Any]


def numpy_rng_io(
    rngs: Mapping[str, np.random.Generator], file: str = "numpy_rngs.json"
) -> tuple[AgentIO, AgentIO]:
    """``save, load`` for NumPy generators: their bit-generator states, as JSON.

    Args:
        rngs: name -> generator (each restored in place).
        file: the file in the checkpoint's ``agent/`` folder.
    """

    def save(folder: str) -> None:
        states = {name: g.bit_generator.state for name, g in rngs.items()}
        (Path(folder) / file).write_text(json.dumps(states, default=int))

    def load(folder: str) -> None:
        states = json.loads((Path(folder) / file).read_text())
        missing = sorted(set(rngs) - set(states))
        if missing:
            raise KeyError(f"{file} has no state for {missing}; it holds {sorted(states)}")
        for name, g in rngs.items():
            g.bit_generator.state = states[name]

    return save, load


def torch_io(
    objects: Mapping[str, Any],
    *,
    extra: Callable[[], dict[str, Any]] | None = None,
    restore_extra: Callable[[dict[str, Any]], None] | None = None,
    rng: bool = True,
    file: str = "agent.pt",
) -> tuple[AgentIO, AgentIO]:
    """``save, load`` for PyTorch objects with ``state_dict`` / ``load_state_dict`` (modules,
    optimisers, schedulers, ``GradScaler``), in one ``torch.save`` file.

    Args:
        objects: name -> object; each is restored in place with ``load_state_dict``.
        extra: returns more state to keep (counters, rollout tensors); saved with the rest.
        restore_extra: receives what ``extra`` returned, on load.
        rng: also keep torch's CPU (and every CUDA device's) RNG state, so sampling after a
            resume draws what it would have drawn.
        file: the file in the checkpoint's ``agent/`` folder.
    """
    import torch

    def save(folder: str) -> None:
        blob: dict[str, Any] = {"state_dicts": {k: o.state_dict() for k, o in objects.items()}}
        if extra is not None:
            blob["extra"] = extra()
        if rng:
            blob["torch_rng"] = torch.get_rng_state()
            if torch.cuda.is_available():
                blob["cuda_rng"] = torch.cuda.get_rng_state_all()
        torch.save(blob, Path(folder) / file)

    def load(folder: str) -> None:
        blob = torch.load(Path(folder) / file, map_location="cpu", weights_only=False)
        saved = blob["state_dicts"]
        missing = sorted(set(objects) - set(saved))
        if missing:
            raise KeyError(f"{file} has no state for {missing}; it holds {sorted(saved)}")
        for name, o in objects.items():
            o.load_state_dict(saved[name])
        if restore_extra is not None and "extra" in blob:
            restore_extra(blob["extra"])
        if rng and "torch_rng" in blob:
            torch.set_rng_state(blob["torch_rng"])
            if "cuda_rng" in blob and torch.cuda.is_available():
                torch.cuda.set_rng_state_all(blob["cuda_rng"])

    return save, load
