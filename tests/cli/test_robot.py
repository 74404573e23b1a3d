"""`lemmo robot keygen` and `lemmo robot serve`: keys written for both computers, a server that will not listen
beyond loopback without keys, and one that stops cleanly on Ctrl-C after rendering an image."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from lemmo.cli.main import app
from robots.conftest import free_port

runner = CliRunner()
REPO = Path(__file__).resolve().parents[2]
SERVE = [sys.executable, "-c", "import sys; sys.argv[0] = 'lemmo'; from lemmo.cli.main import run; run()"]
SERVE += ["robot", "serve", "--robot", "sim"]


def test_keygen_writes_the_keys_and_says_which_go_to_the_planning_computer(tmp_path):
    pytest.importorskip("zmq")
    result = runner.invoke(app, ["robot", "keygen", str(tmp_path / "keys")])
    assert result.exit_code == 0, result.output
    assert "wrote server.key, server.key_secret, client.key, client.key_secret" in result.output
    assert "client.key_secret" in result.output and "--robot remote:HOST:PORT,KEYS" in " ".join(result.output.split())
    again = runner.invoke(app, ["robot", "keygen", str(tmp_path / "keys")])
    assert again.exit_code == 1 and "--force replaces them" in " ".join(str(again.exception).split())


def test_serve_refuses_another_interface_without_keys_and_any_link_timeout_beyond_a_minute():
    pytest.importorskip("zmq")
    wide = runner.invoke(app, ["robot", "serve", "--robot", "sim", "--port", str(free_port()), "--host", "0.0.0.0"])
    assert wide.exit_code == 1 and "without --keys would obey anyone" in str(wide.exception)
    slow = ["robot", "serve", "--robot", "sim", "--port", "5555", "--link-timeout-ms", "1e9"]
    assert runner.invoke(app, slow).exit_code == 2


@pytest.mark.slow
def test_ctrl_c_after_an_image_request_stops_the_server_cleanly(tmp_path):
    """The renderer the image request made on the worker's thread is closed there (EGL refuses another thread)."""
    pytest.importorskip("zmq")
    from lemmo.robots import open_robot
    from lemmo.robots.remote.keys import generate
    from lemmo.scene import default_scene_path, load_scene

    generate(tmp_path)
    port = free_port()
    env = {**os.environ, "MUJOCO_GL": "egl", "PYTHONUNBUFFERED": "1"}
    command = [*SERVE, "--port", str(port), "--keys", str(tmp_path), "--link-timeout-ms", "5000"]
    server = subprocess.Popen(command, cwd=REPO, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    session = None
    try:
        assert "serving robot 'sim'" in server.stdout.readline()
        session = open_robot(f"remote:127.0.0.1:{port},{tmp_path}", load_scene(default_scene_path("cap")))
        assert session.image().shape == (240, 320, 3)
        server.send_signal(signal.SIGINT)  # the session open, its renderer made
        out, _ = server.communicate(timeout=30)
    finally:
        if session is not None:
            session.link.close()
        server.kill()
        server.wait()
    assert server.returncode == 0, out
    assert "Traceback" not in out and "EGL" not in out and out.rstrip().endswith("stopped"), out
