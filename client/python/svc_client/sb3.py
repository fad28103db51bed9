"""``SvcVecEnv``: a Stable-Baselines3 ``VecEnv`` over one server handle of N copies.

SB3's own ``DummyVecEnv`` of N ``SvcEnv`` pays one network round trip per copy per step;
this class steps all N copies with one request (``step_async`` sends it, ``step_wait``
receives the reply), as the server serves them. It follows SB3's conventions, as
``DummyVecEnv`` does for Gymnasium envs:

* the server resets an ended copy in the same step (autoreset ``same_step``): ``dones[i]``
  is terminated or truncated, the observation returned is the new episode's first, and
  ``infos[i]`` holds the ended episode's last observation (``"terminal_observation"``),
  ``"TimeLimit.truncated"`` (truncated and not terminated), the world's metrics (docs/world.md, Infos and metrics) of the ended
  episode and ``"episode"`` (``r``, ``l``, ``t``, as SB3's Monitor writes them, so SB3
  logs ``ep_rew_mean`` without a wrapper); ``reset_infos[i]`` the new episode's first info;
* ``seed(s)`` makes the next ``reset()`` re-seed copy i with s + i (``set_options`` takes
  nothing: the copies have no reset options);
* observations are writable arrays, views of the received message (no copy), so PyTorch
  takes them without its "not writable" warning.

The copies live on the server, not in this process, so ``get_attr`` serves the attributes
every copy shares (spaces, ``render_mode``, ``server_spec``, ...), ``env_method`` calls
``render``, ``reset`` and ``get_wrapper_attr``, and anything else - ``set_attr`` included -
is an ``AttributeError`` saying why.

``OneHotCells`` is a features extractor for ``observation="cells"``: the kinds are
categories, so a policy learns from them one-hot far sooner than from their numbers.

Importing this module needs Stable-Baselines3 (and so Gymnasium and PyTorch); importing
``svc_client`` does not.
"""

from __future__ import annotations

import time
import warnings
from typing import Any, Dict, Iterable, List, Optional, Sequence, Type, Union

import numpy as np

try:
    import gymnasium
    import torch
    from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
    from stable_baselines3.common.vec_env.base_vec_env import (VecEnv, VecEnvIndices,
                                                               VecEnvObs, VecEnvStepReturn)
except ImportError as _exc:  # pragma: no cover - depends on the machine
    raise ImportError(
        "svc_client.sb3 needs Stable-Baselines3 2.x with Gymnasium and PyTorch (on Debian 12: "
        "apt-get install python3-torch python3-pandas python3-matplotlib python3-cloudpickle, "
        "and stable_baselines3 and gymnasium on PYTHONPATH); the rest of svc_client does not"
    ) from _exc

from ._proto import pb
from .batch import DecodedBatch
from .config import make_config
from .curve import CurveKeys
from .errors import ResetNeeded, SvcError
from .handle import HandleOwner, RemoteHandle
from .transport import DEFAULT_ADDRESS, Connection, PendingCall
from .vocabulary import INFO_KEYS

__all__ = ["SvcVecEnv", "OneHotCells"]

#: What ``get_attr`` serves: attributes every copy of the handle shares.
SHARED_ATTRIBUTES = ("render_mode", "observation_space", "action_space", "metadata",
                     "server_spec", "action_names", "reward_range", "max_steps", "handle",
                     "spec")
#: What ``env_method`` calls on copies.
COPY_METHODS = ("render", "reset", "get_wrapper_attr")


class SvcVecEnv(HandleOwner, VecEnv):
    """``num_envs`` copies of one configuration on the server at ``address``, stepped by one
    request; copy i is seeded with ``seed + i`` (``None``: a random seed).

    ``**config`` are EnvConfig's fields, as for ``SvcEnv`` (``height=12, width=12,
    collision="bump"``). ``timeout`` (s) bounds every call; ``curve``: CurveZMQ keys;
    ``render_mode="rgb_array"`` lets ``render()`` tile the copies' Figure 3 pictures.
    """

    def __init__(self, address: str = DEFAULT_ADDRESS, num_envs: int = 1,
                 seed: Optional[int] = None, *, timeout: float = 10.0,
                 render_mode: Optional[str] = None, curve: Optional[CurveKeys] = None,
                 **config: Any) -> None:
        self._connection: Optional[Connection] = None
        self._handle: Optional[RemoteHandle] = None
        self._pending: Optional[PendingCall] = None
        self.closed = True  # until the handle exists
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs must be a positive integer, got {num_envs!r}")
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        env_config = make_config(type(self).__name__, config)
        spec = self._open_handle(address, timeout, curve, env_config, num_envs, seed,
                                 pb.AUTORESET_MODE_SAME_STEP,
                                 map_file=config.get("map_file")).spec
        #: The server's EnvSpec (svc.v1.EnvSpec): shapes, bounds, the config in force.
        self.server_spec: Any = spec
        self.action_names = tuple(spec.action_names)
        self.reward_range = (float(spec.reward_min), float(spec.reward_max))
        self.max_steps = int(spec.max_steps)
        self.spec = None  # no gymnasium registry entry behind the copies
        self.render_mode = render_mode
        observation_space = gymnasium.spaces.Box(
            low=int(spec.observation_low), high=int(spec.observation_high),
            shape=self._handle.observation_shape, dtype=np.uint8)
        action_space = gymnasium.spaces.Discrete(int(spec.num_actions))
        super().__init__(num_envs, observation_space, action_space)
        self._t_start = time.time()
        self._needs_reset = True
        self.closed = False

    # -- SB3's VecEnv ---------------------------------------------------------------------

    def reset(self) -> VecEnvObs:
        """Resets every copy, with the seeds of the last ``seed()`` if any (used once)."""
        self._drain()
        batch = self._reset_copies(list(range(self.num_envs)), list(self._seeds))
        self._reset_seeds()
        self._reset_options()
        self.reset_infos = _info_dicts(batch.infos, step=False)
        self._needs_reset = False
        return batch.observations

    def step_async(self, actions: np.ndarray) -> None:
        """Sends one step of every copy and returns at once."""
        if self._needs_reset:
            raise ResetNeeded("call reset() before stepping")
        if self._pending is not None:
            raise RuntimeError("step_async() called again before step_wait()")
        actions = np.asarray(actions)
        if actions.ndim == 2 and actions.shape[1] == 1:  # (n, 1), as SB3 keeps Discrete ones
            actions = actions.reshape(-1)
        assert self._handle is not None
        self._pending = self._handle.send_step(RemoteHandle.to_actions(actions, self.num_envs))

    def step_wait(self) -> VecEnvStepReturn:
        """The reply to step_async(): observations, rewards, dones and infos of every copy."""
        if self._pending is None:
            raise RuntimeError("step_wait() without a step_async()")
        pending, self._pending = self._pending, None
        assert self._handle is not None
        batch = self._handle.receive_step(pending)
        dones = batch.terminated | batch.truncated
        infos = _info_dicts(batch.infos, step=True)
        if batch.final_copies.size:
            finals = _info_dicts(batch.final_infos, step=True)
            elapsed = round(time.time() - self._t_start, 6)
            for j, copy in enumerate(batch.final_copies.tolist()):
                info = finals[j]
                info["TimeLimit.truncated"] = bool(batch.truncated[copy]
                                                   and not batch.terminated[copy])
                info["terminal_observation"] = batch.final_observations[j]
                info["episode"] = {"r": round(info["return"], 6), "l": info["steps"],
                                   "t": elapsed}
                self.reset_infos[copy] = {key: infos[copy][key] for key in INFO_KEYS}
                infos[copy] = info
        return batch.observations, batch.rewards, dones, infos

    def seed(self, seed: Optional[int] = None) -> Sequence[Union[None, int]]:
        """The next reset() re-seeds copy i with seed + i (SB3's rule; None: a random s)."""
        return super().seed(seed)

    def set_options(self, options: Optional[Union[List[Dict], Dict]] = None) -> None:
        """The copies take no reset options: anything but empty ones is a ValueError."""
        given = options if isinstance(options, list) else [options or {}]
        if any(given):
            raise ValueError("SvcVecEnv copies take no reset options (the configuration is "
                             "fixed when the SvcVecEnv is made); got " + repr(options))
        super().set_options(options)

    def close(self) -> None:
        """Closes the handle and the connection; safe to call twice."""
        if getattr(self, "closed", True):
            return
        self.closed = True
        try:
            self._drain()
        finally:
            self._close_handle()

    def get_images(self) -> Sequence[Optional[np.ndarray]]:
        """Every copy's Figure 3 picture (one render request each)."""
        if self.render_mode != "rgb_array":
            warnings.warn(f"The render mode is {self.render_mode}, but this method assumes it "
                          "is `rgb_array` to obtain images.")
            return [None for _ in range(self.num_envs)]
        return self._render(range(self.num_envs))

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> List[Any]:
        """An attribute every copy shares, once per index (see SHARED_ATTRIBUTES)."""
        targets = list(self._get_indices(indices))
        if attr_name not in SHARED_ATTRIBUTES:
            raise AttributeError(
                f"SvcVecEnv: the copies live on the server and have no attribute "
                f"{attr_name!r} here; get_attr serves {', '.join(SHARED_ATTRIBUTES)}")
        return [getattr(self, attr_name) for _ in targets]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        """Always an AttributeError: a copy's configuration is fixed when it is made."""
        raise AttributeError(
            f"SvcVecEnv: cannot set {attr_name!r}: the copies live on the server and their "
            "configuration is fixed when they are made; make a new SvcVecEnv with it")

    def env_method(self, method_name: str, *method_args: Any, indices: VecEnvIndices = None,
                   **method_kwargs: Any) -> List[Any]:
        """``render`` (each copy's picture, None without a render mode), ``reset`` (those
        copies, ``seed=`` as SvcEnv.reset takes it: (obs, info) each) or
        ``get_wrapper_attr(name)``; anything else is an AttributeError."""
        targets = list(self._get_indices(indices))
        if method_name == "render" and not method_args and not method_kwargs:
            return self._render(targets) if self.render_mode == "rgb_array" else \
                [None] * len(targets)
        if method_name == "get_wrapper_attr":
            return [self.get_attr(*method_args, **method_kwargs)[0] for _ in targets]
        if method_name == "reset":
            return self._reset_some(targets, *method_args, **method_kwargs)
        raise AttributeError(
            f"SvcVecEnv: the copies live on the server; env_method calls "
            f"{', '.join(COPY_METHODS)} on them, not {method_name!r}")

    def env_is_wrapped(self, wrapper_class: Type[gymnasium.Wrapper],
                       indices: VecEnvIndices = None) -> List[bool]:
        """False for every copy: no Gymnasium wrapper sits on the server's copies (the
        ``"episode"`` info SB3's Monitor would add is in the infos already)."""
        return [False for _ in self._get_indices(indices)]

    # -- the server's side ----------------------------------------------------------------

    def _reset_copies(self, copies: List[int], seeds: List[Optional[int]]) -> DecodedBatch:
        """Resets ``copies``, copies[k] with seeds[k] (None: its own random stream next)."""
        assert self._handle is not None
        everyone = copies == list(range(self.num_envs))
        return self._handle.reset_each(seeds, None if everyone else copies)

    def _reset_some(self, targets: List[int], seed: Optional[int] = None,
                    options: Optional[Dict[str, Any]] = None) -> List[Any]:
        if options:
            raise ValueError(f"SvcVecEnv copies take no reset options, got {sorted(options)}")
        self._drain()
        seeds: List[Optional[int]] = [None if seed is None else int(seed) for _ in targets]
        batch = self._reset_copies(targets, seeds)
        infos = _info_dicts(batch.infos, step=False)
        for i in targets:
            self.reset_infos[i] = infos[i]
        return [(batch.observations[i], infos[i]) for i in targets]

    def _render(self, copies: Iterable[int]) -> List[np.ndarray]:
        self._drain()
        assert self._handle is not None
        return [self._handle.render(int(i)) for i in copies]

    def _drain(self) -> None:
        """Takes the reply of a step still in flight (a reset or render cancels it)."""
        if self._pending is None or self._handle is None:
            return
        pending, self._pending = self._pending, None
        try:
            self._handle.receive_step(pending)
        except SvcError:
            pass  # the step is cancelled: its error goes with it



class OneHotCells(BaseFeaturesExtractor):
    """Each cell kind of an ``observation="cells"`` observation one-hot, flattened:
    ``PPO("MlpPolicy", venv, policy_kwargs=dict(features_extractor_class=OneHotCells))``.
    The number of kinds is the observation space's high + 1 (CELL_ROBOT + 1 = 6)."""

    def __init__(self, observation_space: gymnasium.spaces.Box) -> None:
        kinds = int(np.max(observation_space.high)) + 1
        super().__init__(observation_space, int(np.prod(observation_space.shape)) * kinds)
        self.kinds = kinds

    def forward(self, observations: "torch.Tensor") -> "torch.Tensor":
        # SB3 hands a non-image Box over as floats: the kinds' numbers, exactly.
        kinds = torch.nn.functional.one_hot(observations.long(), self.kinds)
        return kinds.flatten(1).float()


def _info_dicts(arrays: Dict[str, np.ndarray], step: bool) -> List[Dict[str, Any]]:
    """One dict of the world's metrics (Python numbers) per copy, as SvcEnv's info; a step's
    also holds ``"TimeLimit.truncated"``, False until an episode ends (DummyVecEnv's
    layout)."""
    columns = [arrays[key].tolist() for key in INFO_KEYS]
    if not step:
        return [dict(zip(INFO_KEYS, row)) for row in zip(*columns)]
    keys = INFO_KEYS + ("TimeLimit.truncated",)
    return [dict(zip(keys, (*row, False))) for row in zip(*columns)]
