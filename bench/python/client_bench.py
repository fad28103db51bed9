#!/usr/bin/env python3
"""client_bench: what the Python client costs, against the C++ client and SB3's DummyVecEnv.

    PYTHONPATH=build/python /usr/bin/python3 bench/python/client_bench.py --build build

(a) batched steps: SvcVectorEnv against the C++ client (bench/python/client_rate) on the
    same server, N copies a request, their windows taken in turn so that the machine's load
    hits both alike; also the Python client through protobuf's parser (the path before
    svc_client read replies itself), with the reply walked in Python (reply_decoder: no
    compiled reply reader, the metrics still read by its compiled Infos reader) and with numpy
    decoding the metrics (no _reply_reader.so at all), in the same windows;
(b) where a Python step's time goes at 256 copies: sending, waiting for the reply, reading
    it (compiled_reader, else reply_decoder; and protobuf's parser on the same bytes),
    shaping Gymnasium's infos;
(c) with Stable-Baselines3 (when importable; ../shared/vendor beside the checkout): SvcVecEnv
    against DummyVecEnv of single SvcEnvs at 16 copies, env steps alone and A2C training.

Every figure is the best of a few windows (other work on a shared machine only ever slows a
window down). Readable lines, then one JSON object; the load average is printed with them.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Callable, Dict, Iterator, List, Optional, Tuple

import numpy as np

REPO = Path(__file__).resolve().parents[2]
VENDOR = REPO.parent / "shared" / "vendor"
# The vendored Stable-Baselines3 and Gymnasium (for (c)), when they are beside the checkout:
# on the path before svc_client is imported, so that SvcEnv is a gymnasium.Env.
for _name in ("stable-baselines3-2.4.1", "gymnasium-1.3.0"):
    if (VENDOR / _name).is_dir() and str(VENDOR / _name) not in sys.path:
        sys.path.append(str(VENDOR / _name))

from svc_client import (Connection, SvcEnv, SvcTimeout, SvcVectorEnv,  # noqa: E402
                        compiled_reader, reply_decoder)
from svc_client._proto import pb  # noqa: E402
from svc_client.batch import decode_batch  # noqa: E402
# The SB3 section's task: the learning tests' small maps with bumps (long episodes).
SB3_TASK = dict(height=12, width=12, max_steps=200, collision="bump")


def load_average() -> str:
    with open("/proc/loadavg", encoding="ascii") as f:
        return " ".join(f.read().split()[:3])


@contextmanager
def server(binary: Path) -> Iterator[str]:
    """An svc-server on a free loopback port, stopped on exit."""
    with tempfile.TemporaryDirectory(prefix="client-bench-") as tmp:
        endpoint_file = Path(tmp) / "endpoint"
        process = subprocess.Popen(
            [str(binary), "--bind", "tcp://127.0.0.1:*", "--endpoint-file", str(endpoint_file),
             "--log-level", "warn", "--max-copies-total", "8192"], stdin=subprocess.DEVNULL)
        try:
            deadline = time.monotonic() + 20
            while not (endpoint_file.exists() and endpoint_file.read_text().strip()):
                if time.monotonic() > deadline or process.poll() is not None:
                    raise RuntimeError("svc-server did not start")
                time.sleep(0.02)
            address = endpoint_file.read_text().strip()
            with Connection(address, timeout=0.5, connect=False) as probe:
                while True:
                    try:
                        probe.ping()
                        break
                    except SvcTimeout:
                        if time.monotonic() > deadline:
                            raise
            yield address
        finally:
            process.terminate()
            process.wait(timeout=10)


def moves(copies: int, count: int = 8) -> List[np.ndarray]:
    """Random moves (no STOP, which would measure resets instead of steps): the very moves
    client_rate (and wire_bench) makes, from the same generator. Other moves are other work
    for the server - with 8 vectors repeated, each copy drifts its own way into walls, and a
    wall ends the episode - so only the same moves compare the clients: numpy's generator's
    moves cost the server ~17 % more time a request than these (2026-12-17)."""
    state = 1
    out = []
    for _ in range(count):
        row = np.empty(copies, dtype=np.uint8)
        for i in range(copies):
            state = (state * 1664525 + 1013904223) & 0xFFFFFFFF
            row[i] = (state >> 16) % 4
        out.append(row)
    return out


def window(step: Callable[[int], Any], seconds: float, copies: int) -> Tuple[float, float]:
    """Env steps/s over one window, and this process's CPU µs per call."""
    start, cpu0, n = time.perf_counter(), time.process_time(), 0
    while time.perf_counter() - start < seconds:
        step(n)
        n += 1
    elapsed = time.perf_counter() - start
    return n * copies / elapsed, (time.process_time() - cpu0) * 1e6 / n


class CppClient:
    """bench/python/client_rate: the C++ client stepping its own handle, window by window."""

    def __init__(self, binary: Path, address: str, copies: int) -> None:
        self.process = subprocess.Popen([str(binary), address, str(copies)],
                                        stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                        text=True)
        assert self.process.stdout is not None
        if self.process.stdout.readline().strip() != "ready":
            raise RuntimeError("client_rate did not start")

    def window(self, seconds: float) -> Tuple[float, float]:
        assert self.process.stdin is not None and self.process.stdout is not None
        self.process.stdin.write(f"window {int(seconds * 1000)}\n")
        self.process.stdin.flush()
        rate, cpu = self.process.stdout.readline().split()
        return float(rate), float(cpu)

    def close(self) -> None:
        assert self.process.stdin is not None
        self.process.stdin.write("quit\n")
        self.process.stdin.close()
        self.process.wait(timeout=10)


@contextmanager
def protobuf_parser() -> Iterator[None]:
    """Replies read by protobuf's parser and decode_batch: the client before it read replies
    itself."""
    fast, compiled = reply_decoder.read_batch_payload, compiled_reader.reply_reader

    def refuse(*_: Any) -> Any:
        raise reply_decoder.WireFormatError("benchmark: protobuf's parser")

    reply_decoder.read_batch_payload, compiled_reader.reply_reader = refuse, None
    try:
        yield
    finally:
        reply_decoder.read_batch_payload, compiled_reader.reply_reader = fast, compiled


@contextmanager
def python_walk(numpy_metrics: bool = False) -> Iterator[None]:
    """The client without the compiled reply reader: the reply's fields walked in Python
    (reply_decoder), the metrics read by the compiled Infos reader or (``numpy_metrics``) by
    numpy (the client where no _reply_reader.so is built)."""
    compiled = compiled_reader.reply_reader, compiled_reader.infos_reader
    compiled_reader.reply_reader = None
    if numpy_metrics:
        compiled_reader.infos_reader = None
    try:
        yield
    finally:
        compiled_reader.reply_reader, compiled_reader.infos_reader = compiled


def batched(address: str, client_rate: Path, counts: List[int], seconds: float,
            windows: int) -> List[Dict[str, float]]:
    rows = []
    for n in counts:
        cpp = CppClient(client_rate, address, n)
        envs = SvcVectorEnv(address, n, seed=100)
        envs.reset()
        actions = moves(n)

        def py_step(k: int) -> None:
            envs.step(actions[k & 7])

        runs: Dict[str, List[Tuple[float, float]]] = {"cpp": [], "python": [],
                                                      "python_walk": [], "python_numpy": [],
                                                      "python_protobuf": []}
        try:
            for _ in range(windows):
                runs["cpp"].append(cpp.window(seconds))
                runs["python"].append(window(py_step, seconds, n))
                with python_walk():
                    runs["python_walk"].append(window(py_step, seconds, n))
                with python_walk(numpy_metrics=True):
                    runs["python_numpy"].append(window(py_step, seconds, n))
                with protobuf_parser():
                    runs["python_protobuf"].append(window(py_step, seconds, n))
        finally:
            cpp.close()
            envs.close()
        best = {key: max(values) for key, values in runs.items()}
        # Each round's windows back to back see about the same load: their ratio, the
        # median over the rounds, is steadier than a ratio of bests taken apart.
        paired = {key: float(np.median([p[0] / c[0] for p, c in zip(runs[key], runs["cpp"])]))
                  for key in ("python", "python_walk", "python_numpy", "python_protobuf")}
        row = {"copies": n, "cpp_steps_per_s": best["cpp"][0],
               "python_steps_per_s": best["python"][0],
               "python_protobuf_steps_per_s": best["python_protobuf"][0],
               "python_over_cpp": best["python"][0] / best["cpp"][0],
               "python_protobuf_over_cpp": best["python_protobuf"][0] / best["cpp"][0],
               "python_over_cpp_median_round": paired["python"],
               "python_protobuf_over_cpp_median_round": paired["python_protobuf"],
               "python_walk_steps_per_s": best["python_walk"][0],
               "python_walk_over_cpp": best["python_walk"][0] / best["cpp"][0],
               "python_walk_over_cpp_median_round": paired["python_walk"],
               "cpu_us_per_request_python_walk": best["python_walk"][1],
               "python_numpy_steps_per_s": best["python_numpy"][0],
               "python_numpy_over_cpp": best["python_numpy"][0] / best["cpp"][0],
               "python_numpy_over_cpp_median_round": paired["python_numpy"],
               "cpu_us_per_request_python_numpy": best["python_numpy"][1],
               "cpu_us_per_request_cpp": best["cpp"][1],
               "cpu_us_per_request_python": best["python"][1],
               "cpu_us_per_request_python_protobuf": best["python_protobuf"][1]}
        print(f"(a) {n:5d} copies/request: C++ {row['cpp_steps_per_s']:10.0f} env steps/s, "
              f"Python {row['python_steps_per_s']:10.0f} ({row['python_over_cpp']:.2f}x), "
              f"Python via protobuf's parser {row['python_protobuf_steps_per_s']:10.0f} "
              f"({row['python_protobuf_over_cpp']:.2f}x); median of the rounds' ratios "
              f"{row['python_over_cpp_median_round']:.2f}x and "
              f"{row['python_protobuf_over_cpp_median_round']:.2f}x; client CPU us/request: C++ "
              f"{row['cpu_us_per_request_cpp']:.0f}, Python {row['cpu_us_per_request_python']:.0f}"
              f", via protobuf {row['cpu_us_per_request_python_protobuf']:.0f}", flush=True)
        print(f"    Python walking the reply (no compiled reply reader) "
              f"{row['python_walk_steps_per_s']:10.0f} ({row['python_walk_over_cpp']:.2f}x, "
              f"median round {row['python_walk_over_cpp_median_round']:.2f}x, client CPU "
              f"{row['cpu_us_per_request_python_walk']:.0f} us/request)", flush=True)
        print(f"    Python with numpy's metrics reader (no _reply_reader.so) "
              f"{row['python_numpy_steps_per_s']:10.0f} ({row['python_numpy_over_cpp']:.2f}x, "
              f"median round {row['python_numpy_over_cpp_median_round']:.2f}x, client CPU "
              f"{row['cpu_us_per_request_python_numpy']:.0f} us/request)", flush=True)
        rows.append(row)
    return rows


def best_of(repeats: int, f: Callable[[], None]) -> float:
    """The shortest of ``repeats`` runs of ``f``, in µs."""
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - start)
    return best * 1e6


def breakdown(address: str, copies: int, repeats: int) -> Dict[str, float]:
    """µs of each part of one Python step at ``copies`` copies (the least of ``repeats``)."""
    envs = SvcVectorEnv(address, copies, seed=100)
    envs.reset()
    handle, connection = envs._handle, envs.connection
    assert handle is not None
    actions = moves(copies)
    parts: Dict[str, List[float]] = {"send": [], "wait_and_receive": [], "read_wire": []}
    frame = None
    shape = handle.observation_shape

    def read_reply() -> Any:
        """What the client does with the frame: the compiled reader's one call, else the
        Python walk (the head read again: the call reads it too)."""
        read = compiled_reader.read_reply(frame, shape, reply_decoder.RESPONSE_STEP)
        if read is not None and read[1] is not None:
            return read
        return reply_decoder.read_batch_payload(frame, offset, length, shape)
    for k in range(repeats):
        t0 = time.perf_counter()
        pending = handle.send_step(actions[k & 7])
        t1 = time.perf_counter()
        frame, (_, _, offset, length), _ = connection._receive_frame(pending)
        t2 = time.perf_counter()
        read_reply()
        t3 = time.perf_counter()
        parts["send"].append(t1 - t0)
        parts["wait_and_receive"].append(t2 - t1)
        parts["read_wire"].append(t3 - t2)
    out = {key: float(np.median(values)) * 1e6 for key, values in parts.items()}
    assert frame is not None
    data = frame.bytes

    def protobuf_parse() -> Any:
        response = pb.Response()
        response.ParseFromString(data)
        return response

    parsed = protobuf_parse()
    out["protobuf_parse"] = best_of(repeats, protobuf_parse)
    out["protobuf_decode_batch"] = best_of(
        repeats, lambda: decode_batch(parsed.step.batch, handle.observation_shape))
    batch = connection.receive_batch(handle.send_step(actions[0]), handle.observation_shape)[0]
    out["gymnasium_infos"] = best_of(repeats, lambda: envs._infos(batch))
    out["read_wire_best"] = best_of(repeats, read_reply)
    envs.close()
    print(f"(b) one Python step of {copies} copies, µs (median): send {out['send']:.0f}, "
          f"wait for and receive the reply {out['wait_and_receive']:.0f}, read it "
          f"(svc_client's readers) {out['read_wire']:.0f} (best {out['read_wire_best']:.0f}); "
          f"Gymnasium infos {out['gymnasium_infos']:.0f}; the same reply through protobuf: "
          f"parse {out['protobuf_parse']:.0f} + decode_batch {out['protobuf_decode_batch']:.0f}",
          flush=True)
    return out


def sb3_section(address: str, copies: int, seconds: float, windows: int,
                a2c_steps: int) -> Optional[Dict[str, float]]:
    try:
        import torch
        from stable_baselines3 import A2C
        from stable_baselines3.common.vec_env import DummyVecEnv

        from svc_client.sb3 import SvcVecEnv
    except ImportError as exc:
        print(f"(c) skipped: Stable-Baselines3 is not importable ({exc})")
        return None
    torch.set_num_threads(1)
    ours = SvcVecEnv(address, copies, seed=1, **SB3_TASK)
    ref = DummyVecEnv([lambda i=i: SvcEnv(address, seed=1 + i, **SB3_TASK)
                       for i in range(copies)])
    out: Dict[str, float] = {}
    try:
        for venv in (ours, ref):
            venv.reset()
        actions = [a.astype(np.int64) for a in moves(copies)]
        best = {"svc": 0.0, "dummy": 0.0}
        for _ in range(windows):
            for key, venv in (("svc", ours), ("dummy", ref)):
                rate, _ = window(lambda k, v=venv: v.step(actions[k & 7]), seconds, copies)
                best[key] = max(best[key], rate)
        out["env_steps_per_s_svc_vec_env"] = best["svc"]
        out["env_steps_per_s_dummy_vec_env"] = best["dummy"]
        out["env_steps_svc_over_dummy"] = best["svc"] / best["dummy"]
        train = {"svc": 0.0, "dummy": 0.0}
        for _ in range(2):
            for key, venv in (("svc", ours), ("dummy", ref)):
                model = A2C("MlpPolicy", venv, n_steps=5, seed=0, device="cpu")
                start = time.perf_counter()
                model.learn(a2c_steps)
                train[key] = max(train[key], a2c_steps / (time.perf_counter() - start))
        out["a2c_steps_per_s_svc_vec_env"] = train["svc"]
        out["a2c_steps_per_s_dummy_vec_env"] = train["dummy"]
        out["a2c_svc_over_dummy"] = train["svc"] / train["dummy"]
        # What limits A2C through SvcVecEnv: the step's share of a training step.
        model = A2C("MlpPolicy", ours, n_steps=5, seed=0, device="cpu")
        start = time.perf_counter()
        model.learn(a2c_steps)
        total = time.perf_counter() - start
        out["a2c_env_share"] = (a2c_steps / best["svc"]) / total
    finally:
        ours.close()
        ref.close()
    print(f"(c) SB3, {copies} copies of {SB3_TASK['height']}x{SB3_TASK['width']}: env steps/s "
          f"SvcVecEnv {out['env_steps_per_s_svc_vec_env']:.0f}, DummyVecEnv of SvcEnvs "
          f"{out['env_steps_per_s_dummy_vec_env']:.0f} ({out['env_steps_svc_over_dummy']:.1f}x);"
          f" A2C training steps/s {out['a2c_steps_per_s_svc_vec_env']:.0f} vs "
          f"{out['a2c_steps_per_s_dummy_vec_env']:.0f} ({out['a2c_svc_over_dummy']:.1f}x); "
          f"stepping is {100 * out['a2c_env_share']:.0f} % of A2C's time through SvcVecEnv",
          flush=True)
    return out


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--build", default=str(REPO / "build"),
                        help="the build folder (svc-server, bench/python/client_rate)")
    parser.add_argument("--copies", default="1,16,64,256,1024",
                        help="copies per request for (a), comma-separated")
    parser.add_argument("--window", type=float, default=0.3, help="seconds per window")
    parser.add_argument("--windows", type=int, default=10, help="windows per figure")
    parser.add_argument("--a2c-steps", type=int, default=4000, help="A2C steps per run in (c)")
    parser.add_argument("--no-sb3", action="store_true", help="skip (c)")
    args = parser.parse_args(argv)
    build = Path(args.build)
    print(f"client_bench: load average {load_average()}, {os.cpu_count()} CPUs", flush=True)
    result: Dict[str, Any] = {"load_average_start": load_average()}
    with server(build / "server" / "daemon" / "svc-server") as address:
        counts = [int(c) for c in args.copies.split(",")]
        result["batched"] = batched(address, build / "bench" / "python" / "client_rate",
                                    counts, args.window, args.windows)
        result["breakdown_256"] = breakdown(address, 256, 300)
        if not args.no_sb3:
            result["sb3_16"] = sb3_section(address, 16, args.window, args.windows,
                                           args.a2c_steps)
    result["load_average_end"] = load_average()
    print(f"client_bench: load average {result['load_average_end']} at the end")
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
