"""Keyword arguments -> ``svc.v1.EnvConfig``: the environment's configuration by field name.

Users write ``SvcEnv(height=12, generator="rooms", collision="bump")``, the names of ``EnvConfig``
in svc.proto (and of docs/world.md, Configuration). This module maps them onto the message, so a
typo is a ``TypeError`` naming the field here, not a silently ignored keyword, and a value that
cannot even be encoded is an ``InvalidArgumentError`` naming ``config.<field>``, the same error (and
field) the server gives for values out of range.
"""

from __future__ import annotations

import difflib
import os
from typing import Any, Dict, Mapping

import numpy as np
from google.protobuf.descriptor import FieldDescriptor

from ._proto import pb
from .errors import InvalidArgumentError

__all__ = ["config_fields", "make_config"]

_FIELDS: Dict[str, FieldDescriptor] = {f.name: f for f in pb.EnvConfig.DESCRIPTOR.fields}
# Extra names accepted beside the message's own fields.
_ALIASES = ("map_file",)
_UINT32_MAX = 2**32 - 1


def config_fields() -> list[str]:
    """Every configuration name ``SvcEnv(**config)`` accepts, in svc.proto order."""
    return list(_FIELDS) + list(_ALIASES)


def _enum_value(name: str, field: FieldDescriptor, value: Any) -> int:
    """Accepts "rooms", "ROOMS", "GENERATOR_ROOMS" or the number; the prefix is the enum's."""
    enum = field.enum_type
    if isinstance(value, bool):
        raise InvalidArgumentError(f"{name} must be a name, got {value!r}", field=f"config.{name}")
    if isinstance(value, int):
        if value in enum.values_by_number and value != 0:
            return value
        raise InvalidArgumentError(f"{name}={value} is not a value of {enum.name}",
                                   field=f"config.{name}")
    if not isinstance(value, str):
        raise InvalidArgumentError(f"{name} must be a string, got {type(value).__name__}",
                                   field=f"config.{name}")
    # The value names share a prefix: GENERATOR_, OBSERVATION_MODE_, COLLISION_.
    prefix = os.path.commonprefix([v.name for v in enum.values]).rsplit("_", 1)[0] + "_"
    wanted = value.strip().upper()
    for candidate in (wanted, prefix + wanted):
        v = enum.values_by_name.get(candidate)
        if v is not None and v.number != 0:
            return v.number
    choices = [v.name[len(prefix):].lower() for v in enum.values if v.number != 0]
    raise InvalidArgumentError(f"{name}={value!r} is not one of {', '.join(choices)}",
                               field=f"config.{name}")


def _set(config: Any, name: str, value: Any) -> None:
    field = _FIELDS[name]
    where = f"config.{name}"
    if field.type == FieldDescriptor.TYPE_ENUM:
        setattr(config, name, _enum_value(name, field, value))
    elif field.type == FieldDescriptor.TYPE_UINT32:
        if isinstance(value, (bool, np.bool_)):
            raise InvalidArgumentError(f"{name} must be an integer, got {value!r}", field=where)
        if not isinstance(value, int):  # numpy integers, or floats that are whole numbers
            try:
                as_int = int(value)
            except (TypeError, ValueError):
                as_int = None
            if as_int is None or as_int != value:
                raise InvalidArgumentError(f"{name} must be an integer, got {value!r}", field=where)
            value = as_int
        if not 0 <= value <= _UINT32_MAX:
            raise InvalidArgumentError(f"{name}={value} is out of range", field=where)
        setattr(config, name, int(value))
    elif field.type == FieldDescriptor.TYPE_DOUBLE:
        if isinstance(value, (bool, np.bool_)):
            raise InvalidArgumentError(f"{name} must be a number, got {value!r}", field=where)
        try:
            setattr(config, name, float(value))
        except (TypeError, ValueError):
            raise InvalidArgumentError(f"{name} must be a number, got {value!r}",
                                       field=where) from None
    elif field.type == FieldDescriptor.TYPE_BYTES:
        if isinstance(value, str):  # a text map written inline
            value = value.encode("utf-8")
        if not isinstance(value, (bytes, bytearray, memoryview)):
            raise InvalidArgumentError(f"{name} must be bytes, got {type(value).__name__}",
                                       field=where)
        setattr(config, name, bytes(value))
    else:  # pragma: no cover - svc.proto has no other kinds in EnvConfig
        setattr(config, name, value)


def make_config(owner: str, options: Mapping[str, Any]) -> Any:
    """Builds an EnvConfig from keyword arguments; ``None`` values mean "server default".

    ``map_file=path`` reads the file and sends its bytes as ``map_data`` (the server may be
    on another machine). Giving a map without a generator selects ``generator="file"``,
    since a map the user drew and then ignored would surprise everyone.
    """
    known = set(config_fields())
    for name in options:
        if name not in known:
            close = difflib.get_close_matches(name, known, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise TypeError(f"{owner}() got an unknown configuration field {name!r}{hint} "
                            f"(known: {', '.join(config_fields())})")
    config = pb.EnvConfig()
    values = {k: v for k, v in options.items() if v is not None}
    if "map_file" in values:
        if "map_data" in values:
            raise InvalidArgumentError("give map_file or map_data, not both",
                                       field="config.map_data")
        path = values.pop("map_file")
        try:
            with open(os.fspath(path), "rb") as f:
                values["map_data"] = f.read()
        except OSError as exc:
            raise InvalidArgumentError(f"cannot read map_file {path!r}: {exc.strerror}",
                                       field="config.map_data") from exc
    if "map_data" in values and "generator" not in values:
        values["generator"] = "file"
    for name, value in values.items():
        _set(config, name, value)
    return config
