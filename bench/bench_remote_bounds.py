"""What one oversized request costs `lemmo robot serve`: the server's peak memory before and after a client sends a
60 MB request frame (a perceive carrying 12 million numbers), the server in another process on loopback.

Before the frame limit (`lemmo.robots.remote.protocol.MAX_REQUEST_BYTES`) the server read and parsed the whole
frame; with it, ZeroMQ drops the connection at the frame's header. Prints one line.
"""

from __future__ import annotations

import json
import multiprocessing
import resource
import socket
import threading
import time

REQUEST_NUMBERS = 12_000_000


def _peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def _serve(port: int, said) -> None:
    """The robot's computer: a server whose robot is never opened (the frame is refused before any session)."""
    from lemmo.robots.remote.server import RobotServer

    server = RobotServer(lambda scene, seed: None, "none", port, "127.0.0.1", 2.0)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    said.put(_peak_rss_mb())
    said.get()  # the frame was sent
    time.sleep(2.0)
    said.put(_peak_rss_mb())


def main() -> None:
    import zmq

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    spawn = multiprocessing.get_context("spawn")
    said = spawn.Queue()
    server = spawn.Process(target=_serve, args=(port, said))
    server.start()
    before_mb = said.get(timeout=60)
    client = zmq.Context().socket(zmq.DEALER)
    client.setsockopt(zmq.LINGER, 0)
    client.connect(f"tcp://127.0.0.1:{port}")
    params = {"what": "time_s", "numbers": [0.5] * REQUEST_NUMBERS}
    payload = json.dumps({"kind": "request", "id": 1, "method": "perceive", "params": params}).encode()
    client.send(payload)
    time.sleep(0.5)
    said.put("sent")
    after_mb = said.get(timeout=60)
    server.terminate()
    print(
        f"a {len(payload) / 1e6:.0f} MB request frame: server peak RSS {before_mb:.0f} MB before, {after_mb:.0f} MB after"
    )


if __name__ == "__main__":
    main()
