"""Exceptions of the svc Python client.

Every failure the client reports is an :class:`SvcError` carrying the protocol's error
``code`` (by name, as in ``svc.proto``'s ``Error.Code``) and the ``field`` at fault, so a
caller can tell "my config is wrong" (``INVALID_ARGUMENT``, ``field="config.height"``)
from "the server is gone" (:class:`SvcTimeout`) without parsing messages. The code-specific
subclasses also derive from the matching Python built-in where one exists, so
``except ValueError`` catches a bad configuration as a Python user expects.
"""

from __future__ import annotations

from typing import Dict, Type

__all__ = [
    "SvcError",
    "InvalidArgumentError",
    "NotFoundError",
    "PermissionDeniedError",
    "ResourceExhaustedError",
    "FailedPreconditionError",
    "UnimplementedError",
    "InternalError",
    "UnauthenticatedError",
    "SvcTimeout",
    "ProtocolError",
    "ProtocolVersionError",
    "ResetNeeded",
    "error_from_code",
]


class SvcError(Exception):
    """A request failed; ``code`` says why, ``field`` names the culprit (or is empty)."""

    default_code = "UNKNOWN"

    def __init__(self, message: str, code: str | None = None, field: str = "") -> None:
        self.code: str = code or self.default_code
        self.field: str = field
        self.message: str = message
        text = f"{self.code}: {message}"
        if field:
            text += f" (field: {field})"
        super().__init__(text)


class InvalidArgumentError(SvcError, ValueError):
    """A value is malformed or out of range (a bad config field, a bad action)."""

    default_code = "INVALID_ARGUMENT"


class NotFoundError(SvcError, LookupError):
    """The handle or copy does not exist on this server (e.g. after a server restart)."""

    default_code = "NOT_FOUND"


class PermissionDeniedError(SvcError):
    """The handle belongs to another client."""

    default_code = "PERMISSION_DENIED"


class ResourceExhaustedError(SvcError):
    """A server limit (copies, handles, message size) would be passed."""

    default_code = "RESOURCE_EXHAUSTED"


class FailedPreconditionError(SvcError):
    """The request is valid but not now, e.g. stepping an ended copy with autoreset off."""

    default_code = "FAILED_PRECONDITION"


class UnimplementedError(SvcError, NotImplementedError):
    """The server does not know this kind of request."""

    default_code = "UNIMPLEMENTED"


class InternalError(SvcError):
    """A bug in the server; worth a report."""

    default_code = "INTERNAL"


class UnauthenticatedError(SvcError):
    """The server wants CurveZMQ credentials this client did not give."""

    default_code = "UNAUTHENTICATED"


class SvcTimeout(SvcError, TimeoutError):
    """No answer within the deadline: the server is dead, absent, frozen or too busy.

    The client has already dropped its socket; the next call opens a fresh one and says
    hello again (the Lazy Pirate pattern), so a restarted server is picked up.
    """

    default_code = "DEADLINE_EXCEEDED"


class ProtocolError(SvcError):
    """The peer answered something that is not protocol v1 (or not the expected reply)."""

    default_code = "INTERNAL"


class ProtocolVersionError(ProtocolError, FailedPreconditionError):
    """Client and server speak different protocol versions; found at connect, not later."""

    default_code = "FAILED_PRECONDITION"


class ResetNeeded(RuntimeError):
    """step() or render() before the first reset(), as Gymnasium's order checks report."""


_BY_CODE: Dict[str, Type[SvcError]] = {
    cls.default_code: cls
    for cls in (
        InvalidArgumentError,
        NotFoundError,
        PermissionDeniedError,
        ResourceExhaustedError,
        FailedPreconditionError,
        UnimplementedError,
        InternalError,
        UnauthenticatedError,
    )
}


def error_from_code(code: str, message: str, field: str = "") -> SvcError:
    """Builds the exception class for a server Error code (unknown codes get SvcError)."""
    cls = _BY_CODE.get(code, SvcError)
    return cls(message, code=code, field=field)
