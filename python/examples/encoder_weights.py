"""Encoder weights files for ``ppo_torch.py``: plain state dicts (``torch.save(
module.state_dict(), PATH)``) and encoder bundles (``pretrain_encoder.py``'s: the state dict
with the task and image size it was made for), written atomically, read and checked, and
loaded frozen into an encoder's pretrained part."""

from __future__ import annotations

from pathlib import Path

import torch
from torch import nn

#: The ``format`` of an encoder bundle (:func:`save_bundle`).
BUNDLE_FORMAT = "spp-bench-encoder/1"


def save_bundle(path: str | Path, trunk: nn.Module, meta: dict[str, object]) -> None:
    """Writes ``trunk``'s state dict with ``meta`` (``task``, ``camera_px``, ``encoder``, how
    it was made) to ``path`` (a temporary file, then renamed): what ``pretrain_encoder.py``
    writes and :func:`load_frozen` checks."""
    path = Path(path)
    bundle = {
        "format": BUNDLE_FORMAT,
        "meta": dict(meta),
        "state_dict": {k: v.detach().clone() for k, v in trunk.state_dict().items()},
    }
    tmp = path.with_name(path.name + ".tmp")
    torch.save(bundle, tmp)
    tmp.replace(path)


def read_bundle_meta(path: str | Path) -> dict[str, object] | None:
    """The ``meta`` of the encoder bundle at ``path``, or None for a plain state dict.

    Raises:
        ValueError: the file cannot be read.
    """
    state = _read_weights(path)
    return dict(state["meta"]) if _is_bundle(state) else None


def _read_weights(path: str | Path) -> object:
    try:
        return torch.load(Path(path), map_location="cpu", weights_only=True)
    except Exception as e:  # noqa: BLE001  (any unreadable file: OSError, UnpicklingError, ...)
        raise ValueError(f"encoder weights {path}: cannot be read as a state dict ({e})") from e


def _is_bundle(state: object) -> bool:
    return isinstance(state, dict) and state.get("format") == BUNDLE_FORMAT


def load_frozen(
    encoder: nn.Module, path: str | Path, expect: dict[str, object] | None = None
) -> None:
    """Loads the state dict at ``path`` into ``encoder``'s pretrained part (the CLIP or
    small trunk, or the whole encoder) and freezes that part (no gradients, batch norm in eval
    mode). An encoder bundle (:func:`save_bundle`) must agree with ``expect`` on every key it
    names (``task``, ``camera_px``, ``encoder``).

    Raises:
        ValueError: the file is not a state dict, a key is missing, unexpected or of another
            shape (the message names it, with both shapes), or the bundle was made for
            another task, camera size or encoder (the message names both values).
    """
    target = encoder.frozen_part() if hasattr(encoder, "frozen_part") else encoder
    state = _read_weights(path)
    if _is_bundle(state):
        assert isinstance(state, dict)
        meta = state["meta"]
        for key, wanted in (expect or {}).items():
            if key in meta and meta[key] != wanted:
                raise ValueError(
                    f"encoder weights {path}: made for {key} {meta[key]!r}, this run has "
                    f"{key} {wanted!r}; accepted: a file pretrain_encoder.py wrote for "
                    f"{key} {wanted!r}"
                )
        state = state["state_dict"]
    if not isinstance(state, dict) or not all(isinstance(v, torch.Tensor) for v in state.values()):
        raise ValueError(f"encoder weights {path}: not a state dict of tensors")
    if hasattr(target, "adapt_state"):  # e.g. CLIP's trunk drops the attention pool
        state = target.adapt_state(state)
    own = target.state_dict()
    for key, value in own.items():
        if key not in state:
            raise ValueError(f"encoder weights {path}: key `{key}` missing")
        if state[key].shape != value.shape:
            raise ValueError(
                f"encoder weights {path}: `{key}` has shape {tuple(state[key].shape)}; "
                f"this encoder needs {tuple(value.shape)}"
            )
    unexpected = sorted(set(state) - set(own))
    if unexpected:
        raise ValueError(
            f"encoder weights {path}: unexpected key `{unexpected[0]}` "
            f"({len(unexpected)} in all); is it the state dict of another encoder?"
        )
    target.load_state_dict(state)
    target.requires_grad_(False)
    target.eval()
