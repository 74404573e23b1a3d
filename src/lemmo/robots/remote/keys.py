"""The CURVE keys of a served robot (`lemmo robot keygen DIR`): who may talk to `lemmo robot serve --keys DIR`.

`generate` writes two key pairs into DIR, each file atomically and readable by its owner only (0600):
`server.key` and `server.key_secret` (the robot's computer), `client.key` and `client.key_secret` (the planning
computer). The files are ZeroMQ certificates (`zmq.auth.load_certificate` reads them). The server needs
`server.key_secret` and `client.key`; the planning side needs `client.key_secret` and `server.key`, copied into a
folder of its own (docs/bad_input.md#security). CURVE encrypts every message and authenticates both ends: a
client without the client secret key is refused during the handshake, before any request is read, and a server
without the server secret key cannot pose as the robot.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from lemmo.errors import LemmoError
from lemmo.utils.atomic import atomic_path

SERVER = "server"
CLIENT = "client"
PUBLIC_SUFFIX = ".key"
SECRET_SUFFIX = ".key_secret"
MAX_KEY_FILE_BYTES = 4096
"""A certificate is ~300 bytes; a larger file is refused before it is read."""


class RobotKeyError(LemmoError):
    """A key folder or file is missing, unreadable, too open, or not a ZeroMQ certificate."""


@dataclass(frozen=True)
class ServerKeys:
    """What `lemmo robot serve --keys DIR` needs: its own key pair and the one client public key it accepts.

    Attributes:
        public: the server's public key (Z85, 40 characters).
        secret: the server's secret key.
        client_public: the public key a client must present.
    """

    public: bytes
    secret: bytes
    client_public: bytes


@dataclass(frozen=True)
class ClientKeys:
    """What the planning side needs (`--robot remote:HOST:PORT,DIR`): its key pair and the server's public key.

    Attributes:
        public: the client's public key.
        secret: the client's secret key.
        server_public: the public key the server must prove it holds the secret of.
    """

    public: bytes
    secret: bytes
    server_public: bytes


def curve_needed() -> None:
    """RobotKeyError unless this pyzmq's libzmq can do CURVE (every pyzmq wheel's can)."""
    import zmq

    if not zmq.has("curve"):
        raise RobotKeyError(
            f"this pyzmq's libzmq {zmq.zmq_version()} was built without CURVE: install a pyzmq wheel "
            "(pip install --force-reinstall pyzmq), whose libzmq has it"
        )


def generate(directory: str | Path, force: bool = False) -> list[Path]:
    """Write a server and a client key pair into `directory` (made if missing, 0700).

    Args:
        directory: where the four files go.
        force: replace existing key files (every client holding the old client key is then refused).

    Returns:
        The files written.

    Raises:
        RobotKeyError: CURVE is unavailable, or a key file exists and `force` is not given.
    """
    import zmq

    curve_needed()
    directory = Path(directory).expanduser()
    names = [f"{who}{suffix}" for who in (SERVER, CLIENT) for suffix in (PUBLIC_SUFFIX, SECRET_SUFFIX)]
    existing = [name for name in names if (directory / name).exists()]
    if existing and not force:
        raise RobotKeyError(
            f"{directory}: already holds {', '.join(existing)}; --force replaces them (clients with the old keys "
            "are then refused)"
        )
    directory.mkdir(mode=0o700, parents=True, exist_ok=True)
    written = []
    for who in (SERVER, CLIENT):
        public, secret = zmq.curve_keypair()
        written.append(_write(directory / f"{who}{PUBLIC_SUFFIX}", who, public, None))
        written.append(_write(directory / f"{who}{SECRET_SUFFIX}", who, public, secret))
    return written


def _write(path: Path, who: str, public: bytes, secret: bytes | None) -> Path:
    lines = [
        f"#   lemmo robot {who} {'key pair: keep it secret' if secret else 'public key'}",
        "#   written by lemmo robot keygen; read by zmq.auth.load_certificate",
        "metadata",
        "curve",
        f'    public-key = "{public.decode("ascii")}"',
    ]
    if secret is not None:
        lines.append(f'    secret-key = "{secret.decode("ascii")}"')
    with atomic_path(path, mode=0o600) as tmp:
        tmp.write_text("\n".join(lines) + "\n", encoding="ascii")
    return path


def server_keys(directory: str | Path) -> ServerKeys:
    """The keys `lemmo robot serve --keys DIR` uses: `server.key_secret` and `client.key` in `directory`.

    Raises:
        RobotKeyError: a file is missing, readable by others, or not a certificate (naming it).
    """
    return ServerKeys(*_pair(directory, SERVER, CLIENT))


def client_keys(directory: str | Path) -> ClientKeys:
    """The keys the planning side uses: `client.key_secret` and `server.key` in `directory`.

    Raises:
        RobotKeyError: a file is missing, readable by others, or not a certificate (naming it).
    """
    return ClientKeys(*_pair(directory, CLIENT, SERVER))


def _pair(directory: str | Path, own: str, peer: str) -> tuple[bytes, bytes, bytes]:
    """(public, secret) of `own`'s key pair and `peer`'s public key, from their files in `directory`."""
    directory = Path(directory).expanduser()
    public, secret = _read(directory / f"{own}{SECRET_SUFFIX}", secret=True)
    peer_public, _ = _read(directory / f"{peer}{PUBLIC_SUFFIX}", secret=False)
    return public, secret, peer_public


def _read(path: Path, secret: bool) -> tuple[bytes, bytes]:
    """(public, secret) of one certificate; a secret one must be closed to group and others."""
    import zmq.auth

    curve_needed()
    try:
        status = path.stat()
    except OSError as err:
        raise RobotKeyError(f"{path}: cannot be read ({err.strerror}); lemmo robot keygen DIR writes it") from None
    if status.st_size > MAX_KEY_FILE_BYTES:
        raise RobotKeyError(f"{path}: {status.st_size} bytes; a key file has at most {MAX_KEY_FILE_BYTES}")
    if secret and os.name == "posix" and status.st_mode & 0o077:
        raise RobotKeyError(
            f"{path}: readable by others (mode {status.st_mode & 0o777:o}); a secret key must not be: chmod 600 {path}"
        )
    try:
        public, secret_key = zmq.auth.load_certificate(path)
    except (OSError, ValueError, UnicodeDecodeError) as err:
        raise RobotKeyError(f"{path}: not a ZeroMQ certificate ({' '.join(str(err).split())[:200]})") from None
    if not _is_key(public) or (secret and not _is_key(secret_key)):
        raise RobotKeyError(
            f"{path}: expected a {'secret-key and a ' if secret else ''}public-key of 40 Z85 characters"
        )
    return public, secret_key


def _is_key(key: bytes | None) -> bool:
    """A Z85-encoded 32-byte key."""
    import zmq.utils.z85

    if key is None or len(key) != 40:
        return False
    try:
        return len(zmq.utils.z85.decode(key)) == 32
    except (ValueError, KeyError, TypeError, IndexError):
        return False
