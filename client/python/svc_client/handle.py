"""A server-side environment handle: make, reset, step, render and close over a Connection.

Both SvcEnv (one copy) and SvcVectorEnv (N copies) are thin Gymnasium faces over this, so
the wire logic - request building, batch decoding, the spec - lives in one place.
"""

from __future__ import annotations

import operator
import secrets
from typing import Any, Iterable, Optional, Sequence, Tuple

import numpy as np

from ._proto import pb
from .batch import DecodedBatch
from .errors import InvalidArgumentError, ProtocolError, SvcError, UnimplementedError
from .step_encoder import StepEncoder
from .transport import Connection, PendingCall

__all__ = ["RemoteHandle", "HandleOwner", "AUTORESET_MODES", "random_seed", "seed_or_random"]

#: Gymnasium 1.x's autoreset mode names -> svc.proto's AutoresetMode.
AUTORESET_MODES = {
    "next_step": pb.AUTORESET_MODE_NEXT_STEP,
    "same_step": pb.AUTORESET_MODE_SAME_STEP,
    "disabled": pb.AUTORESET_MODE_DISABLED,
}


_UINT8 = np.dtype(np.uint8)  # a dtype, not numpy's type: no conversion at each comparison


def random_seed() -> int:
    """A fresh 63-bit seed, for ``seed=None`` (Gymnasium: "seeded from entropy")."""
    return secrets.randbits(63)


def _seed_value(seed: Any, what: str = "seed") -> int:
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer)):
        raise InvalidArgumentError(f"{what} must be a non-negative integer, got {seed!r}",
                                   field=what)
    if not 0 <= int(seed) < 2**64:
        raise InvalidArgumentError(f"{what} must be in 0 .. 2**64-1, got {seed}", field=what)
    return int(seed)


class RemoteHandle:
    """One handle of ``num_copies`` copies on the server; its EnvSpec never changes."""

    def __init__(self, connection: Connection, config: Any, num_copies: int, seed: int,
                 autoreset: int) -> None:
        self.connection = connection
        request = pb.Request(make=pb.MakeRequest(config=config, num_copies=num_copies,
                                                 seed=_seed_value(seed), autoreset=autoreset))
        made = connection.call(request, "make")
        self.handle: int = made.handle
        self.spec: Any = made.spec
        self.observation_shape: Tuple[int, ...] = tuple(int(s) for s in made.spec.observation_shape)
        if made.spec.observation_dtype not in (pb.DTYPE_UINT8, pb.DTYPE_UNSPECIFIED):
            raise ProtocolError(f"unsupported observation dtype {made.spec.observation_dtype}")
        self.num_copies: int = made.spec.num_copies or num_copies
        self._encode_step = StepEncoder(self.handle, self.num_copies)
        self.closed = False

    def reset(self, seed: Optional[int] = None, copies: Optional[Iterable[int]] = None,
              seeds: Optional[Sequence[int]] = None) -> DecodedBatch:
        """New episodes (all copies, or ``copies``); ``seed`` re-seeds copy i with seed + i,
        ``seeds`` re-seeds each copy reset with its own (one per copy, or per entry of
        ``copies``)."""
        request = pb.ResetRequest(handle=self.handle)
        if seed is not None:
            request.seed = _seed_value(seed)
        if copies is not None:
            request.copies.extend(self._copy_index(c, "copies") for c in copies)
        if seeds is not None:
            request.seeds.extend(_seed_value(s, "seeds") for s in seeds)
        pending = self.connection.send(pb.Request(reset=request), "reset")
        batch, seeds_applied = self.connection.receive_batch(pending, self.observation_shape)
        if seeds is not None and len(request.seeds) and not seeds_applied:
            raise UnimplementedError(
                f"the server at {self.connection.address} reset the copies without their "
                "seeds: it predates per-copy seeds (ResetRequest.seeds); upgrade the server",
                field="seeds")
        return batch

    def reset_each(self, seeds: Sequence[Optional[int]],
                   copies: Optional[Sequence[int]] = None) -> DecodedBatch:
        """Gymnasium's per-copy seeds: copies[k] (copy k when ``copies`` is None) re-seeded
        with seeds[k], or not re-seeded where seeds[k] is None."""
        which = None if copies is None else [int(c) for c in copies]
        indices = which if which is not None else list(range(self.num_copies))
        if len(seeds) != len(indices):
            raise InvalidArgumentError(f"{len(seeds)} seeds for {len(indices)} copies: give "
                                       "one per copy reset", field="seeds")
        seeded = [(c, s) for c, s in zip(indices, seeds) if s is not None]
        if not seeded:
            return self.reset(copies=which)
        if len(seeded) == len(indices):
            first = _seed_value(seeds[0], "seeds")
            if which is None and all(_seed_value(s, "seeds") == first + i
                                     for i, s in enumerate(seeds)):
                return self.reset(seed=first)  # seed + i: what every server knows
            return self.reset(copies=which, seeds=seeds)  # type: ignore[arg-type]
        # Some re-seeded, some not: two resets; the second's reply holds every copy.
        self.reset(copies=[c for c, _ in seeded], seeds=[s for _, s in seeded])
        return self.reset(copies=[c for c, s in zip(indices, seeds) if s is None])

    def step(self, actions: np.ndarray) -> DecodedBatch:
        """One step of every copy; ``actions`` is one integer per copy."""
        return self.receive_step(self.send_step(actions))

    def send_step(self, actions: np.ndarray) -> PendingCall:
        """step() in two halves: this one checks and sends the actions and returns at once."""
        if actions.shape != (self.num_copies,):
            raise InvalidArgumentError(
                f"expected {self.num_copies} actions, got an array of shape {actions.shape}",
                field="actions")
        if actions.dtype != _UINT8:
            if not (np.issubdtype(actions.dtype, np.number) or actions.dtype == np.bool_):
                raise InvalidArgumentError(
                    f"actions must be integers, got {actions.dtype} values {actions}",
                    field="actions")
            if not np.issubdtype(actions.dtype, np.integer):
                if not np.all(np.mod(actions, 1) == 0):
                    raise InvalidArgumentError("actions must be integers", field="actions")
            if np.any(actions < 0) or np.any(actions > 255):
                raise InvalidArgumentError(
                    f"actions must be in 0..{max(self.spec.num_actions, 1) - 1}, got {actions}",
                    field="actions")
            actions = actions.astype(_UINT8)
        data = actions.tobytes()
        encode = self._encode_step
        return self.connection.send(lambda request_id: encode(request_id, data), "step")

    def receive_step(self, pending: PendingCall) -> DecodedBatch:
        """The second half of step(): waits for the reply to send_step()."""
        return self.connection.receive_batch(pending, self.observation_shape)[0]

    def render(self, copy: int = 0) -> np.ndarray:
        """The Figure 3 picture of one copy as uint8[H, W, 3] (raw RGB on the wire)."""
        request = pb.RenderRequest(handle=self.handle, copy=self._copy_index(copy, "copy"),
                                   format=pb.RENDER_FORMAT_RGB)
        reply = self.connection.call(pb.Request(render=request), "render")
        channels = reply.channels or 3
        if reply.format != pb.RENDER_FORMAT_RGB or \
                len(reply.data) != reply.height * reply.width * channels:
            raise ProtocolError(f"asked for raw RGB, got format {reply.format} with "
                                f"{len(reply.data)} bytes for {reply.height}x{reply.width}")
        return np.frombuffer(bytearray(reply.data), dtype=np.uint8).reshape(
            reply.height, reply.width, channels)  # writable, as every array handed out

    def close(self) -> None:
        """Closes the handle on the server; idempotent, and quiet if the server is gone
        (a dead server has no handle to leak, a live one reaps idle handles anyway)."""
        if self.closed:
            return
        self.closed = True
        if self.connection.closed:
            return
        try:
            # A short deadline: close() runs on shutdown paths, often when the server is gone.
            self.connection.call(pb.Request(close=pb.CloseRequest(handle=self.handle)), "close",
                                 timeout=min(self.connection.timeout, 2.0))
        except SvcError:  # SvcTimeout, NOT_FOUND after a restart: nothing left to close
            pass

    def _copy_index(self, copy: Any, field: str) -> int:
        """A copy's index, checked here: protobuf would say only "Value out of range"."""
        try:
            if isinstance(copy, (bool, np.bool_)):
                raise TypeError
            index = operator.index(copy)
        except TypeError:
            raise InvalidArgumentError(f"a copy is an integer index, got {copy!r}",
                                       field=field) from None
        if not 0 <= index < self.num_copies:
            raise InvalidArgumentError(
                f"copy {index} is not one of the {self.num_copies} copies (0..{self.num_copies - 1})",
                field=field)
        return index

    @staticmethod
    def to_actions(actions: Any, count: int) -> np.ndarray:
        """Any array-like of ``count`` integers -> a 1-d numpy array (checked by step())."""
        array = np.asarray(actions)
        if array.ndim == 0 and count == 1:
            array = array.reshape(1)
        return array


def seed_or_random(seed: Optional[int]) -> int:
    """The make seed: the user's, or a fresh random one (so two unseeded envs differ)."""
    return random_seed() if seed is None else _seed_value(seed)


class HandleOwner:
    """What SvcEnv, SvcVectorEnv and the SB3 SvcVecEnv share: one Connection and one
    RemoteHandle on it, opened together (the connection is closed again when the handle
    cannot be made), and their ``handle`` and ``connection`` for the user."""

    _connection: Optional[Connection]
    _handle: Optional[RemoteHandle]

    def _open_handle(self, address: str, timeout: float, curve: Any, config: Any,
                     num_copies: int, seed: Optional[int], autoreset: int,
                     map_file: Any = None) -> RemoteHandle:
        """``map_file``: the path ``config.map_data`` was read from, if it was, for errors."""
        self._connection = Connection(address, timeout, curve=curve)
        try:
            self._handle = RemoteHandle(self._connection, config, num_copies,
                                        seed_or_random(seed), autoreset)
        except SvcError as exc:
            self._connection.close()
            if map_file is None or exc.field != "config.map_data":
                raise
            # The server saw only the bytes; the user named a file.
            raise type(exc)(f"{exc.message} (the map read from map_file {str(map_file)!r})",
                            code=exc.code, field=exc.field) from exc
        except BaseException:
            self._connection.close()
            raise
        return self._handle

    def _close_handle(self) -> None:
        """Closes the handle on the server, then the connection."""
        if self._handle is not None:
            self._handle.close()
        if self._connection is not None:
            self._connection.close()

    def __del__(self) -> None:
        # No network call here: only drop the socket. The server reaps idle handles.
        try:
            if getattr(self, "_connection", None) is not None:
                self._connection.close()  # type: ignore[union-attr]
        except Exception:
            pass

    @property
    def handle(self) -> int:
        """The server's handle id (for logs)."""
        assert self._handle is not None
        return self._handle.handle

    @property
    def connection(self) -> Connection:
        """The connection (its ``server_hello`` holds the server's version and limits)."""
        assert self._connection is not None
        return self._connection
