#!/usr/bin/env python3
"""A random agent against svc-server: the smallest complete use of the Python client.

    PYTHONPATH=<build>/python /usr/bin/python3 random_agent.py --episodes 3 --height 20 --width 20

Each episode ends as the world's rules say (docs/world.md: a wall or STOP terminates,
max_steps truncates); its
summary line is the paper's measure of a good cleaner (dirt cleaned, efficiency, wasted
moves...), so this is also a baseline to beat.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any, Dict, List, Optional

import numpy as np

from svc_client import DEFAULT_ADDRESS, SvcEnv, SvcError

# Configuration flags offered on the command line (any EnvConfig field works from Python).
_INT_FLAGS = ("height", "width", "max_steps", "view_radius", "frames", "cell_px")
_CHOICE_FLAGS = {
    "generator": ("paper", "rooms"),
    "collision": ("terminate", "bump"),
    "observation": ("gray", "rgb", "cells"),
}


def parse_args(argv: Optional[List[str]] = None) -> argparse.Namespace:
    """The command line: where the server is, how many episodes, and the configuration."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--address", default=DEFAULT_ADDRESS, help="svc-server endpoint")
    parser.add_argument("--episodes", type=int, default=3, help="episodes to run")
    parser.add_argument("--seed", type=int, default=None,
                        help="seed of the maps and of the agent (default: random)")
    parser.add_argument("--timeout", type=float, default=10.0, help="seconds per request")
    parser.add_argument("--no-stop", action="store_true",
                        help="never choose STOP (a random STOP ends episodes very early)")
    parser.add_argument("--map-file", default=None, help="a PNG or text map (generator=file)")
    for name in _INT_FLAGS:
        parser.add_argument("--" + name.replace("_", "-"), type=int, default=None,
                            dest=name, help=f"EnvConfig.{name}")
    for name, choices in _CHOICE_FLAGS.items():
        parser.add_argument("--" + name, choices=choices, default=None, help=f"EnvConfig.{name}")
    args = parser.parse_args(argv)
    if args.episodes < 1:
        parser.error("--episodes must be at least 1")
    return args


def summary(episode: int, info: Dict[str, Any], terminated: bool) -> str:
    """One line per episode with its metrics (docs/world.md, Infos and metrics)."""
    end = "terminated" if terminated else "truncated"
    return (f"episode {episode}: {end} steps={info['steps']} return={info['return']:.2f} "
            f"cleaned={info['cleaned']}/{info['initial_dirt']} "
            f"dirt_cleaned={info['dirt_cleaned']:.3f} efficiency={info['efficiency']:.3f} "
            f"wasted_moves={info['wasted_moves']} heavy_entries={info['heavy_entries']} "
            f"collisions={info['collisions']} coverage={info['coverage']:.3f}")


def main(argv: Optional[List[str]] = None) -> int:
    """Runs the episodes; exit status 0, or 1 with the server's error on one line."""
    args = parse_args(argv)
    config = {name: getattr(args, name) for name in (*_INT_FLAGS, *_CHOICE_FLAGS)}
    if args.map_file:
        config["map_file"] = args.map_file
    rng = np.random.default_rng(args.seed)
    try:
        with SvcEnv(args.address, seed=args.seed, timeout=args.timeout, **config) as env:
            actions = env.action_space.n - (1 if args.no_stop else 0)
            for episode in range(args.episodes):
                seed = None if args.seed is None or episode else args.seed
                obs, info = env.reset(seed=seed)
                terminated = truncated = False
                while not (terminated or truncated):
                    obs, _, terminated, truncated, info = env.step(int(rng.integers(actions)))
                print(summary(episode, info, terminated), flush=True)
    except SvcError as exc:
        print(f"random_agent: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
