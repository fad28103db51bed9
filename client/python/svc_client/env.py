"""``SvcEnv``: one svc environment on a server, with Gymnasium's single-environment API.

Code written against ``gymnasium.Env`` (reset/step/render/close, the spaces) runs unchanged;
the simulation happens in ``svc-server``. When gymnasium is installed this class *is* a
``gymnasium.Env``, so wrappers and ``check_env`` accept it; otherwise it is a plain class
with the same methods and stand-in spaces (see ``svc_client.spaces``).
"""

from __future__ import annotations

from typing import Any, Dict, Optional, Tuple

import numpy as np

from ._proto import pb
from .batch import info_at
from .config import make_config
from .curve import CurveKeys
from .errors import ResetNeeded
from .handle import HandleOwner, RemoteHandle
from .spaces import HAVE_GYMNASIUM, make_box, make_discrete
from .transport import DEFAULT_ADDRESS, Connection

if HAVE_GYMNASIUM:  # pragma: no cover - gymnasium is not in Debian 12
    import gymnasium

    _EnvBase: Any = gymnasium.Env
else:
    _EnvBase = object

__all__ = ["SvcEnv"]


class SvcEnv(HandleOwner, _EnvBase):  # type: ignore[misc, valid-type]
    """A smart-vacuum-cleaner environment served by ``svc-server`` at ``address``.

    ``**config`` are EnvConfig's fields (``height=12, width=12, max_steps=200, generator="rooms",
    collision="bump", observation="cells"``, ``map_data=bytes`` or ``map_file=path``); unset ones
    take their defaults (docs/world.md, Configuration). ``seed`` seeds the first episode (``None``:
    a random seed); ``reset(seed=s)`` re-seeds later. ``timeout`` (s) bounds every call: a dead
    server raises ``SvcTimeout``, never hangs. ``curve``: CurveZMQ keys
    (``CurveKeys.from_files(...)``) for a server that requires them.

    Stepping an episode that has ended is an error (FailedPreconditionError): call reset().
    Observations are writable arrays, views of the server's reply (no copy; never reused).
    """

    metadata: Dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, address: str = DEFAULT_ADDRESS, render_mode: Optional[str] = None,
                 seed: Optional[int] = None, timeout: float = 10.0, *,
                 curve: Optional[CurveKeys] = None, **config: Any) -> None:
        self._connection: Optional[Connection] = None
        self._handle: Optional[RemoteHandle] = None
        self._closed = True  # until the handle exists
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        env_config = make_config(type(self).__name__, config)  # before any network traffic
        self.render_mode = render_mode
        spec = self._open_handle(address, timeout, curve, env_config, 1, seed,
                                 pb.AUTORESET_MODE_DISABLED,
                                 map_file=config.get("map_file")).spec
        #: The server's EnvSpec (svc.v1.EnvSpec): shapes, bounds, the config in force.
        self.server_spec: Any = spec
        self.action_names: Tuple[str, ...] = tuple(spec.action_names)
        self.action_space = make_discrete(int(spec.num_actions))
        self.observation_space = make_box(int(spec.observation_low), int(spec.observation_high),
                                          self._handle.observation_shape, np.uint8)
        self.reward_range = (float(spec.reward_min), float(spec.reward_max))
        self.max_steps: int = int(spec.max_steps)
        self._needs_reset = True
        self._closed = False

    def reset(self, seed: Optional[int] = None,
              options: Optional[Dict[str, Any]] = None) -> Tuple[np.ndarray, Dict[str, Any]]:
        """Starts a new episode; with ``seed`` the map and start are that seed's."""
        if HAVE_GYMNASIUM:  # pragma: no cover - seeds self.np_random as Gymnasium does
            super().reset(seed=seed)
        if options:
            raise ValueError(f"SvcEnv.reset() takes no options, got {sorted(options)}")
        assert self._handle is not None
        batch = self._handle.reset(seed=seed)
        self._needs_reset = False
        return batch.observations[0], info_at(batch.infos, 0)

    def step(self, action: Any) -> Tuple[np.ndarray, float, bool, bool, Dict[str, Any]]:
        """One move: 0 UP, 1 LEFT, 2 RIGHT, 3 DOWN, 4 STOP."""
        if self._needs_reset:
            raise ResetNeeded("call reset() before step()")
        assert self._handle is not None
        batch = self._handle.step(RemoteHandle.to_actions(action, 1))
        return (batch.observations[0], float(batch.rewards[0]), bool(batch.terminated[0]),
                bool(batch.truncated[0]), info_at(batch.infos, 0))

    def render(self) -> Optional[np.ndarray]:
        """The paper's Figure 3 picture as uint8[H, W, 3] with ``render_mode="rgb_array"``;
        None without a render mode (as Gymnasium does)."""
        if self.render_mode is None:
            return None
        assert self._handle is not None
        return self._handle.render(0)

    def close(self) -> None:
        """Closes the handle and the connection; safe to call twice."""
        if getattr(self, "_closed", True):
            return
        self._closed = True
        self._close_handle()

    @property
    def unwrapped(self) -> "SvcEnv":
        """Gymnasium's ``unwrapped``: this is the innermost environment."""
        return self

    def __enter__(self) -> "SvcEnv":
        return self

    def __exit__(self, *exc: object) -> bool:
        self.close()
        return False

    def __repr__(self) -> str:
        addr = self._connection.address if self._connection else "?"
        return f"SvcEnv<{addr} handle={self._handle.handle if self._handle else '?'}>"
