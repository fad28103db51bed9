#!/usr/bin/env python3
"""PPO in PyTorch on svc-server, in one file (CleanRL's style): read it top to bottom.

    PYTHONPATH=<build>/python /usr/bin/python3 ppo_torch.py --address tcp://127.0.0.1:5555 \
        --total-steps 200000 --plot ppo_curve.png

All copies live on one server handle (SvcVectorEnv): one request steps them all, and the
server resets an ended copy in the same step (autoreset "same_step"). The policy is a small
MLP over the observation (the cell kinds in view, one-hot). Progress is printed after every update; at
the end the policy and a random walk (uniform over the four moves) each play one episode on
every held-out map (seeds --eval-seed + i, never trained on), and the learning curve is
saved as a picture beside the random walk's level. The last line is JSON, for scripts.

Needs Debian's python3-torch, python3-numpy and python3-matplotlib; no Gymnasium.
"""

from __future__ import annotations

import argparse
import json
import time
from typing import Callable, Dict, List, Optional

import numpy as np
import torch
from torch import nn
from torch.distributions import Categorical

from svc_client import DEFAULT_ADDRESS, SvcVectorEnv


def parse_args(argv: Optional[List[str]] = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--address", default=DEFAULT_ADDRESS, help="svc-server endpoint")
    p.add_argument("--seed", type=int, default=1, help="training maps and torch's seed")
    p.add_argument("--total-steps", type=int, default=200_000, help="env steps to train")
    p.add_argument("--num-envs", type=int, default=16, help="copies stepped per request")
    p.add_argument("--num-steps", type=int, default=64, help="steps per copy per rollout")
    p.add_argument("--lr", type=float, default=2.5e-3, help="Adam's learning rate")
    p.add_argument("--gamma", type=float, default=0.95)
    p.add_argument("--gae-lambda", type=float, default=0.9)
    p.add_argument("--update-epochs", type=int, default=4)
    p.add_argument("--minibatches", type=int, default=4)
    p.add_argument("--clip-coef", type=float, default=0.2)
    p.add_argument("--ent-coef", type=float, default=0.01)
    p.add_argument("--vf-coef", type=float, default=0.5)
    p.add_argument("--max-grad-norm", type=float, default=0.5)
    p.add_argument("--reward-scale", type=float, default=0.1,
                   help="rewards are multiplied by this for learning (a STOP can cost -60)")
    p.add_argument("--hidden", type=int, default=64, help="units per hidden layer")
    p.add_argument("--eval-episodes", type=int, default=64, help="held-out maps")
    p.add_argument("--eval-seed", type=int, default=900_000, help="first held-out map seed")
    p.add_argument("--plot", default="ppo_curve.png", help="learning curve picture (PNG)")
    p.add_argument("--torch-threads", type=int, default=1)
    # The task: small rooms, walls as bumps (a wall ends nothing, so only cleaning pays),
    # a short episode; any EnvConfig field could be passed the same way.
    p.add_argument("--height", type=int, default=12)
    p.add_argument("--width", type=int, default=12)
    p.add_argument("--max-steps", type=int, default=100)
    p.add_argument("--view-radius", type=int, default=2)
    p.add_argument("--frames", type=int, default=1)
    p.add_argument("--collision", choices=("bump", "terminate"), default="bump")
    p.add_argument("--observation", choices=("cells", "gray"), default="cells",
                   help="cells: the cell kinds, one-hot for the network; gray: grey / 255")
    args = p.parse_args(argv)
    if args.num_envs * args.num_steps % args.minibatches:
        p.error("--num-envs x --num-steps must be a multiple of --minibatches")
    return args


def env_config(args: argparse.Namespace) -> Dict[str, object]:
    return dict(height=args.height, width=args.width, max_steps=args.max_steps,
                view_radius=args.view_radius, frames=args.frames, collision=args.collision,
                observation=args.observation)


def layer(inputs: int, outputs: int, std: float = np.sqrt(2)) -> nn.Linear:
    """CleanRL's initialisation: orthogonal weights, zero biases."""
    linear = nn.Linear(inputs, outputs)
    nn.init.orthogonal_(linear.weight, std)
    nn.init.constant_(linear.bias, 0.0)
    return linear


class Agent(nn.Module):
    """An actor and a critic, each a two-layer tanh MLP over the flattened observation."""

    def __init__(self, observation_size: int, actions: int, hidden: int) -> None:
        super().__init__()
        self.critic = nn.Sequential(layer(observation_size, hidden), nn.Tanh(),
                                    layer(hidden, hidden), nn.Tanh(), layer(hidden, 1, 1.0))
        self.actor = nn.Sequential(layer(observation_size, hidden), nn.Tanh(),
                                   layer(hidden, hidden), nn.Tanh(),
                                   layer(hidden, actions, 0.01))

    def value(self, x: torch.Tensor) -> torch.Tensor:
        return self.critic(x).squeeze(-1)

    def act(self, x: torch.Tensor, action: Optional[torch.Tensor] = None):
        dist = Categorical(logits=self.actor(x))
        if action is None:
            action = dist.sample()
        return action, dist.log_prob(action), dist.entropy(), self.value(x)


def as_input(obs: np.ndarray, kinds: int) -> torch.Tensor:
    """uint8[N, ...] -> float[N, features]: each cell kind one-hot (``kinds`` of them), or
    grey levels / 255 when ``kinds`` is 0. The arrays are writable views of the reply, so
    torch takes them without a copy or a warning."""
    x = torch.from_numpy(obs).reshape(obs.shape[0], -1)
    if kinds:
        return nn.functional.one_hot(x.long(), kinds).reshape(obs.shape[0], -1).float()
    return x.float().div_(255.0)


def evaluate(args: argparse.Namespace, policy: Callable[[np.ndarray], np.ndarray]
             ) -> Dict[str, float]:
    """One episode on each held-out map (copy i: seed eval_seed + i); the mean metrics."""
    n = args.eval_episodes
    with SvcVectorEnv(args.address, n, seed=args.eval_seed, autoreset_mode="same_step",
                      **env_config(args)) as envs:
        obs, _ = envs.reset(seed=args.eval_seed)
        finished: Dict[int, Dict[str, float]] = {}
        while len(finished) < n:
            obs, _, terminated, truncated, infos = envs.step(policy(obs))
            for i in np.flatnonzero(terminated | truncated):
                if i not in finished:  # the first episode of copy i: map eval_seed + i
                    finished[int(i)] = {k: float(infos["final_info"][k][i])
                                        for k in ("dirt_cleaned", "return", "efficiency")}
    return {k: float(np.mean([f[k] for f in finished.values()])) for k in
            ("dirt_cleaned", "return", "efficiency")}


def save_plot(path: str, curve: List[Dict[str, float]], random_walk: Dict[str, float],
              learned: Dict[str, float]) -> None:
    import matplotlib
    matplotlib.use("Agg")  # files only, no display
    import matplotlib.pyplot as plt

    steps = [c["steps"] for c in curve]
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(steps, [c["dirt_cleaned"] for c in curve], label="PPO, training maps")
    ax.axhline(random_walk["dirt_cleaned"], color="grey", linestyle="--",
               label=f"random walk, held-out maps ({random_walk['dirt_cleaned']:.3f})")
    ax.axhline(learned["dirt_cleaned"], color="tab:green", linestyle=":",
               label=f"PPO, held-out maps ({learned['dirt_cleaned']:.3f})")
    ax.set_xlabel("environment steps")
    ax.set_ylabel("dirt cleaned (share of the dirt)")
    ax.set_title("PPO (PyTorch) on svc-server")
    ax.legend(loc="lower right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv: Optional[List[str]] = None) -> int:
    args = parse_args(argv)
    torch.manual_seed(args.seed)
    torch.set_num_threads(args.torch_threads)
    rng = np.random.default_rng(args.seed)
    envs = SvcVectorEnv(args.address, args.num_envs, seed=args.seed,
                        autoreset_mode="same_step", **env_config(args))
    n, t_max = args.num_envs, args.num_steps
    # Cell kinds 0 .. observation_high (svc_client.CELL_KINDS), or grey levels.
    kinds = int(envs.server_spec.observation_high) + 1 if args.observation == "cells" else 0
    obs_size = int(np.prod(envs.single_observation_space.shape)) * max(kinds, 1)
    agent = Agent(obs_size, int(envs.single_action_space.n), args.hidden)
    optimizer = torch.optim.Adam(agent.parameters(), lr=args.lr, eps=1e-5)

    # The rollout's storage, reused from update to update.
    observations = torch.zeros((t_max, n, obs_size))
    actions = torch.zeros((t_max, n), dtype=torch.long)
    log_probs = torch.zeros((t_max, n))
    rewards = torch.zeros((t_max, n))
    dones = torch.zeros((t_max, n))
    values = torch.zeros((t_max, n))

    obs, _ = envs.reset(seed=args.seed)
    next_obs, next_done = as_input(obs, kinds), torch.zeros(n)
    updates = max(1, args.total_steps // (n * t_max))
    curve: List[Dict[str, float]] = []
    steps, start = 0, time.monotonic()
    for update in range(1, updates + 1):
        # Linear learning-rate decay to 0, as CleanRL does.
        optimizer.param_groups[0]["lr"] = args.lr * (1.0 - (update - 1.0) / updates)
        ended: List[float] = []
        for t in range(t_max):
            observations[t], dones[t] = next_obs, next_done
            with torch.no_grad():
                action, log_prob, _, value = agent.act(next_obs)
            actions[t], log_probs[t], values[t] = action, log_prob, value
            obs, reward, terminated, truncated, infos = envs.step(action.numpy())
            done = terminated | truncated
            rewards[t] = torch.from_numpy(reward) * args.reward_scale
            next_obs, next_done = as_input(obs, kinds), torch.from_numpy(done.astype(np.float32))
            if done.any():
                ended += infos["final_info"]["dirt_cleaned"][done].tolist()
        steps += n * t_max

        # Generalised advantage estimation; an ended copy's next observation belongs to a
        # new episode, so it is not bootstrapped from.
        with torch.no_grad():
            next_value = agent.value(next_obs)
            advantages = torch.zeros_like(rewards)
            last = torch.zeros(n)
            for t in reversed(range(t_max)):
                not_done = 1.0 - (next_done if t == t_max - 1 else dones[t + 1])
                following = next_value if t == t_max - 1 else values[t + 1]
                delta = rewards[t] + args.gamma * following * not_done - values[t]
                last = delta + args.gamma * args.gae_lambda * not_done * last
                advantages[t] = last
            returns = advantages + values

        b_obs = observations.reshape(-1, obs_size)
        b_actions, b_log_probs = actions.reshape(-1), log_probs.reshape(-1)
        b_advantages, b_returns = advantages.reshape(-1), returns.reshape(-1)
        batch = n * t_max
        minibatch = batch // args.minibatches
        for _ in range(args.update_epochs):
            order = torch.from_numpy(rng.permutation(batch))
            for begin in range(0, batch, minibatch):
                idx = order[begin:begin + minibatch]
                _, new_log_prob, entropy, new_value = agent.act(b_obs[idx], b_actions[idx])
                ratio = (new_log_prob - b_log_probs[idx]).exp()
                adv = b_advantages[idx]
                adv = (adv - adv.mean()) / (adv.std() + 1e-8)
                policy_loss = torch.max(-adv * ratio, -adv * ratio.clamp(
                    1 - args.clip_coef, 1 + args.clip_coef)).mean()
                value_loss = 0.5 * ((new_value - b_returns[idx]) ** 2).mean()
                loss = policy_loss - args.ent_coef * entropy.mean() + args.vf_coef * value_loss
                optimizer.zero_grad()
                loss.backward()
                nn.utils.clip_grad_norm_(agent.parameters(), args.max_grad_norm)
                optimizer.step()

        if ended:
            curve.append({"steps": steps, "dirt_cleaned": float(np.mean(ended))})
        elapsed = time.monotonic() - start
        print(f"update {update}/{updates}: {steps} steps, {steps / elapsed:.0f} steps/s, "
              f"{len(ended)} episodes ended, dirt_cleaned "
              f"{np.mean(ended) if ended else float('nan'):.3f}, loss {loss.item():.3f}",
              flush=True)
    envs.close()
    train_seconds = time.monotonic() - start

    def learned_policy(obs: np.ndarray) -> np.ndarray:
        with torch.no_grad():
            return agent.act(as_input(obs, kinds))[0].numpy()

    walker = np.random.default_rng(args.eval_seed)
    learned = evaluate(args, learned_policy)
    random_walk = evaluate(args, lambda obs: walker.integers(0, 4, size=obs.shape[0]))
    save_plot(args.plot, curve, random_walk, learned)
    print(f"held-out maps ({args.eval_episodes}): PPO dirt_cleaned {learned['dirt_cleaned']:.3f}"
          f", random walk {random_walk['dirt_cleaned']:.3f}; plot: {args.plot}")
    print(json.dumps({"steps": steps, "train_seconds": round(train_seconds, 1),
                      "steps_per_s": round(steps / train_seconds), "ppo": learned,
                      "random_walk": random_walk, "plot": args.plot}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
