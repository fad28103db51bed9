"""CurveZMQ keys: encrypted, authenticated connections to a server off the loopback.

A server that listens on a network names the clients it lets in by their public keys; a
client must know the server's public key. The key files are the ones ``svc-server`` and
the C++ client use (curve/include/svc/curve/keys.h): a key pair file ``NAME.key``
holds the lines ``public <z85>`` and ``secret <z85>``, a public key file ``NAME.pub`` one
Z85 key. Keys are 40 characters of Z85 (32 bytes).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Optional, Tuple

import zmq
from zmq.utils import z85

__all__ = ["CurveKeys", "is_curve_key", "read_key_pair", "read_public_key"]


def is_curve_key(text: str) -> bool:
    """True for 40 characters of Z85 that decode to a 32-byte key."""
    if not isinstance(text, str) or len(text) != 40:
        return False
    try:
        return len(z85.decode(text.encode("ascii"))) == 32
    except (ValueError, KeyError, UnicodeEncodeError):
        return False


def _is_comment(line: str) -> bool:
    # Z85 has '#' in its alphabet, so a key may start with one: a comment is a '#' line
    # that is not a key.
    return line.startswith("#") and not is_curve_key(line)


def _lines(path: str) -> list[Tuple[int, str]]:
    with open(os.fspath(path), encoding="ascii") as f:
        return [(n, line.strip()) for n, line in enumerate(f, 1)
                if line.strip() and not _is_comment(line.strip())]


def read_public_key(path: str) -> str:
    """The Z85 key of a ``NAME.pub`` file; ValueError naming the file and line if bad."""
    lines = _lines(path)
    if len(lines) != 1 or not is_curve_key(lines[0][1]):
        where = f"{path}:{lines[0][0]}" if lines else str(path)
        raise ValueError(f"{where}: expected one 40-character Z85 CurveZMQ public key")
    return lines[0][1]


def read_key_pair(path: str) -> Tuple[str, str]:
    """(public, secret) of a ``NAME.key`` file; ValueError naming the file and line if bad."""
    keys = {}
    for number, line in _lines(path):
        name, _, value = line.partition(" ")
        value = value.strip()
        if name not in ("public", "secret") or not is_curve_key(value):
            raise ValueError(f"{path}:{number}: expected 'public <z85>' or 'secret <z85>'")
        keys[name] = value
    if set(keys) != {"public", "secret"}:
        raise ValueError(f"{path}: a key pair file needs a 'public' and a 'secret' line")
    return keys["public"], keys["secret"]


@dataclass(frozen=True)
class CurveKeys:
    """The server's public key and this client's key pair, all Z85 text."""

    server_public: str
    public: str
    secret: str

    def __post_init__(self) -> None:
        for name in ("server_public", "public", "secret"):
            if not is_curve_key(getattr(self, name)):
                raise ValueError(f"CurveKeys.{name} is not a 40-character Z85 CurveZMQ key")

    @classmethod
    def from_files(cls, server_public_file: str, key_file: Optional[str] = None) -> "CurveKeys":
        """Reads the server's ``.pub`` and this client's ``.key`` (None: a fresh pair, for
        a server that accepts any client key)."""
        server = read_public_key(server_public_file)
        if key_file is None:
            return cls.generate(server)
        public, secret = read_key_pair(key_file)
        return cls(server, public, secret)

    @classmethod
    def generate(cls, server_public: str) -> "CurveKeys":
        """A fresh client key pair for this server."""
        public, secret = zmq.curve_keypair()
        return cls(server_public, public.decode("ascii"), secret.decode("ascii"))

    def apply(self, socket: zmq.Socket) -> None:
        """Makes ``socket`` a CurveZMQ client; call before connect()."""
        socket.setsockopt(zmq.CURVE_SERVERKEY, self.server_public.encode("ascii"))
        socket.setsockopt(zmq.CURVE_PUBLICKEY, self.public.encode("ascii"))
        socket.setsockopt(zmq.CURVE_SECRETKEY, self.secret.encode("ascii"))

    def __repr__(self) -> str:  # never print the secret
        return f"CurveKeys(server_public={self.server_public!r}, public={self.public!r})"
