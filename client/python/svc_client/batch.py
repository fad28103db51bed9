"""Decoding a ``svc.v1.Batch`` (the result of a reset or step) into numpy arrays.

The replies to resets and steps are read straight from the received bytes, by
``svc_client.compiled_reader`` or ``svc_client.reply_decoder``; ``decode_batch`` here reads a
parsed protobuf ``Batch``, for the replies the fast readers leave to protobuf (and for tests). Both give the same ``DecodedBatch``: writable
arrays, one per field, the metrics by their names from svc.proto's descriptors
(``vocabulary``; the proto's ``episode_return`` is the metric ``"return"``, docs/world.md,
Infos and metrics).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, Sequence, Tuple

import numpy as np

from .vocabulary import INFO_KEYS, METRICS

__all__ = ["INFO_KEYS", "DecodedBatch", "decode_batch", "infos_arrays", "info_at"]


def infos_arrays(infos: Any, count: int) -> Dict[str, np.ndarray]:
    """One array of ``count`` entries per metric (missing entries read as 0)."""
    out: Dict[str, np.ndarray] = {}
    for metric in METRICS:
        name, dtype = metric.name, metric.dtype
        values = getattr(infos, metric.field)
        array = np.zeros(count, dtype=dtype)
        n = min(len(values), count)
        if n:
            array[:n] = np.fromiter(values, dtype=dtype, count=len(values))[:n]
        out[name] = array
    return out


def info_at(arrays: Dict[str, np.ndarray], index: int) -> Dict[str, Any]:
    """One copy's info as plain Python numbers (what a single Gymnasium env returns)."""
    return {name: arrays[name][index].item() for name in INFO_KEYS}


@dataclass
class DecodedBatch:
    """A Batch as arrays: ``observations[N, *shape]``, ``rewards[N]`` float32, flags bool."""

    observations: np.ndarray
    rewards: np.ndarray
    terminated: np.ndarray
    truncated: np.ndarray
    infos: Dict[str, np.ndarray]
    final_copies: np.ndarray
    final_observations: np.ndarray
    final_infos: Dict[str, np.ndarray]


def _observations(data: bytes, count: int, shape: Sequence[int], what: str) -> np.ndarray:
    # bytearray: the message's bytes are immutable, and the arrays handed out are writable.
    flat = np.frombuffer(bytearray(data), dtype=np.uint8)
    expected = count * int(np.prod(shape, dtype=np.int64))
    if flat.size != expected:
        from .errors import ProtocolError
        raise ProtocolError(f"the server sent {flat.size} bytes of {what} for {count} copies "
                            f"of shape {tuple(shape)}, expected {expected}")
    return flat.reshape((count, *shape))


def decode_batch(batch: Any, shape: Sequence[int]) -> DecodedBatch:
    """Decodes one Batch; ``shape`` is one copy's observation shape from the EnvSpec."""
    n = batch.num_copies
    finals = np.fromiter(batch.final_copies, dtype=np.int64, count=len(batch.final_copies))
    return DecodedBatch(
        observations=_observations(batch.observations, n, shape, "observations"),
        rewards=np.fromiter(batch.rewards, dtype=np.float32, count=len(batch.rewards))
        if len(batch.rewards) else np.zeros(n, dtype=np.float32),
        terminated=np.fromiter(batch.terminated, dtype=bool, count=len(batch.terminated))
        if len(batch.terminated) else np.zeros(n, dtype=bool),
        truncated=np.fromiter(batch.truncated, dtype=bool, count=len(batch.truncated))
        if len(batch.truncated) else np.zeros(n, dtype=bool),
        infos=infos_arrays(batch.infos, n),
        final_copies=finals,
        final_observations=_observations(batch.final_observations, len(finals), shape,
                                         "final observations"),
        final_infos=infos_arrays(batch.final_infos, len(finals)),
    )
