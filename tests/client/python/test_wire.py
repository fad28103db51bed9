"""svc_client's fast readers of reset and step replies (reply_decoder, the walk in Python,
and compiled_reader, _reply_reader.so's one call) and its step encoder (step_encoder),
against protobuf's own parser and serializer.

No server: replies are built with protobuf and serialized, then read both ways. The fast
reader must give exactly what protobuf reads (decode_batch of the parsed message), for
every shape the server can send, and refuse (WireFormatError, so that the caller falls back
to protobuf) what it does not read, never read it wrong.
"""

from __future__ import annotations

import dataclasses
import os
import sys
import threading
import unittest

import numpy as np

from svc_client import INFO_KEYS, METRICS
from svc_client._proto import pb
from svc_client.batch import decode_batch
from svc_client import compiled_reader
from svc_client.compiled_reader import read_reply
from svc_client.reply_decoder import (RESPONSE_ERROR, RESPONSE_RESET, RESPONSE_STEP,
                                      WireFormatError, decode_varints, read_batch_payload,
                                      read_head)
from svc_client.step_encoder import StepEncoder, encode_step

SHAPE = (2, 3, 3)
RNG = np.random.default_rng(7)


def infos(count: int, big: bool) -> pb.Infos:
    """Metrics of ``count`` copies; ``big`` puts every varint length 1..5 in."""
    out = pb.Infos()
    for metric in METRICS:
        if metric.dtype == np.float64:
            values = RNG.normal(size=count) * 1e3
        else:
            top = 2**32 - 1 if big else 100
            values = RNG.integers(0, top, size=count, endpoint=True)
            if big and count >= 5:
                values[:5] = [0, 127, 128, 2**21, 2**32 - 1]
        getattr(out, metric.field).extend(values.tolist())
    return out


def batch(count: int, finals: int = 0, big: bool = True) -> pb.Batch:
    out = pb.Batch(num_copies=count)
    out.observations = RNG.integers(0, 256, size=count * 18, dtype=np.uint8).tobytes()
    out.rewards.extend(RNG.normal(size=count).astype(np.float32).tolist())
    out.terminated.extend(RNG.integers(0, 2, size=count).astype(bool).tolist())
    out.truncated.extend(RNG.integers(0, 2, size=count).astype(bool).tolist())
    out.infos.CopyFrom(infos(count, big))
    if finals:
        out.final_copies.extend(sorted(RNG.choice(count, finals, replace=False).tolist()))
        out.final_observations = RNG.integers(0, 256, size=finals * 18,
                                              dtype=np.uint8).tobytes()
        out.final_infos.CopyFrom(infos(finals, big))
    return out


class FastReaderTest(unittest.TestCase):
    """The Python walk over the reply (read_head, read_batch_payload), its metrics read by
    the compiled Infos reader where it is built; subclasses take the other paths."""

    def read_frame(self, data: bytearray) -> tuple:
        """(request_id, payload field number, DecodedBatch's fields, seeds_applied)."""
        request_id, which, offset, length = read_head(memoryview(data))
        fields, seeds_applied = read_batch_payload(data, offset, length, SHAPE)
        return request_id, which, fields, seeds_applied

    def fast(self, response: pb.Response) -> tuple:
        data = bytearray(response.SerializeToString())  # writable, as a received frame is
        return self.read_frame(data)

    def assert_same(self, got: dict, message: pb.Batch) -> None:
        want = decode_batch(message, SHAPE)
        for name in ("observations", "rewards", "terminated", "truncated", "final_copies",
                     "final_observations"):
            self.assertEqual(got[name].dtype, getattr(want, name).dtype, name)
            np.testing.assert_array_equal(got[name], getattr(want, name), name)
        for which in ("infos", "final_infos"):
            self.assertEqual(list(got[which]), list(INFO_KEYS))
            for key in INFO_KEYS:
                self.assertEqual(got[which][key].dtype, getattr(want, which)[key].dtype, key)
                np.testing.assert_array_equal(got[which][key], getattr(want, which)[key],
                                              f"{which}[{key}]")

    def test_step_reply_reads_as_protobuf_reads_it(self) -> None:
        for count, finals in ((1, 0), (7, 0), (256, 0), (256, 9), (5, 5)):
            with self.subTest(count=count, finals=finals):
                message = batch(count, finals)
                reply = pb.Response(request_id=2**40 + 3, step=pb.StepResponse(batch=message))
                request_id, which, fields, seeds_applied = self.fast(reply)
                self.assertEqual((request_id, which, seeds_applied),
                                 (2**40 + 3, RESPONSE_STEP, False))
                self.assert_same(fields, message)

    def test_reset_reply_with_seeds_applied(self) -> None:
        message = batch(4, big=False)
        for applied in (False, True):
            reply = pb.Response(request_id=9, reset=pb.ResetResponse(batch=message,
                                                                     seeds_applied=applied))
            _, which, fields, seeds_applied = self.fast(reply)
            self.assertEqual((which, seeds_applied), (RESPONSE_RESET, applied))
            self.assert_same(fields, message)

    def test_observations_are_writable_views_of_the_frame(self) -> None:
        message = batch(3)
        data = bytearray(pb.Response(request_id=1, step=pb.StepResponse(batch=message))
                         .SerializeToString())
        _, _, fields, _ = self.read_frame(data)
        obs = fields["observations"]
        self.assertEqual(obs.shape, (3, *SHAPE))
        self.assertTrue(obs.flags.writeable)
        self.assertFalse(obs.flags.owndata, "a view of the received bytes, not a copy")
        obs[0, 0, 0, 0] ^= 0xFF
        self.assertIn(bytes(obs[0].reshape(-1)), bytes(data), "the frame itself")
        for name in ("rewards", "terminated", "truncated"):
            self.assertTrue(fields[name].flags.writeable, name)
            self.assertTrue(fields[name].flags.aligned, name)

    def test_missing_fields_read_as_protobuf_defaults(self) -> None:
        message = pb.Batch(num_copies=3, observations=bytes(54))  # no rewards, flags, infos
        _, _, fields, _ = self.fast(pb.Response(request_id=1, step=pb.StepResponse(batch=message)))
        self.assert_same(fields, message)
        np.testing.assert_array_equal(fields["rewards"], np.zeros(3, np.float32))

    def test_metrics_of_other_lengths_read_as_protobuf_reads_them(self) -> None:
        # Not what the server sends, but valid protobuf: a metric with fewer entries than
        # copies reads as zeros past its end, one with more is cut, as decode_batch does.
        message = batch(4)
        del message.infos.steps[2:]
        message.infos.cleaned.append(2**20)
        del message.infos.coverage[1:]
        message.infos.ClearField("heavy_entries")
        _, _, fields, _ = self.fast(pb.Response(request_id=1, step=pb.StepResponse(batch=message)))
        self.assert_same(fields, message)

    def test_what_it_does_not_read_is_refused_not_misread(self) -> None:
        # An unpacked repeated field (legal protobuf, never written by the server).
        unpacked = bytes([0x08, 2, 0x12, 36]) + bytes(36) + bytes([0x20, 1, 0x20, 0])
        reply = pb.Response(request_id=1, step=pb.StepResponse(batch=pb.Batch()))
        raw = bytearray(reply.SerializeToString())
        step = bytes([0x0A, len(unpacked)]) + unpacked  # StepResponse.batch
        frame = bytearray([0x08, 1, 0x6A, len(step)]) + step
        check = pb.Response()
        check.ParseFromString(bytes(frame))  # protobuf reads it...
        self.assertEqual(list(check.step.batch.terminated), [True, False])
        _, _, offset, length = read_head(memoryview(frame))
        with self.assertRaises(WireFormatError):  # ...the fast reader declines it
            read_batch_payload(frame, offset, length, (3, 3, 2))
        # Cut short: a field runs past the end.
        with self.assertRaises(WireFormatError):
            read_head(memoryview(raw + bytes([0x6A, 50, 1])))
        # A varint of more than ten bytes.
        with self.assertRaises(WireFormatError):
            read_head(memoryview(bytes([0x08] + [0xFF] * 11 + [0x01])))

    def test_decode_varints_every_length(self) -> None:
        values = np.array([0, 1, 127, 128, 300, 2**14, 2**21 - 1, 2**28, 2**32 - 1, 2**35 + 5],
                          dtype=np.uint64)
        encoded = pb.Infos()
        # uint32 would truncate 2**35 + 5: build the bytes by hand for the last one.
        encoded.cleaned.extend(values[:-1].tolist())
        raw = encoded.SerializeToString()
        payload = np.frombuffer(raw[2:], dtype=np.uint8)  # tag, length, then the varints
        tail = np.array([0x85, 0x80, 0x80, 0x80, 0x80, 0x01], dtype=np.uint8)  # 2**35 + 5
        data = np.concatenate([payload, tail])
        # uint32, as protobuf keeps the low 32 bits of a uint32 field's longer varint.
        got, ends = decode_varints(data)
        np.testing.assert_array_equal(got, values.astype(np.uint32))
        np.testing.assert_array_equal(ends, np.flatnonzero(data < 0x80))
        # Up to three bytes each (the path most replies take), lengths mixed.
        short = RNG.integers(0, 2**21, size=500) >> RNG.integers(0, 21, size=500)
        encoded = pb.Infos()
        encoded.cleaned.extend(short.tolist())
        raw = encoded.SerializeToString()
        got, _ = decode_varints(np.frombuffer(raw[3:], dtype=np.uint8))  # tag, 2-byte length
        np.testing.assert_array_equal(got, short)
        with self.assertRaises(WireFormatError):
            decode_varints(np.array([0x80], dtype=np.uint8))  # ends inside a varint

    def test_encode_step_is_what_protobuf_writes(self) -> None:
        for request_id, handle, actions in ((1, 1, b"\x00"), (2**33, 2**50, bytes(range(5)) * 60),
                                            (7, 300, b""), (200, 0, b"\x01\x02"),
                                            (2**14, 5, bytes(200))):
            want = pb.Request(request_id=request_id,
                              step=pb.StepRequest(handle=handle, actions=actions))
            self.assertEqual(encode_step(request_id, handle, actions), want.SerializeToString())
            encoder = StepEncoder(handle, len(actions))
            self.assertEqual(encoder(request_id, actions), want.SerializeToString())
            other = actions + b"\x03"  # not the handle's count: still what protobuf writes
            self.assertEqual(encoder(request_id, other), pb.Request(
                request_id=request_id, step=pb.StepRequest(handle=handle, actions=other))
                .SerializeToString())


class CompiledReplyReaderTest(FastReaderTest):
    """The same checks through the compiled reply reader (_reply_reader.so), which reads a
    whole reply in one call: what the client takes for every reply the server writes."""

    def setUp(self) -> None:
        if compiled_reader.reply_reader is None:
            self.skipTest("no compiled reader")

    def read_frame(self, data: bytearray) -> tuple:
        head, read = read_reply(data, SHAPE, head_payload(data))
        self.assertEqual(head, read_head(memoryview(data)), "the head as read_head reads it")
        self.assertIsNotNone(read, "a reply as the server writes it is read whole")
        batch, seeds_applied = read
        fields = {f.name: getattr(batch, f.name) for f in dataclasses.fields(batch)}
        return head[0], head[1], fields, seeds_applied

    def test_what_it_does_not_read_is_refused_not_misread(self) -> None:
        # The head is read and the batch left to the Python path (which refuses it too,
        # FastReaderTest), for each shape the server never writes.
        twice = pb.Infos(cleaned=[1, 2]).SerializeToString() * 2  # a metric sent twice
        message = pb.Batch(num_copies=2, observations=bytes(36))
        infos_tag = pb.Batch.DESCRIPTOR.fields_by_name["infos"].number << 3 | 2
        raw = message.SerializeToString() + bytes([infos_tag, len(twice)]) + twice
        unpacked = bytes([0x08, 2, 0x12, 36]) + bytes(36) + bytes([0x20, 1, 0x20, 0])
        short = pb.Batch(num_copies=3, observations=bytes(36)).SerializeToString()
        for name, batch_bytes in (("a metric twice", raw), ("unpacked flags", unpacked),
                                  ("observations of 2 copies for 3", short)):
            with self.subTest(name):
                step = bytes([0x0A, len(batch_bytes)]) + batch_bytes  # StepResponse.batch
                frame = bytearray([0x08, 5, 0x6A, len(step)]) + step
                head, read = read_reply(frame, SHAPE, RESPONSE_STEP)
                self.assertEqual(head, read_head(memoryview(frame)))
                self.assertIsNone(read)
        # Cut short: not even the head.
        cut = bytearray(pb.Response(request_id=1, step=pb.StepResponse(batch=batch(2)))
                        .SerializeToString())[:-3]
        self.assertIsNone(read_reply(cut, SHAPE, RESPONSE_STEP))
        with self.assertRaises(WireFormatError):
            read_head(memoryview(cut))

    def test_an_error_reply_is_left_to_protobuf(self) -> None:
        data = bytearray(pb.Response(request_id=4, error=pb.Error(message="no"))
                         .SerializeToString())
        head, read = read_reply(data, SHAPE, RESPONSE_STEP)
        self.assertEqual(head[:2], (4, RESPONSE_ERROR))
        self.assertIsNone(read)

    def test_each_reply_has_arrays_of_its_own(self) -> None:
        arrays = []
        for _ in range(2):
            message = batch(8, finals=2)
            fields = self.fast(pb.Response(request_id=1, step=pb.StepResponse(batch=message)))[2]
            arrays.append([fields["rewards"], fields["terminated"], fields["final_copies"],
                           *fields["infos"].values(), *fields["final_infos"].values()])
        for first in arrays[0]:
            for second in arrays[1]:
                self.assertFalse(np.shares_memory(first, second))


    def test_threads_reading_replies_at_once_each_get_their_own(self) -> None:
        # The reader keeps one out array for the offsets it reports: two threads reading
        # replies of different sizes at once must each get theirs (Gymnasium users step
        # envs from several threads).
        replies = [(bytearray(pb.Response(request_id=1, step=pb.StepResponse(
            batch=batch(count, finals))).SerializeToString()), batch(count, finals))
            for count, finals in ((3, 0), (2000, 7))]
        replies = [(data, read_reply(data, SHAPE, RESPONSE_STEP)[1][0]) for data, _ in replies]
        failures: list = []

        def read_many(data: bytearray, want: object) -> None:
            for _ in range(2000):
                got = read_reply(data, SHAPE, RESPONSE_STEP)[1][0]
                if not (np.array_equal(got.rewards, want.rewards) and
                        np.array_equal(got.final_copies, want.final_copies) and
                        np.array_equal(got.infos["steps"], want.infos["steps"])):
                    failures.append(len(data))
                    return

        # Threads switched as often as the interpreter can, so that one runs between
        # another's call and its reading of the offsets on every run, not only under load.
        interval = sys.getswitchinterval()
        sys.setswitchinterval(1e-6)
        try:
            threads = [threading.Thread(target=read_many, args=reply) for reply in replies]
            for thread in threads:
                thread.start()
            for thread in threads:
                thread.join()
        finally:
            sys.setswitchinterval(interval)
        self.assertEqual(failures, [])


def head_payload(data: bytearray) -> int:
    return read_head(memoryview(data))[1]


class NumpyInfosReaderTest(FastReaderTest):
    """The same checks with the metrics decoded by numpy, the path taken where the compiled
    reader (_reply_reader.so) is not built, and for what it declines."""

    def setUp(self) -> None:
        self.compiled = compiled_reader.infos_reader
        compiled_reader.infos_reader = None

    def tearDown(self) -> None:
        compiled_reader.infos_reader = self.compiled


class CompiledInfosReaderTest(unittest.TestCase):
    def test_the_build_tree_has_it(self) -> None:
        # CMake builds it beside the package: the client must not quietly fall back to numpy.
        if not os.environ.get("SVC_PYTHON_DIR"):
            self.skipTest("not run from the CMake build (SVC_PYTHON_DIR unset)")
        self.assertIsNotNone(compiled_reader.infos_reader, "svc_client/_reply_reader.so not loaded")
        self.assertIsNotNone(compiled_reader.reply_reader, "svc_read_reply not loaded")

    def test_declines_what_the_server_does_not_write(self) -> None:
        if compiled_reader.infos_reader is None:
            self.skipTest("no compiled reader")
        data = np.frombuffer(bytearray(pb.Infos(cleaned=[1, 2]).SerializeToString() * 2),
                             dtype=np.uint8)  # the same metric twice
        self.assertIsNone(compiled_reader.infos_reader(data, 0, data.size, 2))
        cut = np.frombuffer(bytearray(pb.Infos(cleaned=[300]).SerializeToString()[:-1]),
                            dtype=np.uint8)  # ends inside the field
        self.assertIsNone(compiled_reader.infos_reader(cut, 0, cut.size, 1))
        odd = bytearray(pb.Infos(coverage=[0.5]).SerializeToString())
        odd[1] = 7  # a double metric of 7 bytes
        odd = np.frombuffer(odd[:-1], dtype=np.uint8)
        self.assertIsNone(compiled_reader.infos_reader(odd, 0, odd.size, 1))
        # What it reads matches protobuf (the other tests), and skips unknown fields.
        known = pb.Infos(cleaned=[5, 2**31], coverage=[0.25, 1.0]).SerializeToString()
        unknown = bytes([0xF8, 0x07, 0x05, 0xFA, 0x07, 0x02, 0x01, 0x02])  # fields 127
        data = np.frombuffer(bytearray(unknown + known), dtype=np.uint8)
        got = compiled_reader.infos_reader(data, 0, data.size, 2)
        self.assertIsNotNone(got)
        np.testing.assert_array_equal(got["cleaned"], [5, 2**31])
        np.testing.assert_array_equal(got["coverage"], [0.25, 1.0])
        np.testing.assert_array_equal(got["steps"], [0, 0])


if __name__ == "__main__":
    unittest.main()
