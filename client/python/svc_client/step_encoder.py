"""The step request written without protobuf's message objects.

Why: the step is the request sent at every step of training, and a pb.Request built and
serialized for it is Python work its few bytes do not need; everything but the request id
and the actions is the same on every step of a handle, so StepEncoder writes that once. The
bytes are exactly protobuf's (test_wire checks them against SerializeToString).
"""

from __future__ import annotations

from ._proto import pb
from .reply_decoder import _WT_LEN, _WT_VARINT, _number

__all__ = ["encode_step", "StepEncoder"]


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
