"""The simulated rosbridge (`lemmo robot serve-rosbridge-sim`) under any message: garbage, operations with fields
of any type, gripper goals and pose targets with any numbers. Each gets a `status` reply, an answer, or nothing;
the connection stays open, no traceback is printed, the physics keeps running and a good goal still works."""

from __future__ import annotations

import json
import math

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzz.conftest import EXAMPLES

pytest.importorskip("websockets")
from websockets.sync.client import connect  # noqa: E402

from lemmo.robots.ros2.config import FR3_EXAMPLE, Ros2Config  # noqa: E402
from lemmo.sim.rosbridge import SimRosbridge  # noqa: E402
from lemmo.tasks.cap.scene import random_cap_scene  # noqa: E402

TARGET = "/cartesian_impedance_controller/target_pose"
ACTIONS = ["/fr3_gripper/move", "/fr3_gripper/grasp", "/elsewhere"]
VALUES = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, 0.02, 0.05, -1.0, 1e308, "0.05", None, True, [], {}]),
    st.integers(min_value=-(10**20), max_value=10**20),
)
GOAL_ARGS = st.one_of(
    st.fixed_dictionaries({}, optional={"width": VALUES, "force": VALUES, "speed": VALUES, "epsilon": VALUES}),
    VALUES,
)
POSE = st.fixed_dictionaries(
    {
        "position": st.fixed_dictionaries({k: st.one_of(st.just(v), VALUES) for k, v in zip("xyz", (0.45, 0.0, 0.2))}),
        "orientation": st.fixed_dictionaries({k: st.one_of(st.just(v), VALUES) for k, v in zip("wxyz", (0, 1, 0, 0))}),
    }
)
MESSAGES = st.one_of(
    st.text(max_size=40),
    st.sampled_from(["{", "[" * 50_000, "null", "[1, 2]", '{"op": 3}', '{"op": "subscribe"}']),
    st.builds(
        lambda action, args, goal_id: json.dumps(
            {"op": "send_action_goal", "id": goal_id, "action": action, "args": args}
        ),
        st.sampled_from(ACTIONS),
        GOAL_ARGS,
        st.one_of(st.text(max_size=8), st.integers(), st.none()),
    ),
    st.builds(
        lambda pose, frame: json.dumps(
            {"op": "publish", "topic": TARGET, "msg": {"header": {"frame_id": frame}, "pose": pose}}
        ),
        st.one_of(POSE, VALUES),
        st.sampled_from(["fr3_link0", "elsewhere"]),
    ),
)


@pytest.fixture(scope="module")
def bridge():
    data = yaml.safe_load(FR3_EXAMPLE.read_text())
    served = SimRosbridge(Ros2Config.model_validate(data), random_cap_scene(3, roles=("inner",))).start()
    yield served
    served.close()


def _reply_or_nothing(link) -> None:
    """Drain what the bridge answered: status messages and action results only (no stream is subscribed)."""
    while True:
        try:
            reply = json.loads(link.recv(timeout=0.02))
        except TimeoutError:
            return
        assert reply["op"] in ("status", "action_result"), reply


@pytest.mark.parametrize("examples", EXAMPLES)
def test_any_message_gets_a_status_an_answer_or_nothing_and_the_simulation_goes_on(bridge, tally, capfd, examples):
    with connect(f"ws://127.0.0.1:{bridge.port}", max_size=None) as link:

        @settings(max_examples=examples * 2, deadline=None, suppress_health_check=list(HealthCheck))
        @given(MESSAGES)
        def check(text):
            tally.attempt("rosbridge simulator", lambda: (link.send(text), _reply_or_nothing(link)))

        check()
        link.send(json.dumps({"op": "send_action_goal", "id": "ok", "action": ACTIONS[0], "args": {"width": 0.05}}))
        while (answer := json.loads(link.recv(timeout=10)))["id"] != "ok":
            pass
        assert answer["op"] == "action_result" and answer["values"]["success"], answer
    assert bridge.error is None and not bridge.wait(0.0)
    assert math.isfinite(bridge.world.t_s) and "Traceback" not in capfd.readouterr().err
