#!/usr/bin/env python3
"""step_loop.py: a fixed number of batched steps through SvcVectorEnv and nothing else, for
counting what a step costs the Python client under callgrind (instructions.sh), which the
machine's load cannot change as it changes times; bench/wire/step_loop is the C++ client's.

    step_loop.py ENDPOINT COPIES STEPS [--python-walk | --numpy-metrics | --protobuf]

The replies are read by svc_client's compiled reply reader (compiled_reader, one call a
reply), or walked in Python (reply_decoder) with the metrics read by the compiled Infos reader
(--python-walk) or by numpy (--numpy-metrics: the client where no _reply_reader.so is built),
or by protobuf's parser and decode_batch (--protobuf: the path before svc_client read replies
itself), to compare with.
"""

from __future__ import annotations

import argparse

from client_bench import moves  # the moves bench/wire/step_loop makes
from svc_client import SvcVectorEnv


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("endpoint")
    parser.add_argument("copies", type=int)
    parser.add_argument("steps", type=int)
    variant = parser.add_mutually_exclusive_group()
    variant.add_argument("--python-walk", action="store_true",
                         help="walk the reply in Python (no compiled reply reader)")
    variant.add_argument("--numpy-metrics", action="store_true",
                         help="walk the reply in Python, the metrics decoded by numpy")
    variant.add_argument("--protobuf", action="store_true")
    args = parser.parse_args()
    from svc_client import compiled_reader, reply_decoder

    if args.python_walk or args.numpy_metrics or args.protobuf:
        compiled_reader.reply_reader = None
    if args.numpy_metrics:
        compiled_reader.infos_reader = None
    if args.protobuf:

        def refuse(*_: object) -> None:
            raise reply_decoder.WireFormatError("protobuf's parser asked for")
        reply_decoder.read_batch_payload = refuse
    # Moves only and the world's default configuration, as bench/wire/step_loop.
    actions = moves(args.copies)
    with SvcVectorEnv(args.endpoint, args.copies, seed=100, collision="bump") as envs:
        envs.reset()
        for i in range(args.steps):
            envs.step(actions[i & 7])
    print(f"{args.steps} steps of {args.copies} copies")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
