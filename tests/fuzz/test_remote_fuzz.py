"""Generated messages to `lemmo robot serve` and generated replies to its client: whatever an authenticated client
sends, the server answers with a reply or ignores it, and goes on serving; whatever a server answers, the client
returns a result or raises one of lemmo's errors naming the robot, within the request's deadline."""

from __future__ import annotations

import json
import time

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzz.conftest import EXAMPLES
from lemmo.geometry import Pose
from lemmo.robots.remote import client
from lemmo.robots.remote.client import RemoteSession
from lemmo.robots.remote.keys import client_keys, generate, server_keys
from lemmo.robots.remote.server import RobotServer
from lemmo.scene import default_scene_path, load_scene
from robots.conftest import FakeServer, InstantSession, free_port, opened, reply, serving
from robots.test_remote_server import RawClient

zmq = pytest.importorskip("zmq")
SCENE = default_scene_path("cap").read_text(encoding="utf-8")
METHODS = ["open", "close", "perceive", "outcome", "image", "move_to", "grasp", "release", "push", "twist", "nope"]
NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True), st.integers(-(2**70), 2**70), st.sampled_from([0, 1e308, -0.0])
)
JSON = st.recursive(
    st.none() | st.booleans() | NUMBERS | st.text(max_size=20),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=12), inner, max_size=4),
    max_leaves=20,
)
PARAMS = st.fixed_dictionaries(
    {},
    optional={
        "scene_yaml": st.sampled_from([SCENE, "", "objects: [", "[" * 200, SCENE.replace("cap", "nope")]),
        "seed": NUMBERS,
        "what": st.sampled_from(["time_s", "ee_pose", "is_grasped", "__class__", ""]),
        "robot": st.sampled_from(["arm", "", "x" * 300]) | JSON,
        "position_m": st.lists(NUMBERS, max_size=4),
        "quat_wxyz": st.lists(NUMBERS, max_size=5),
        "speed_m_s": NUMBERS,
        "timeout_s": NUMBERS,
        "force_n": NUMBERS,
        "width_m": NUMBERS,
        "kind": st.sampled_from(["push", "push_together", "twist", "x"]),
        "robots": st.lists(st.sampled_from(["arm", "other"]), max_size=3),
        "direction": st.lists(NUMBERS, max_size=4) | st.lists(st.lists(NUMBERS, max_size=3), max_size=2),
        "until": JSON | st.just({"kind": "any_of", "conditions": [{"kind": "force_above", "threshold": 1.0}] * 50}),
        "limits": st.fixed_dictionaries({"timeout_s": NUMBERS, "force_limit_n": NUMBERS}),
    },
)


def _requests():
    return st.fixed_dictionaries(
        {"kind": st.just("request"), "method": st.sampled_from(METHODS), "params": PARAMS},
        optional={"session": st.none() | st.text(max_size=70), "extra": JSON},
    )


def _messages():
    """Frames as a hostile client sends them: requests of every method with wrong parameters, any JSON, any bytes,
    several frames."""
    payload = st.one_of(
        _requests().map(lambda r: json.dumps(r).encode()),
        JSON.map(lambda v: json.dumps(v).encode()),
        st.binary(max_size=200),
        st.sampled_from([b"[" * 50_000, b'{"kind": "request", "id": 1' + b"}" * 3, b'{"kind": "heartbeat", "x": 1}']),
    )
    return st.lists(payload, min_size=1, max_size=3)


@pytest.mark.parametrize("examples", EXAMPLES)
def test_generated_messages_get_replies_and_the_server_goes_on_serving(tmp_path, tally, examples):
    generate(tmp_path)
    port, keys = free_port(), client_keys(tmp_path)
    server = RobotServer(InstantSession, "instant", port, "127.0.0.1", 2.0, keys=server_keys(tmp_path))
    hostile, probe = RawClient(port, keys), RawClient(port, keys)
    ids = iter(range(1, 10**9))

    def send_and_probe(frames: list[bytes]) -> None:
        frames = [f.replace(b'"kind": "request"', f'"kind": "request", "id": {next(ids)}'.encode(), 1) for f in frames]
        hostile.send(*frames)
        probe.request(next(ids), "perceive", {"what": "time_s"})
        answer = probe.reply(timeout_s=10.0)  # any reply: a result, "no session is open", busy, not the owner
        assert answer["kind"] == "reply" and (answer["error"] is None or "\n" not in answer["error"])

    @settings(max_examples=examples * 4, deadline=None, suppress_health_check=list(HealthCheck))
    @given(_messages())
    def check(frames):
        tally.attempt("robot server", lambda: send_and_probe(frames))

    with serving(server):
        try:
            check()
        finally:
            hostile.close()
            probe.close()
        assert server._worker.is_alive()


def _answers():
    """What a hostile server answers a request with: replies with any result or error, wrong ids, heartbeats only,
    bytes that are not JSON."""
    return st.one_of(
        JSON.map(lambda result: lambda request: [reply(request, result)]),
        st.tuples(st.text(max_size=600), JSON).map(
            lambda t: lambda request: [reply(request, None, error=t[0], error_type=t[1])]
        ),
        st.binary(max_size=100).map(lambda raw: lambda request: [raw]),
        st.just(lambda request: [b'{"kind": "heartbeat"}']),
        st.just(lambda request: [reply({"id": request["id"] + 1}, 1.0)]),
        st.just(lambda request: [reply(request, {"outcome": "success", "message": "", "duration_s": 0.0})]),
        st.just(lambda request: [reply(request, {"height_px": 10**6, "width_px": 10**6, "rgb_base64": "AAAA"})]),
    )


@pytest.mark.parametrize("examples", EXAMPLES)
def test_generated_replies_end_in_a_result_or_a_one_line_error_naming_the_robot(tally, monkeypatch, examples):
    monkeypatch.setattr(client, "REPLY_DEADLINE_S", 0.3)
    answer = {"next": None}

    def respond(request):
        if request["method"] == "open":
            return [reply(request, opened(link_timeout_s=0.2))]
        return answer["next"](request)

    server = FakeServer(respond)
    session = RemoteSession("127.0.0.1", server.port, load_scene(default_scene_path("cap")))
    robot = session.robot
    calls = [
        robot.time_s,
        lambda: robot.ee_pose("arm"),
        lambda: robot.is_grasped("arm"),
        lambda: robot.move_to("arm", Pose(np.array([0.4, 0.0, 0.3])), 0.1, 0.01),
        lambda: robot.grasp("arm", 20.0, 0.01),
        session.image,
        session.outcome,
    ]

    @settings(max_examples=examples * 4, deadline=None, suppress_health_check=list(HealthCheck))
    @given(_answers(), st.sampled_from(range(len(calls))))
    def check(respond_with, call):
        answer["next"] = respond_with
        started = time.monotonic()
        tally.attempt("robot client", calls[call], source="robot at 127.0.0.1")
        assert time.monotonic() - started < 5.0

    try:
        check()
    finally:
        session.link.close()
        server.close()
