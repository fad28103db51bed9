"""Episodes on film: animated GIFs of the simulator's Figure 3 view.

svc-agent records any agent itself (`eval --record FILE`) when it can; this module is the
fallback for the one agent Python can drive without svc-agent, the random walk, through the
Python client's render (the server's PNG, decoded by the client to RGB)."""

import os
import random
import sys


def save_gif(frames, path, fps=10):
    """Writes RGB frames (numpy uint8 [H, W, 3] or PIL images) as a looping GIF."""
    from PIL import Image

    images = [f if isinstance(f, Image.Image) else Image.fromarray(f) for f in frames]
    if not images:
        raise ValueError("no frames to write")
    # An adaptive palette per frame keeps the six cell colours exact.
    images = [im.convert("RGB").quantize(colors=16) for im in images]
    images[0].save(path, save_all=True, append_images=images[1:], duration=int(1000 / fps),
                   loop=0, optimize=True)


def record_random_walk(python_dir, endpoint, config, seed, max_frames, path):
    """Plays the random walk (uniform over the four moves, seeded) and films it. Returns None,
    or the reason it could not."""
    if not os.path.isdir(python_dir):
        return f"no Python client at {python_dir}"
    sys.path.insert(0, python_dir)
    try:
        from svc_client import SvcEnv
    except ImportError as e:
        return f"the Python client cannot be imported from {python_dir}: {e}"
    rng = random.Random(seed)
    frames = []
    with SvcEnv(endpoint, render_mode="rgb_array", seed=seed, **config) as env:
        env.reset(seed=seed)
        frames.append(env.render())
        for _ in range(max_frames - 1):
            _, _, terminated, truncated, _ = env.step(rng.randrange(4))
            frames.append(env.render())
            if terminated or truncated:
                break
    save_gif(frames, path)
    return None
