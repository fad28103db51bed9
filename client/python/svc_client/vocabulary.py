"""The environment's vocabulary, from svc.proto's descriptors: metrics, cell kinds, actions
and their moves, and the planes of the memory observation.

svc.proto defines them once for every language (the fields of ``Infos``, the values of
``Cell`` with their options ``rgb`` and ``gray``, the values of ``Action`` with their options
``row_offset`` and ``col_offset``, the options of ``OBSERVATION_MODE_MEMORY``); this module
reads them from the generated ``svc_pb2``, so a new metric or colour reaches Python without a
change here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Tuple

import numpy as np
from google.protobuf.descriptor import FieldDescriptor

from ._proto import pb

__all__ = ["Metric", "METRICS", "INFO_KEYS", "CellKind", "CELL_KINDS", "MEMORY_KINDS", "Action",
           "ACTIONS", "memory_planes"]

_DTYPES = {FieldDescriptor.CPPTYPE_UINT32: np.uint32, FieldDescriptor.CPPTYPE_DOUBLE: np.float64}


@dataclass(frozen=True)
class Metric:
    """One of the metrics (docs/world.md, Infos and metrics): its ``name`` there and in
    ``info``, the ``field`` of ``svc.v1.Infos`` it travels in, and its numpy ``dtype``."""

    name: str
    field: str
    dtype: Any


@dataclass(frozen=True)
class CellKind:
    """A cell kind: its ``name`` (``"HEAVY_DIRT"``), its ``number`` in ``cells`` observations,
    its colour ``rgb`` in renders and ``rgb`` observations, its level ``gray`` in ``gray``
    observations."""

    name: str
    number: int
    rgb: Tuple[int, int, int]
    gray: int


@dataclass(frozen=True)
class Action:
    """An action: its ``name`` (``"UP"``), its ``number`` in ``step()``, and the change of the
    robot's row (row 0 is the top of the map) and column it makes; (0, 0) for STOP."""

    name: str
    number: int
    row_offset: int
    col_offset: int


def _metric(field: Any) -> Metric:
    spec_name = field.GetOptions().Extensions[pb.spec_name]
    return Metric(spec_name or field.name, field.name, _DTYPES[field.cpp_type])


def _cell_kind(value: Any) -> CellKind:
    options = value.GetOptions()
    rgb = options.Extensions[pb.rgb]
    return CellKind(value.name[len("CELL_"):], value.number,
                    ((rgb >> 16) & 0xFF, (rgb >> 8) & 0xFF, rgb & 0xFF), options.Extensions[pb.gray])


#: The metrics (docs/world.md, Infos and metrics), in svc.proto's order.
METRICS: Tuple[Metric, ...] = tuple(_metric(f) for f in pb.Infos.DESCRIPTOR.fields)
#: Their names: the keys of every ``info``.
INFO_KEYS: Tuple[str, ...] = tuple(m.name for m in METRICS)
#: The cell kinds, by number.
CELL_KINDS: Tuple[CellKind, ...] = tuple(
    sorted((_cell_kind(v) for v in pb.Cell.DESCRIPTOR.values), key=lambda k: k.number))
#: The planes of one level of observation="memory", in order: "UNKNOWN", then the kinds a
#: cell is stored as ("WALL" .. "VISITED"); plane 6 * level + k is MEMORY_KINDS[k].
MEMORY_KINDS: Tuple[str, ...] = tuple(
    v.name[len("MEMORY_KIND_"):] for v in sorted(pb.MemoryKind.DESCRIPTOR.values,
                                                 key=lambda v: v.number))
#: The actions, by number: the moves UP, LEFT, RIGHT, DOWN, then STOP.
ACTIONS: Tuple[Action, ...] = tuple(sorted(
    (Action(v.name[len("ACTION_"):], v.number, v.GetOptions().Extensions[pb.row_offset],
            v.GetOptions().Extensions[pb.col_offset]) for v in pb.Action.DESCRIPTOR.values),
    key=lambda a: a.number))

_MEMORY = pb.ObservationMode.DESCRIPTOR.values_by_name["OBSERVATION_MODE_MEMORY"].GetOptions()
_MOVES = sum(1 for a in ACTIONS if a.row_offset or a.col_offset)


def memory_planes(levels: int, compass: bool = False) -> int:
    """The planes of observation="memory" with ``memory_levels=levels``: a plane per memory
    kind at each level, the summaries (reachable known dirt, frontier), and with
    ``memory_compass=1`` the compass's, for each target a plane per move and its distance."""
    planes = len(MEMORY_KINDS) * levels + _MEMORY.Extensions[pb.summary_planes]
    if compass:
        planes += _MEMORY.Extensions[pb.compass_targets] * (_MOVES + 1)
    return planes
