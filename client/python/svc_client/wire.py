"""The reply to a reset or step, read straight from its wire bytes into numpy arrays.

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
descriptors.
"""

from __future__ import annotations

import ctypes
import itertools
import math
import operator
import os
import sys
import threading
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence, Tuple

import numpy as np

from ._proto import pb
from .batch import DecodedBatch
from .vocabulary import METRICS

__all__ = ["WireFormatError", "read_head", "read_reply", "read_batch_payload", "decode_varints",
           "encode_step", "StepEncoder", "RESPONSE_RESET", "RESPONSE_STEP", "RESPONSE_ERROR"]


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


_INT_METRICS = tuple((number, name) for number, (name, dtype) in _METRIC_FIELDS.items()
                     if dtype != _DOUBLE)
_DOUBLE_METRICS = tuple((number, name) for number, (name, dtype) in _METRIC_FIELDS.items()
                        if dtype == _DOUBLE)
InfosReader = Callable[[np.ndarray, int, int, int], Optional[Dict[str, np.ndarray]]]
Head = Tuple[int, int, int, int]
#: read_reply's answer: the Response's head (as read_head's) and, when it read the batch
#: reply expected, the batch and ResetResponse.seeds_applied.
ReplyRead = Tuple[Head, Optional[Tuple[DecodedBatch, bool]]]
ReplyReader = Callable[[Any, Tuple[int, ...], int], Optional[ReplyRead]]

_MAX_FIELD = 64  # SVC_MAX_FIELD of _reply_reader.c
# svc_read_reply's return values and its out array's entries (_reply_reader.c's enums).
_REPLY_DECLINED, _REPLY_READ, _REPLY_HEAD, _REPLY_BLOCK_TOO_SMALL = -1, 0, 1, 2
_OUT_BLOCK_SIZE = 9
_OUT_COUNT = 18
_C_INT_MAX = 2**31 - 1


class _ReplyFields(ctypes.Structure):
    """_reply_reader.c's struct svc_reply_fields: the field numbers it reads."""

    _fields_ = [(name, ctypes.c_uint32) for name in (
        "response_request_id", "payload_batch", "reset_seeds_applied", "num_copies",
        "observations", "rewards", "terminated", "truncated", "infos", "final_copies",
        "final_observations", "final_infos", "n_ints", "n_doubles")] + [
        ("metric_kinds", ctypes.c_uint8 * _MAX_FIELD),
        ("metric_rows", ctypes.c_uint8 * _MAX_FIELD)]


def _metric_tables(size: int) -> Tuple[np.ndarray, np.ndarray]:
    """Infos' field number -> kind (1 uint32, 2 double, 0 not a metric) and row of its kind."""
    kinds = np.zeros(size, dtype=np.uint8)
    rows = np.zeros(size, dtype=np.uint8)
    for row, (number, _) in enumerate(_INT_METRICS):
        kinds[number], rows[number] = 1, row
    for row, (number, _) in enumerate(_DOUBLE_METRICS):
        kinds[number], rows[number] = 2, row
    return kinds, rows


def _infos_reader(read: Any) -> InfosReader:
    """svc_read_infos as a function of (data, offset, length, count) -> the metrics, or None."""
    read.restype = ctypes.c_int
    read.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.c_size_t, ctypes.c_void_p,
                     ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p, ctypes.c_void_p]
    kinds, rows = _metric_tables(max(_METRIC_FIELDS) + 1)
    tables = (kinds.ctypes.data, rows.ctypes.data, kinds.size)
    int_names = [name for _, name in _INT_METRICS]
    double_names = [name for _, name in _DOUBLE_METRICS]

    def infos(data: np.ndarray, offset: int, length: int,
              count: int) -> Optional[Dict[str, np.ndarray]]:
        ints = np.empty((len(int_names), count), dtype=np.uint32)  # it writes every entry
        doubles = np.empty((len(double_names), count), dtype=np.float64)
        if read(data.ctypes.data + offset, length, count, *tables, ints.ctypes.data,
                doubles.ctypes.data):
            return None  # not what the server writes: the numpy path decides
        rows_by_name = dict(zip(int_names, ints))
        rows_by_name.update(zip(double_names, doubles))
        return {name: rows_by_name[name] for name in _METRIC_NAMES}

    infos.tables = (kinds, rows)  # type: ignore[attr-defined]  # kept alive with it
    return infos


class _ShapeLayout:
    """What read_reply keeps for one observation shape."""

    def __init__(self, shape: Tuple[int, ...]) -> None:
        self.size = math.prod(shape)  # bytes of one copy's observation
        # The block the last replies needed: allocated at once, so that a reply is one call.
        self.capacity = 0
        self.no_final_observations = np.empty((0, *shape), dtype=np.uint8)


def take(keys: Iterable[Any]) -> Callable[[Any], Tuple[Any, ...]]:
    """operator.itemgetter(*keys), a tuple whatever the number of keys. Rows of a 2-d array
    taken by index this way cost less than iterating it, which ends in an IndexError that
    numpy formats a message for."""
    keys = tuple(keys)
    if len(keys) == 1:
        return lambda items: (items[keys[0]],)
    return operator.itemgetter(*keys) if keys else lambda items: ()


def _reply_reader(read: Any) -> Optional[ReplyReader]:
    """svc_read_reply as read_reply(frame, shape, expected): a whole reset or step reply in
    one call, the Python around it a few numpy constructors (no loop over fields)."""
    if max(_METRIC_FIELDS) >= _MAX_FIELD or len(_METRIC_FIELDS) > _MAX_FIELD:
        return None
    # No argtypes: their conversions cost more than the rest of the call. Pointers go as
    # byref()s, sizes as Python ints, which ctypes passes as C ints (svc_read_reply's
    # parameters are ints; each is checked to fit below).
    read.restype = ctypes.c_int
    numbers = _ReplyFields(
        response_request_id=_RESPONSE_ID, payload_batch=_PAYLOAD_BATCH,
        reset_seeds_applied=_RESET_SEEDS_APPLIED, num_copies=_NUM_COPIES,
        observations=_OBSERVATIONS, rewards=_REWARDS, terminated=_TERMINATED,
        truncated=_TRUNCATED, infos=_INFOS, final_copies=_FINAL_COPIES,
        final_observations=_FINAL_OBSERVATIONS, final_infos=_FINAL_INFOS,
        n_ints=len(_INT_METRICS), n_doubles=len(_DOUBLE_METRICS))
    kinds, rows = _metric_tables(_MAX_FIELD)
    numbers.metric_kinds[:] = kinds.tolist()
    numbers.metric_rows[:] = rows.tolist()
    # The out array the call writes the offsets into: one per thread. The call itself holds
    # the GIL (PyDLL), but another thread may run between its return and the slice that
    # reads the offsets, and would overwrite a shared array there.
    per_thread = threading.local()
    out_type = ctypes.c_uint64 * _OUT_COUNT

    def thread_out() -> Tuple[Any, Any]:
        try:
            return per_thread.out
        except AttributeError:
            out = out_type()
            per_thread.out = out, ctypes.byref(out)
            return per_thread.out

    # Everything but the frame, the block and the out array is the same on every call: made
    # once.
    numbers_ref = ctypes.byref(numbers)
    layouts: Dict[Tuple[int, ...], _ShapeLayout] = {}
    byref, from_buffer = ctypes.byref, ctypes.c_char.from_buffer
    empty, ndarray = np.empty, np.ndarray
    # dtype objects, not numpy's scalar types: a type costs ndarray() a conversion a call.
    uint8, uint32, float32, float64 = (np.dtype(t) for t in (np.uint8, np.uint32, np.float32,
                                                             np.float64))
    bool_, int64 = np.dtype(np.bool_), np.dtype(np.int64)
    n_ints, n_doubles = len(_INT_METRICS), len(_DOUBLE_METRICS)
    # The metric rows come ints first, then doubles; the dict is in METRICS' order.
    row_names = [name for _, name in _INT_METRICS] + [name for _, name in _DOUBLE_METRICS]
    in_order = take(row_names.index(name) for name in _METRIC_NAMES)
    int_rows, double_rows = take(range(n_ints)), take(range(n_doubles))
    names = _METRIC_NAMES

    def read_reply(frame: Any, shape: Tuple[int, ...], expected: int) -> Optional[ReplyRead]:
        layout = layouts.get(shape)
        if layout is None:
            layout = layouts[shape] = _ShapeLayout(shape)
        length = len(frame)
        if length > _C_INT_MAX or layout.size > _C_INT_MAX or expected > _C_INT_MAX:
            return None  # ctypes would pass it cut to a C int: the Python path reads it
        try:
            data = byref(from_buffer(frame))
        except (TypeError, ValueError):  # read-only or empty: the Python path reads it
            return None
        out, out_ref = thread_out()
        need = 0
        while True:
            # One block for all of a reply's decoded arrays: one allocation, and every
            # array handed out is a view of a block of its own reply (never overwritten).
            # The shape's capacity only grows, whichever thread's reply needed more.
            capacity = max(layout.capacity, need)
            if capacity > _C_INT_MAX:
                return None
            block = empty(capacity or 1, uint8)
            status = read(data, length, expected, layout.size, numbers_ref,
                          byref(from_buffer(block)), capacity, out_ref)
            if status != _REPLY_BLOCK_TOO_SMALL:
                break
            need = out[_OUT_BLOCK_SIZE]
            layout.capacity = max(layout.capacity, need)
        if status == _REPLY_DECLINED:
            return None
        # A slice: one list in one call (unpacking the ctypes array itself costs 4x more).
        (request_id, which, payload_at, payload_size, seeds_applied, n, observations_at,
         finals, final_observations_at, _, doubles_at, final_doubles_at, final_copies_at,
         ints_at, final_ints_at, rewards_at, terminated_at, truncated_at) = out[:]
        head = (request_id, which, payload_at, payload_size)
        if status != _REPLY_READ:
            return head, None
        rows = (int_rows(ndarray((n_ints, n), uint32, block, ints_at)) +
                double_rows(ndarray((n_doubles, n), float64, block, doubles_at)))
        if finals:
            final_rows = (int_rows(ndarray((n_ints, finals), uint32, block, final_ints_at)) +
                          double_rows(ndarray((n_doubles, finals), float64, block,
                                              final_doubles_at)))
            final_copies = ndarray(finals, int64, block, final_copies_at)
            final_observations = ndarray((finals, *shape), uint8, frame, final_observations_at)
            final_infos = dict(zip(names, in_order(final_rows)))
        else:
            final_copies = _NO_COPIES
            final_observations = layout.no_final_observations
            final_infos = dict(_NO_INFOS)
        batch = DecodedBatch(ndarray((n, *shape), uint8, frame, observations_at),
                             ndarray(n, float32, block, rewards_at),
                             ndarray(n, bool_, block, terminated_at),
                             ndarray(n, bool_, block, truncated_at),
                             dict(zip(names, in_order(rows))), final_copies,
                             final_observations, final_infos)
        return head, (batch, bool(seeds_applied))

    read_reply.keep = numbers  # type: ignore[attr-defined]  # alive with it
    return read_reply


def _load_compiled() -> Tuple[Optional[InfosReader], Optional[ReplyReader]]:
    """The compiled readers (_reply_reader.c, built beside this file), or None: then the
    Python path walks the reply and numpy reads the metrics, with the same result
    (test_wire checks each against protobuf's parser)."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "_reply_reader.so")
    if sys.byteorder != "little" or not os.path.exists(path):  # it copies numbers as they are
        return None, None
    try:
        # PyDLL: called with the GIL held (a few microseconds of C that never calls back
        # into Python), so no GIL release and re-acquire is paid on every call. (It does not
        # keep threads from running between the call and the reading of its out array:
        # read_reply gives each thread its own.)
        library = ctypes.PyDLL(path)
        read_infos, read_reply = library.svc_read_infos, library.svc_read_reply
    except (OSError, AttributeError):
        return None, None
    return _infos_reader(read_infos), _reply_reader(read_reply)


# Tests set these to None to check the slower paths against protobuf too: without
# reply_reader the Python walk reads the reply (with infos_reader for the metrics, or numpy).
infos_reader: Optional[InfosReader]
reply_reader: Optional[ReplyReader]
infos_reader, reply_reader = _load_compiled()


def read_reply(frame: Any, shape: Sequence[int], expected: int) -> Optional[ReplyRead]:
    """A reset's or step's reply (``expected``: RESPONSE_RESET or RESPONSE_STEP) read whole
    by the compiled reader: its head and, when the payload is the one expected and the
    batch the shape the server writes, the batch (observations: writable views of
    ``frame``) and seeds_applied. None when the compiled reader is not there or did not
    read the head; a head without a batch leaves the batch to read_batch_payload."""
    if reply_reader is None:
        return None
    return reply_reader(frame, tuple(shape), expected)


class _Reader:
    """Arrays out of one received message (``data``: its bytes as a uint8 array)."""

    def __init__(self, data: np.ndarray, buf: Any) -> None:
        self.data = data
        self.buf = buf

    def infos(self, offset: int, length: int, count: int) -> Dict[str, np.ndarray]:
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


def _encode_varint(value: int) -> bytes:
    if value < 0x80:  # the tags, lengths and request ids of most requests: one or two bytes
        return bytes((value,))
    if value < 0x4000:
        return bytes((value & 0x7F | 0x80, value >> 7))
    out = bytearray()
    while value >= 0x80:
        out.append((value & 0x7F) | 0x80)
        value >>= 7
    out.append(value)
    return bytes(out)


_REQUEST_ID_TAG = _encode_varint(_number(pb.Request, "request_id") << 3 | _WT_VARINT)
_REQUEST_STEP_TAG = _encode_varint(_number(pb.Request, "step") << 3 | _WT_LEN)
_STEP_HANDLE_TAG = _encode_varint(_number(pb.StepRequest, "handle") << 3 | _WT_VARINT)
_STEP_ACTIONS_TAG = _encode_varint(_number(pb.StepRequest, "actions") << 3 | _WT_LEN)


def encode_step(request_id: int, handle: int, actions: bytes) -> bytes:
    """A serialized Request{request_id, step{handle, actions}}: what protobuf would write,
    without building the messages."""
    # proto3 leaves out fields at their defaults (0, empty), and so does this.
    step = b"".join((_STEP_HANDLE_TAG + _encode_varint(handle) if handle else b"",
                     _STEP_ACTIONS_TAG + _encode_varint(len(actions)) + actions if actions
                     else b""))
    return b"".join((_REQUEST_ID_TAG, _encode_varint(request_id), _REQUEST_STEP_TAG,
                     _encode_varint(len(step)), step))



class StepEncoder:
    """encode_step for one handle's requests of ``count`` actions: everything but the
    request id and the actions is the same on every step, so it is written once."""

    def __init__(self, handle: int, count: int) -> None:
        self.handle = handle
        self.count = count
        step = b"".join((_STEP_HANDLE_TAG + _encode_varint(handle) if handle else b"",
                         _STEP_ACTIONS_TAG + _encode_varint(count) if count else b""))
        self._after_id = _REQUEST_STEP_TAG + _encode_varint(len(step) + count) + step

    def __call__(self, request_id: int, actions: bytes) -> bytes:
        if len(actions) != self.count:
            return encode_step(request_id, self.handle, actions)
        return b"".join((_REQUEST_ID_TAG, _encode_varint(request_id), self._after_id, actions))
