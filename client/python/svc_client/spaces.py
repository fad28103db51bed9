"""Action and observation spaces: Gymnasium's when it is installed, small stand-ins if not.

The client must work on a bare Debian (python3-numpy, no gymnasium), yet code written for
Gymnasium should not notice the difference. The stand-ins therefore carry the attributes
and methods agents actually use (``n``, ``start``, ``shape``, ``dtype``, ``low``, ``high``,
``nvec``, ``sample()``, ``contains()``, ``seed()``) with Gymnasium's semantics.
"""

from __future__ import annotations

from typing import Any, Optional, Sequence, Tuple

import numpy as np

try:  # pragma: no cover - depends on what is installed
    import gymnasium as _gymnasium
    from gymnasium import spaces as _gym_spaces

    HAVE_GYMNASIUM = True
except ImportError:  # the path that runs on a bare Debian
    _gymnasium = None
    _gym_spaces = None
    HAVE_GYMNASIUM = False

__all__ = ["HAVE_GYMNASIUM", "Discrete", "Box", "MultiDiscrete", "make_discrete", "make_box",
           "make_multi_discrete"]


class _Space:
    """Shared seeding, as Gymnasium's Space: ``seed()`` then ``sample()`` is reproducible."""

    def __init__(self, shape: Tuple[int, ...], dtype: Any, seed: Optional[int] = None) -> None:
        self._shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self.np_random = np.random.default_rng(seed)

    @property
    def shape(self) -> Tuple[int, ...]:
        """The shape of one element (read-only, as in Gymnasium)."""
        return self._shape

    def seed(self, seed: Optional[int] = None) -> list[Optional[int]]:
        """Re-seeds ``sample()``; returns the seed used, as Gymnasium does."""
        self.np_random = np.random.default_rng(seed)
        return [seed]

    def __contains__(self, x: Any) -> bool:
        return self.contains(x)

    def contains(self, x: Any) -> bool:  # pragma: no cover - overridden
        raise NotImplementedError


class Discrete(_Space):
    """The integers ``start .. start + n - 1`` (Gymnasium's ``spaces.Discrete``)."""

    def __init__(self, n: int, seed: Optional[int] = None, start: int = 0) -> None:
        if int(n) <= 0:
            raise ValueError(f"Discrete needs n > 0, got {n}")
        super().__init__((), np.int64, seed)
        self.n = np.int64(n)
        self.start = np.int64(start)

    def sample(self, mask: Optional[np.ndarray] = None) -> np.int64:
        """A uniform element; with ``mask`` (int8[n], 1 = allowed) only allowed ones."""
        if mask is not None:
            allowed = np.flatnonzero(np.asarray(mask, dtype=np.int8) == 1)
            if allowed.size == 0:
                return self.start
            return np.int64(self.start + self.np_random.choice(allowed))
        return np.int64(self.start + self.np_random.integers(int(self.n)))

    def contains(self, x: Any) -> bool:
        """True for an integer (Python, numpy scalar or 0-d integer array) in range."""
        if isinstance(x, (bool, np.bool_)):
            return False
        if isinstance(x, int):
            value = x
        elif isinstance(x, (np.generic, np.ndarray)) and x.shape == () and \
                np.issubdtype(x.dtype, np.integer):
            value = int(x)
        else:
            return False
        return bool(self.start <= value < self.start + self.n)

    def __repr__(self) -> str:
        return f"Discrete({self.n})" if self.start == 0 else f"Discrete({self.n}, start={self.start})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Discrete) and self.n == other.n and self.start == other.start


class Box(_Space):
    """An array of ``shape`` with elements in ``[low, high]`` (Gymnasium's ``spaces.Box``)."""

    def __init__(self, low: Any, high: Any, shape: Optional[Sequence[int]] = None,
                 dtype: Any = np.float32, seed: Optional[int] = None) -> None:
        if shape is None:
            shape = np.shape(low) if np.shape(low) != () else np.shape(high)
        super().__init__(tuple(int(s) for s in shape), dtype, seed)
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()

    def sample(self, mask: None = None) -> np.ndarray:
        """A uniform element (integers inclusive of ``high``, as Gymnasium's Box)."""
        if np.issubdtype(self.dtype, np.integer):
            return self.np_random.integers(self.low, self.high.astype(np.int64) + 1,
                                           size=self.shape).astype(self.dtype)
        return self.np_random.uniform(self.low, self.high, size=self.shape).astype(self.dtype)

    def contains(self, x: Any) -> bool:
        """True for an array of this shape, castable to this dtype, within the bounds."""
        if not isinstance(x, np.ndarray):
            try:
                x = np.asarray(x, dtype=self.dtype)
            except (ValueError, TypeError):
                return False
        return bool(np.can_cast(x.dtype, self.dtype) and x.shape == self.shape
                    and np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self) -> str:
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"

    def __eq__(self, other: object) -> bool:
        return (isinstance(other, Box) and self.shape == other.shape
                and self.dtype == other.dtype and np.array_equal(self.low, other.low)
                and np.array_equal(self.high, other.high))


class MultiDiscrete(_Space):
    """One Discrete per element (Gymnasium's ``spaces.MultiDiscrete``): a vector's actions."""

    def __init__(self, nvec: Sequence[int], dtype: Any = np.int64,
                 seed: Optional[int] = None) -> None:
        self.nvec = np.asarray(nvec, dtype=dtype)
        super().__init__(self.nvec.shape, dtype, seed)

    def sample(self, mask: None = None) -> np.ndarray:
        """A uniform element of every Discrete."""
        return self.np_random.integers(self.nvec).astype(self.dtype)

    def contains(self, x: Any) -> bool:
        """True for an integer array of this shape with ``0 <= x < nvec``."""
        x = np.asarray(x)
        return bool(x.shape == self.shape and np.issubdtype(x.dtype, np.integer)
                    and np.all(x >= 0) and np.all(x < self.nvec))

    def __repr__(self) -> str:
        return f"MultiDiscrete({self.nvec})"


def make_discrete(n: int) -> Any:
    """Gymnasium's Discrete(n) when installed, else the stand-in."""
    if HAVE_GYMNASIUM:  # pragma: no cover
        return _gym_spaces.Discrete(n)
    return Discrete(n)


def make_box(low: int, high: int, shape: Sequence[int], dtype: Any = np.uint8) -> Any:
    """Gymnasium's Box when installed, else the stand-in."""
    if HAVE_GYMNASIUM:  # pragma: no cover
        return _gym_spaces.Box(low=low, high=high, shape=tuple(shape), dtype=dtype)
    return Box(low, high, shape, dtype)


def make_multi_discrete(nvec: Sequence[int]) -> Any:
    """Gymnasium's MultiDiscrete when installed, else the stand-in."""
    if HAVE_GYMNASIUM:  # pragma: no cover
        return _gym_spaces.MultiDiscrete(list(nvec))
    return MultiDiscrete(nvec)
