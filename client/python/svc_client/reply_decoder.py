"""The reply to a reset or step read in Python, straight from its wire bytes into numpy arrays.

Why not protobuf's own parser: it builds a message (copying the observations into it), and
every packed metric then reaches numpy one Python number at a time - 11 metrics x N copies
objects a step, which at 256 copies cost more than the server's whole step. The Batch is
structure-of-arrays on the wire (svc.proto), so each field is one contiguous run of bytes:

* the observations are a view of the received ZeroMQ frame itself: no copy, and writable
  (the frame is ours; a new one arrives with every reply, so an array handed out is never
  overwritten), which PyTorch needs to take them without a warning;
* rewards and the double metrics are packed little-endian floats: one ``frombuffer`` each;
* the flags and the integer metrics are packed varints: all of a batch's varints are
  decoded together in a few vectorised numpy operations.

Only the shapes the server writes are read here (packed fields, each at most once); anything
else - an unpacked field, a field split in two, bytes that do not parse - raises
``WireFormatError`` and the caller parses the reply with protobuf instead, so this is a
fast path, never a second definition of the protocol. Field numbers come from svc_pb2's
descriptors: compiled_reader takes the reply's from here, step_encoder reads the request's
with the same ``_number``. This walk reads what compiled_reader (one C call a reply, when
_reply_reader.so is built) declines, and every reply where that is not built.
"""

from __future__ import annotations

import itertools
import math
from typing import Any, Dict, List, Sequence, Tuple

import numpy as np

from ._proto import pb
from .vocabulary import METRICS

__all__ = ["WireFormatError", "read_head", "read_batch_payload", "decode_varints",
           "RESPONSE_RESET", "RESPONSE_STEP", "RESPONSE_ERROR"]


class WireFormatError(Exception):
    """The fast reader does not read these bytes; parse them with protobuf."""


def _number(message: Any, name: str) -> int:
    return int(message.DESCRIPTOR.fields_by_name[name].number)


RESPONSE_ERROR = _number(pb.Response, "error")
RESPONSE_RESET = _number(pb.Response, "reset")
RESPONSE_STEP = _number(pb.Response, "step")
_RESPONSE_ID = _number(pb.Response, "request_id")
_PAYLOAD_BATCH = _number(pb.StepResponse, "batch")
assert _PAYLOAD_BATCH == _number(pb.ResetResponse, "batch")
_RESET_SEEDS_APPLIED = _number(pb.ResetResponse, "seeds_applied")
_NUM_COPIES = _number(pb.Batch, "num_copies")
_OBSERVATIONS = _number(pb.Batch, "observations")
_REWARDS = _number(pb.Batch, "rewards")
_TERMINATED = _number(pb.Batch, "terminated")
_TRUNCATED = _number(pb.Batch, "truncated")
_INFOS = _number(pb.Batch, "infos")
_FINAL_COPIES = _number(pb.Batch, "final_copies")
_FINAL_OBSERVATIONS = _number(pb.Batch, "final_observations")
_FINAL_INFOS = _number(pb.Batch, "final_infos")
# Infos' field number -> (metric name, numpy dtype); uint32 metrics travel as varints.
_METRIC_FIELDS = {_number(pb.Infos, m.field): (m.name, np.dtype(m.dtype)) for m in METRICS}
_METRIC_DTYPES = tuple(_METRIC_FIELDS.values())
_METRIC_NAMES = tuple(name for name, _ in _METRIC_DTYPES)
_DOUBLE = np.dtype(np.float64)
_FLOAT = np.dtype(np.float32)
_LITTLE_ENDIAN = {_DOUBLE: _DOUBLE.newbyteorder("<"), _FLOAT: _FLOAT.newbyteorder("<")}
_SEEN = object()
_NO_COPIES = np.zeros(0, dtype=np.int64)
_NO_INFOS = {name: np.zeros(0, dtype=dtype) for name, dtype in _METRIC_DTYPES}

_WT_VARINT, _WT_FIXED64, _WT_LEN, _WT_FIXED32 = 0, 1, 2, 5


def _varint(buf: Any, pos: int) -> Tuple[int, int]:
    """The varint at ``buf[pos]`` and the position after it (buf indexes to ints)."""
    byte = buf[pos]
    if byte < 0x80:
        return byte, pos + 1
    result, shift = byte & 0x7F, 7
    while True:
        pos += 1
        byte = buf[pos]
        result |= (byte & 0x7F) << shift
        if byte < 0x80:
            return result, pos + 1
        shift += 7
        if shift > 63:
            raise WireFormatError("a varint longer than 10 bytes")


def _fields(buf: Any, pos: int, end: int) -> List[Tuple[int, int, int, int]]:
    """One message's fields as (number, wire type, value or offset, length)."""
    out = []
    try:
        while pos < end:
            tag = buf[pos]  # one-byte varints inline: a call costs more than the byte
            pos += 1
            if tag >= 0x80:
                tag, pos = _varint(buf, pos - 1)
            wire_type = tag & 7
            if wire_type == _WT_LEN:
                length = buf[pos]
                pos += 1
                if length >= 0x80:
                    length, pos = _varint(buf, pos - 1)
                out.append((tag >> 3, _WT_LEN, pos, length))
                pos += length
            elif wire_type == _WT_VARINT:
                value, pos = _varint(buf, pos)
                out.append((tag >> 3, _WT_VARINT, value, 0))
            elif wire_type == _WT_FIXED32:
                out.append((tag >> 3, _WT_FIXED32, pos, 4))
                pos += 4
            elif wire_type == _WT_FIXED64:
                out.append((tag >> 3, _WT_FIXED64, pos, 8))
                pos += 8
            else:
                raise WireFormatError(f"wire type {wire_type}")
    except IndexError:
        raise WireFormatError("the message ends inside a field") from None
    if pos != end:
        raise WireFormatError("a field runs past the end of its message")
    return out


Head = Tuple[int, int, int, int]


def read_head(buf: Any) -> Tuple[int, int, int, int]:
    """A Response's request_id and its payload: (request_id, field number, offset, length).

    The payload is not read; field number 0 means there is none.
    """
    request_id, payload = 0, (0, 0, 0)
    for number, wire_type, value, length in _fields(buf, 0, len(buf)):
        if number == _RESPONSE_ID and wire_type == _WT_VARINT:
            request_id = value
        elif wire_type == _WT_LEN:
            payload = (number, value, length)
    return (request_id, *payload)


def decode_varints(data: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """Packed varints (a uint8 array) -> their values (uint32: what protobuf
    keeps of a uint32 field's longer varint) and the index of each one's last byte.

    Vectorised over the bytes: numpy's cost is per call (some 10 k instructions), so a
    dozen calls decode all of a batch's varints."""
    if data.size == 0:
        return np.zeros(0, dtype=np.uint32), np.zeros(0, dtype=np.intp)
    more = data >= 0x80  # a continuation byte: the varint goes on
    if more[-1]:
        raise WireFormatError("packed varints end inside a varint")
    ends = np.flatnonzero(~more)
    if ends.size == data.size:  # every value below 128: one byte each
        return data.astype(np.uint32), ends
    # Byte k of a varint holds bits 7k .. 7k+6 of its value, k = the continuation bytes
    # right before it: 0, 1 or 2 while varints are at most three bytes long.
    two = more[1:-1] & more[:-2]  # two continuation bytes before byte j + 2
    if (two & more[2:]).any():  # rare: a varint of four bytes or more (2**21 and up)
        return _decode_long_varints(data, ends), ends
    shift = np.zeros(data.size, dtype=np.uint32)  # uint32 throughout: no casting loops
    shift[1:] = more[:-1]
    shift[2:] += two
    shift *= 7
    parts = data.astype(np.uint32)
    parts &= 0x7F
    parts <<= shift
    # A value is the sum of its bytes' parts: differences of the running sum at the
    # varints' last bytes (wrapping uint32 arithmetic is exact here).
    values = np.cumsum(parts, dtype=np.uint32)[ends]
    values[1:] -= values[:-1].copy()
    return values, ends


def _decode_long_varints(data: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """decode_varints' values for varints of any length up to ten bytes (more calls)."""
    starts = np.empty_like(ends)
    starts[0] = 0
    starts[1:] = ends[:-1] + 1
    if int((ends - starts).max()) > 9:
        raise WireFormatError("a varint longer than 10 bytes")
    shifts = (np.arange(data.size) - np.repeat(starts, ends - starts + 1)) * 7
    low = (data & 0x7F).astype(np.uint64)
    return np.add.reduceat(low << shifts.astype(np.uint64), starts).astype(np.uint32)


class _Reader:
    """Arrays out of one received message (``data``: its bytes as a uint8 array)."""

    def __init__(self, data: np.ndarray, buf: Any) -> None:
        self.data = data
        self.buf = buf

    def infos(self, offset: int, length: int, count: int) -> Dict[str, np.ndarray]:
        infos_reader = compiled_reader.infos_reader
        if infos_reader is not None and length:
            read = infos_reader(self.data, offset, length, count)
            if read is not None:
                return read
        out: Dict[str, np.ndarray] = dict.fromkeys(_METRIC_NAMES)  # type: ignore[arg-type]
        integers: List[Tuple[str, int, int]] = []
        doubles: List[Tuple[str, int, int]] = []
        data = self.data
        for number, wire_type, at, size in _fields(self.buf, offset, offset + length):
            metric = _METRIC_FIELDS.get(number)
            if metric is None:
                continue  # a metric newer than this client
            name, dtype = metric
            if wire_type != _WT_LEN or out[name] is not None:
                raise WireFormatError(f"metric {name} is not one packed field")
            out[name] = _SEEN  # type: ignore[assignment]
            (doubles if dtype == _DOUBLE else integers).append((name, at, size))
        # Each kind in one go, numpy's cost being per call, not per element: the integers'
        # varints decoded together, the doubles copied out together (aligned, writable).
        if integers:
            whole = np.concatenate([data[at:at + size] for _, at, size in integers])
            values, ends = decode_varints(whole)
            # Each metric's values: up to the varint that ends on its last byte.
            lasts = [total - 1 for total in itertools.accumulate(size for _, _, size in
                                                                   integers)]
            stops = np.searchsorted(ends, lasts, side="right")
            if ends[stops - 1].tolist() != lasts:
                raise WireFormatError("a packed metric ends inside a varint")
            start = 0
            for (name, _, _), stop in zip(integers, stops.tolist()):
                out[name] = _fit(values[start:stop], count)
                start = stop
        if doubles:
            if any(size % 8 for _, _, size in doubles):
                raise WireFormatError("packed doubles of a length not a multiple of 8")
            whole = np.concatenate([data[at:at + size] for _, at, size in doubles])
            values = whole.view(_LITTLE_ENDIAN[_DOUBLE])
            start = 0
            for name, _, size in doubles:
                out[name] = _fit(values[start:start + size // 8], count)
                start += size // 8
        for name, dtype in _METRIC_DTYPES:
            if out[name] is None:  # no entries sent: reads as 0, as protobuf's default
                out[name] = np.zeros(count, dtype=dtype)
        return out

    def fixed(self, offset: int, length: int, dtype: np.dtype, count: int) -> np.ndarray:
        """Packed little-endian numbers, copied out: aligned, and as long as ``count``."""
        values = np.frombuffer(self.buf, dtype=_LITTLE_ENDIAN[dtype],
                               count=length // dtype.itemsize, offset=offset)
        return _fit(values.astype(dtype), count)

    def flags(self, offset: int, length: int, count: int) -> np.ndarray:
        run = self.data[offset:offset + length]
        if length != count:  # not one byte a flag: varints after all
            run = decode_varints(run)[0]
        return _fit(run != 0, count)


def _fit(values: np.ndarray, count: int) -> np.ndarray:
    """``count`` entries: missing ones read as 0 (protobuf's default), extra ones dropped."""
    if values.shape[0] == count:
        return values
    out = np.zeros(count, dtype=values.dtype)
    n = min(count, values.shape[0])
    out[:n] = values[:n]
    return out


def _observations(data: np.ndarray, offset: int, length: int, count: int,
                  shape: Sequence[int], what: str) -> np.ndarray:
    expected = count * math.prod(shape)
    if length != expected:
        from .errors import ProtocolError
        raise ProtocolError(f"the server sent {length} bytes of {what} for {count} copies "
                            f"of shape {tuple(shape)}, expected {expected}")
    return data[offset:offset + length].reshape((count, *shape))


def read_batch_payload(frame: Any, offset: int, length: int,
                       shape: Sequence[int]) -> Tuple[Dict[str, Any], bool]:
    """A ResetResponse's or StepResponse's batch, as DecodedBatch's fields, and
    ResetResponse.seeds_applied. ``frame`` is the whole received message (a writable
    buffer: the observations stay views of it)."""
    buf = memoryview(frame)
    data = np.frombuffer(frame, dtype=np.uint8)
    batch = None
    seeds_applied = False
    for number, wire_type, value, size in _fields(buf, offset, offset + length):
        if number == _PAYLOAD_BATCH and wire_type == _WT_LEN:
            if batch is not None:
                raise WireFormatError("two batches")
            batch = (value, size)
        elif number == _RESET_SEEDS_APPLIED and wire_type == _WT_VARINT:
            seeds_applied = bool(value)
    if batch is None:
        batch = (offset, 0)  # an empty Batch is sent as nothing
    fields: Dict[int, Tuple[int, int, int]] = {}
    num_copies = 0
    for number, wire_type, value, size in _fields(buf, batch[0], batch[0] + batch[1]):
        if number == _NUM_COPIES:
            if wire_type != _WT_VARINT:
                raise WireFormatError("num_copies")
            num_copies = value
        elif number in fields:
            raise WireFormatError(f"field {number} of Batch sent twice")
        elif wire_type != _WT_LEN:
            if number in (_REWARDS, _TERMINATED, _TRUNCATED, _FINAL_COPIES):
                raise WireFormatError(f"field {number} of Batch is not packed")
        else:
            fields[number] = (wire_type, value, size)
    reader = _Reader(data, buf)
    n = num_copies

    def segment(number: int) -> Tuple[int, int]:
        _, at, size = fields.get(number, (0, 0, 0))
        return at, size

    at, size = segment(_OBSERVATIONS)
    observations = _observations(data, at, size, n, shape, "observations")
    at, size = segment(_REWARDS)
    rewards = reader.fixed(at, size, _FLOAT, n)
    at, size = segment(_TERMINATED)
    terminated = reader.flags(at, size, n)
    at, size = segment(_TRUNCATED)
    truncated = reader.flags(at, size, n)
    at, size = segment(_INFOS)
    infos = reader.infos(at, size, n)
    at, size = segment(_FINAL_COPIES)
    if size:
        final_copies = decode_varints(data[at:at + size])[0].astype(np.int64)
        finals = int(final_copies.shape[0])
        at, size = segment(_FINAL_OBSERVATIONS)
        final_observations = _observations(data, at, size, finals, shape,
                                           "final observations")
        at, size = segment(_FINAL_INFOS)
        final_infos = reader.infos(at, size, finals)
    else:  # no copy ended (empty arrays: shared, there is nothing in them to write)
        final_copies = _NO_COPIES
        final_observations = np.empty((0, *shape), dtype=np.uint8)
        final_infos = dict(_NO_INFOS)
    return dict(observations=observations, rewards=rewards, terminated=terminated,
                truncated=truncated, infos=infos, final_copies=final_copies,
                final_observations=final_observations, final_infos=final_infos), seeds_applied


# Imported last, as compiled_reader reads this module's field numbers while it loads.
# _Reader.infos looks its infos_reader up at each call: tests and benchmarks unset it.
from . import compiled_reader  # noqa: E402
