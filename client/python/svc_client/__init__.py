"""svc_client: Gymnasium-style Python clients for svc-server (protocol v1).

    from svc_client import SvcEnv
    with SvcEnv("tcp://127.0.0.1:5555", seed=1, height=12, width=12) as env:
        obs, info = env.reset()
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

Needs Debian's python3-zmq, python3-protobuf and python3-numpy, and the generated
``svc.v1.svc_pb2`` beside this package: ``pip install --no-build-isolation ./client/python``
generates it, and so does the CMake build, into ``<build>/python``. With gymnasium
installed, importing this package registers ``"svc/SmartVacuum-v1"`` (``ENV_ID``).
``svc_client.sb3.SvcVecEnv`` is a Stable-Baselines3 VecEnv (importing it needs SB3 and
PyTorch; importing this package does not).
"""

import importlib as _importlib

try:  # one clear message instead of a ModuleNotFoundError deep inside the package
    for _module in ("zmq", "google.protobuf", "numpy"):
        _importlib.import_module(_module)
except ImportError as _exc:  # pragma: no cover - depends on the interpreter
    raise ImportError(
        f"svc_client needs pyzmq, protobuf and numpy ({_module} is missing): on Debian run "
        "it with /usr/bin/python3 after 'apt-get install python3-zmq python3-protobuf "
        "python3-numpy' (a pyenv or venv python3 does not see Debian's packages)") from _exc

from ._proto import PROTOCOL_VERSION
from .config import config_fields
from .curve import CurveKeys
from .env import SvcEnv
from .errors import (FailedPreconditionError, InternalError, InvalidArgumentError,
                     NotFoundError, PermissionDeniedError, ProtocolError, ProtocolVersionError,
                     ResetNeeded, ResourceExhaustedError, SvcError, SvcTimeout,
                     UnauthenticatedError, UnimplementedError)
from .registration import ENV_ID
from .registration import register as _register
from .spaces import HAVE_GYMNASIUM
from .transport import DEFAULT_ADDRESS, Connection
from .vector_env import SvcVectorEnv
from .vocabulary import (ACTIONS, CELL_KINDS, INFO_KEYS, MEMORY_KINDS, METRICS, Action, CellKind,
                         Metric, memory_planes)

__version__ = "0.1.0"

_register()

#: Action numbers (docs/world.md, Actions), from svc.proto's Action.
_ACTION_NUMBERS = {a.name: a.number for a in ACTIONS}
UP, LEFT, RIGHT, DOWN, STOP = (_ACTION_NUMBERS[n] for n in ("UP", "LEFT", "RIGHT", "DOWN", "STOP"))

__all__ = [
    "SvcEnv", "SvcVectorEnv", "Connection", "CurveKeys", "DEFAULT_ADDRESS", "PROTOCOL_VERSION", "INFO_KEYS",
    "METRICS", "Metric", "CELL_KINDS", "CellKind", "MEMORY_KINDS", "ACTIONS", "Action",
    "memory_planes",
    "HAVE_GYMNASIUM", "ENV_ID", "config_fields", "SvcError", "SvcTimeout", "InvalidArgumentError",
    "NotFoundError", "PermissionDeniedError", "ResourceExhaustedError",
    "FailedPreconditionError", "UnimplementedError", "InternalError", "UnauthenticatedError",
    "ProtocolError", "ProtocolVersionError", "ResetNeeded", "UP", "LEFT", "RIGHT", "DOWN",
    "STOP", "__version__",
]
