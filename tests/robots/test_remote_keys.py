"""`lemmo robot keygen DIR`: two CURVE key pairs, each file written whole and readable by its owner only; a key
folder that is missing, too open or damaged is an error naming the file."""

from __future__ import annotations

import stat

import pytest

from lemmo.robots.remote.keys import RobotKeyError, client_keys, generate, server_keys

zmq = pytest.importorskip("zmq")


def test_keygen_writes_a_server_and_a_client_key_pair_readable_by_the_owner_only(tmp_path):
    written = generate(tmp_path / "keys")
    assert sorted(p.name for p in written) == ["client.key", "client.key_secret", "server.key", "server.key_secret"]
    assert all(stat.S_IMODE(p.stat().st_mode) == 0o600 for p in written)
    assert stat.S_IMODE((tmp_path / "keys").stat().st_mode) == 0o700
    assert sorted(p.name for p in (tmp_path / "keys").iterdir()) == sorted(p.name for p in written)  # no temp left
    served, planning = server_keys(tmp_path / "keys"), client_keys(tmp_path / "keys")
    assert served.client_public == planning.public and planning.server_public == served.public
    assert zmq.curve_public(served.secret) == served.public and zmq.curve_public(planning.secret) == planning.public
    assert b"secret-key" not in (tmp_path / "keys" / "server.key").read_bytes()  # the public file holds no secret


def test_keygen_does_not_replace_keys_unless_forced(tmp_path):
    generate(tmp_path)
    before = server_keys(tmp_path)
    with pytest.raises(RobotKeyError, match=r"already holds server.key.*--force replaces them"):
        generate(tmp_path)
    generate(tmp_path, force=True)
    assert server_keys(tmp_path).public != before.public


def test_a_secret_key_others_may_read_is_refused(tmp_path):
    generate(tmp_path)
    (tmp_path / "client.key_secret").chmod(0o644)
    with pytest.raises(RobotKeyError, match=r"client.key_secret: readable by others \(mode 644\).*chmod 600"):
        client_keys(tmp_path)


@pytest.mark.parametrize(
    "damage, says",
    [
        (None, r"server.key_secret: cannot be read \(No such file or directory\); lemmo robot keygen DIR writes it"),
        (b"x" * 5000, "5000 bytes; a key file has at most 4096"),
        (b"metadata\ncurve\n", "not a ZeroMQ certificate"),
        (b'curve\n    public-key = "short"\n    secret-key = "short"\n', "expected a secret-key and a public-key"),
    ],
    ids=["missing", "huge", "no-key", "short-key"],
)
def test_a_damaged_key_file_is_an_error_naming_it(tmp_path, damage, says):
    generate(tmp_path)
    path = tmp_path / "server.key_secret"
    path.unlink()
    if damage is not None:
        path.write_bytes(damage)
        path.chmod(0o600)
    with pytest.raises(RobotKeyError, match=says):
        server_keys(tmp_path)
