"""``SvcVectorEnv``: N copies on one server handle, with Gymnasium 1.x's vector API.

One request steps all N copies and one reply carries all N results (structure-of-arrays on
the wire), which is what makes a remote environment fast enough to train on: the network
round trip is paid once per N steps, not N times. The autoreset modes are Gymnasium 1.x's
and are carried out by the server (docs/world.md, Vector environments); this class only shapes
the reply as Gymnasium's ``SyncVectorEnv`` would (infos as a dict of arrays with ``_key``
masks, ``final_obs``/``final_info`` in same-step mode).
"""

from __future__ import annotations

from typing import Any, Dict, Optional, Sequence, Tuple, Union

import numpy as np

from .batch import DecodedBatch, INFO_KEYS
from .compiled_reader import take
from .config import make_config
from .curve import CurveKeys
from .errors import InvalidArgumentError, ResetNeeded
from .handle import AUTORESET_MODES, HandleOwner, RemoteHandle
from .spaces import HAVE_GYMNASIUM, make_box, make_discrete, make_multi_discrete
from .transport import DEFAULT_ADDRESS, Connection

if HAVE_GYMNASIUM:  # pragma: no cover - gymnasium is not in Debian 12
    import gymnasium.vector

    _VectorBase: Any = gymnasium.vector.VectorEnv
    _GYM_AUTORESET: Any = getattr(gymnasium.vector, "AutoresetMode", None)
else:
    _VectorBase = object
    _GYM_AUTORESET = None

__all__ = ["SvcVectorEnv"]


def _mode_name(mode: Any) -> str:
    """Accepts "next_step"/"same_step"/"disabled" or gymnasium's AutoresetMode member."""
    name = getattr(mode, "name", mode)
    if not isinstance(name, str) or name.lower() not in AUTORESET_MODES:
        raise ValueError(f"autoreset_mode must be one of {', '.join(AUTORESET_MODES)}, "
                         f"got {mode!r}")
    return name.lower()


# Gymnasium's vector info layout, key by key: "cleaned", "_cleaned", "dirt_left", ...
_INFO_AND_MASK_KEYS = tuple(k for key in INFO_KEYS for k in (key, "_" + key))
_infos_in_order = take(INFO_KEYS)
_mask_rows = take(range(len(INFO_KEYS)))  # by index, not by iterating: see compiled_reader.take


def _with_masks(arrays: Dict[str, np.ndarray], all_masks: np.ndarray) -> Dict[str, Any]:
    """Gymnasium's vector info layout: each key's array and a ``_key`` bool mask, from
    ``all_masks`` (one row a key): rows of a copy of it, one allocation and one numpy call,
    and still a mask of its own per key."""
    masks = all_masks.copy()
    values: list = [None] * len(_INFO_AND_MASK_KEYS)
    values[0::2] = _infos_in_order(arrays)
    values[1::2] = _mask_rows(masks)
    return dict(zip(_INFO_AND_MASK_KEYS, values))


class SvcVectorEnv(HandleOwner, _VectorBase):  # type: ignore[misc, valid-type]
    """``num_envs`` copies of one configuration, copy i seeded with ``seed + i``.

    ``autoreset_mode``: ``"next_step"`` (default; the step after an episode ends ignores
    that copy's action and returns its new first observation with reward 0),
    ``"same_step"`` (the ending step returns the new first observation; the last one is
    in ``infos["final_obs"][i]`` and its metrics in ``infos["final_info"]``) or
    ``"disabled"`` (reset ended copies with ``reset(options={"reset_mask": mask})``;
    stepping one is a FailedPreconditionError).
    """

    metadata: Dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 10,
                                "autoreset_mode": "next_step"}

    def __init__(self, address: str = DEFAULT_ADDRESS, num_envs: int = 1,
                 seed: Optional[int] = None, autoreset_mode: Any = "next_step", *,
                 timeout: float = 10.0, render_mode: Optional[str] = None,
                 curve: Optional[CurveKeys] = None, **config: Any) -> None:
        self._connection: Optional[Connection] = None
        self._handle: Optional[RemoteHandle] = None
        self.closed = True  # until the handle exists
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs must be a positive integer, got {num_envs!r}")
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        mode = _mode_name(autoreset_mode)
        env_config = make_config(type(self).__name__, config)
        self.autoreset_mode: str = mode
        self.metadata = dict(self.metadata)
        self.metadata["autoreset_mode"] = (getattr(_GYM_AUTORESET, mode.upper())
                                           if _GYM_AUTORESET is not None else mode)
        self.render_mode = render_mode
        self.num_envs = num_envs
        spec = self._open_handle(address, timeout, curve, env_config, num_envs, seed,
                                 AUTORESET_MODES[mode],
                                 map_file=config.get("map_file")).spec
        shape = self._handle.observation_shape
        self.server_spec: Any = spec
        self.action_names: Tuple[str, ...] = tuple(spec.action_names)
        self.single_action_space = make_discrete(int(spec.num_actions))
        self.single_observation_space = make_box(int(spec.observation_low),
                                                 int(spec.observation_high), shape, np.uint8)
        self.action_space = make_multi_discrete([int(spec.num_actions)] * num_envs)
        self.observation_space = make_box(int(spec.observation_low), int(spec.observation_high),
                                          (num_envs, *shape), np.uint8)
        self._all = np.ones((len(INFO_KEYS), num_envs), dtype=bool)  # every key, every copy
        self._needs_reset = True
        #: Gymnasium's VectorEnv attribute: True after close().
        self.closed = False

    def reset(self, seed: Union[int, Sequence[Optional[int]], None] = None,
              options: Optional[Dict[str, Any]] = None) -> Tuple[np.ndarray, Dict[str, Any]]:
        """Resets all copies, or those of ``options["reset_mask"]`` (bool[num_envs]).

        ``seed`` as Gymnasium's vector envs take it: an int re-seeds copy i with seed + i; a
        list of ``num_envs`` seeds re-seeds copy i with seed[i] (None: not re-seeded), and
        with a mask only the masked copies' entries are used. The result always holds every
        copy's observation and info.
        """
        options = dict(options or {})
        copies: Optional[Sequence[int]] = None
        mask = options.pop("reset_mask", None)
        if options:
            raise ValueError(f"SvcVectorEnv.reset() options: only 'reset_mask', got "
                             f"{sorted(options)}")
        if mask is not None:
            mask = np.asarray(mask, dtype=bool)
            if mask.shape != (self.num_envs,):
                raise ValueError(f"reset_mask must be bool[{self.num_envs}], got {mask.shape}")
            if not mask.any():
                raise ValueError("reset_mask selects no copy")
            copies = np.flatnonzero(mask).tolist()
        assert self._handle is not None
        if seed is None or isinstance(seed, (int, np.integer)):
            batch = self._handle.reset(seed=seed, copies=copies)
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise InvalidArgumentError(
                    f"seed: a list of {self.num_envs} seeds (one per copy), got {len(seeds)}",
                    field="seed")
            if copies is not None:
                seeds = [seeds[i] for i in copies]
            batch = self._handle.reset_each(seeds, copies)
        self._needs_reset = False
        return batch.observations, _with_masks(batch.infos, self._all)

    def step(self, actions: Any) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                          Dict[str, Any]]:
        """Steps every copy: ``actions`` holds one action per copy."""
        if self._needs_reset:
            raise ResetNeeded("call reset() before step()")
        assert self._handle is not None
        batch = self._handle.step(RemoteHandle.to_actions(actions, self.num_envs))
        return (batch.observations, batch.rewards, batch.terminated, batch.truncated,
                self._infos(batch))

    def _infos(self, batch: DecodedBatch) -> Dict[str, Any]:
        infos = _with_masks(batch.infos, self._all)
        if batch.final_copies.size:  # same_step: as Gymnasium's SyncVectorEnv lays it out
            ended = np.zeros(self.num_envs, dtype=bool)
            ended[batch.final_copies] = True
            final_obs = np.full(self.num_envs, None, dtype=object)
            final_info: Dict[str, Any] = {}
            for key in INFO_KEYS:
                full = np.zeros(self.num_envs, dtype=batch.final_infos[key].dtype)
                full[batch.final_copies] = batch.final_infos[key]
                final_info[key] = full
                final_info["_" + key] = ended.copy()
            for j, copy in enumerate(batch.final_copies):
                final_obs[copy] = batch.final_observations[j]
            infos["final_obs"], infos["_final_obs"] = final_obs, ended.copy()
            infos["final_info"], infos["_final_info"] = final_info, ended.copy()
        return infos

    def render(self) -> Optional[Tuple[np.ndarray, ...]]:
        """Every copy's Figure 3 picture (a tuple, as Gymnasium's vector envs return)."""
        if self.render_mode is None:
            return None
        assert self._handle is not None
        return tuple(self._handle.render(i) for i in range(self.num_envs))

    def close(self, **kwargs: Any) -> None:
        """Closes the handle and the connection; safe to call twice."""
        if getattr(self, "closed", True) or self._connection is None:
            return
        self.closed = True
        self._close_handle()

    @property
    def unwrapped(self) -> "SvcVectorEnv":
        """Gymnasium's ``unwrapped``: this is the innermost environment."""
        return self

    def __enter__(self) -> "SvcVectorEnv":
        return self

    def __exit__(self, *exc: object) -> bool:
        self.close()
        return False
