"""A `lemmo robot serve` of the simulator on a free loopback port, in a thread of the test process."""

from __future__ import annotations

import socket
import threading

import pytest


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def served_sim():
    """(port, server) of the simulator served on loopback; the link timeout is generous, as the test machine's
    cores are shared (a 50 ms silence there is a scheduler's, not a dropped link)."""
    pytest.importorskip("zmq")
    from lemmo.robots import get_robot
    from lemmo.robots.remote import serve

    port = free_port()
    server = serve(get_robot("sim"), None, port, "127.0.0.1", link_timeout_s=2.0)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield port, server
    server.shutdown()
    thread.join(timeout=10)
