"""The ctypes binding to _reply_reader.c, the compiled reader of a reset's or step's reply.

Why compiled: before it, much of what a step cost the Python client went to the interpreter
walking the reply's fields (reply_decoder) and to numpy's cost per call (docs/performance.md,
"How the Python client reads a reply"); svc_read_reply reads the head, the payload and the
whole Batch in one call, and the Python here only makes numpy views of the block it fills.
Why ctypes: the library is a plain shared object the CMake build puts beside the package, no
Python headers, nothing from PyPI. It is optional: where it is not built (a pip install
builds no C), or for a reply it declines, reply_decoder reads the reply, with the same
result (test_wire checks both against protobuf's parser).
"""

from __future__ import annotations

import ctypes
import math
import operator
import os
import sys
import threading
from typing import Any, Callable, Dict, Iterable, Optional, Sequence, Tuple

import numpy as np

from .batch import DecodedBatch
# The field numbers and the empty arrays are reply_decoder's: one reading of svc_pb2.
from .reply_decoder import (_DOUBLE, _FINAL_COPIES, _FINAL_INFOS, _FINAL_OBSERVATIONS, _INFOS,
                            _METRIC_FIELDS, _METRIC_NAMES, _NO_COPIES, _NO_INFOS, _NUM_COPIES,
                            _OBSERVATIONS, _PAYLOAD_BATCH, _RESET_SEEDS_APPLIED, _RESPONSE_ID,
                            _REWARDS, _TERMINATED, _TRUNCATED, Head)

__all__ = ["read_reply"]


_INT_METRICS = tuple((number, name) for number, (name, dtype) in _METRIC_FIELDS.items()
                     if dtype != _DOUBLE)
_DOUBLE_METRICS = tuple((number, name) for number, (name, dtype) in _METRIC_FIELDS.items()
                        if dtype == _DOUBLE)
InfosReader = Callable[[np.ndarray, int, int, int], Optional[Dict[str, np.ndarray]]]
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
