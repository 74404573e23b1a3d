"""The ros2 robot against a loopback rosbridge in front of the simulator (`lemmo.sim.rosbridge`, `lemmo robot
serve-rosbridge-sim`): its targets move the simulated hand, the simulated wrist wrench comes back as WrenchStamped
in the documented frame and sign, the gripper goals move the simulated fingers, and a cap plan executed through it
seats the cap with the same skill outcomes as on the simulator itself."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from lemmo.conditions.sandbox.compiled import compile_condition
from lemmo.planning.monitor import ActionTrace, Probe
from lemmo.robots import RobotError, open_robot
from lemmo.robots.ros2.config import FR3_EXAMPLE, Ros2Config
from lemmo.skills.controller import Outcome
from lemmo.skills.object_skills import top_down
from lemmo.tasks.cap.scene import random_cap_scene

pytest.importorskip("roslibpy")
pytest.importorskip("websockets")
from lemmo.sim.rosbridge import SimRosbridge  # noqa: E402

os.environ.setdefault("MUJOCO_GL", "egl")
WRENCH_TOPIC = "/franka_robot_state_broadcaster/external_wrench_in_base_frame"
PAD_HALF_HEIGHT_M = 0.007  # the pads reach this far below the TCP (HandSpec.pad_height_m / 2)


def _fr3(**changes) -> dict:
    data = yaml.safe_load(FR3_EXAMPLE.read_text())
    data["link_timeout_s"] = 0.5  # the test machine's cores are shared: a 100 ms silence there is the scheduler's
    data["arms"][0].update(changes)
    return data


def _serve(data: dict, scene, tmp_path) -> tuple[SimRosbridge, str]:
    """The simulator behind a rosbridge on a free port, and the ros2 robot's file that points at it."""
    bridge = SimRosbridge(Ros2Config.model_validate(data), scene).start()
    data = {**data, "rosbridge": {**data["rosbridge"], "port": bridge.port}}
    path = tmp_path / "fr3.yaml"
    path.write_text(yaml.safe_dump(data))
    return bridge, f"ros2:{path}"


def _probe(source: str, perception) -> Probe:
    return Probe(compile_condition(source, "test"), ActionTrace("push", ("arm",), perception.time_s()))


def _published_force_n(bridge: SimRosbridge, samples: int = 20) -> np.ndarray:
    """The mean force of the next `samples` WrenchStamped the simulated robot publishes (its noise averaged out)."""
    forces, last = [], None
    deadline = time.monotonic() + 10.0
    while len(forces) < samples and time.monotonic() < deadline:
        msg = bridge.last_published[WRENCH_TOPIC]
        if msg is not last:
            forces.append([msg["wrench"]["force"][k] for k in "xyz"])
            last = msg
        time.sleep(0.001)
    assert len(forces) == samples, f"expected {samples} wrench samples in 10 s, got {len(forces)}"
    return np.mean(forces, axis=0)


def test_a_pose_target_moves_the_simulated_hand_and_the_gripper_goals_move_its_fingers(tmp_path):
    scene = random_cap_scene(3, roles=("inner",))
    bridge, robot_name = _serve(_fr3(), scene, tmp_path)
    try:
        with open_robot(robot_name, scene) as session:
            robot = session.robot
            target = top_down(np.array([0.48, 0.04, 0.17]), 0.3)
            result = robot.move_to("arm", target, speed_m_s=0.1)
            assert result.outcome is Outcome.SUCCESS, result.message
            simulated = bridge.world.hands["robot"].pose(bridge.world.data)
            assert np.linalg.norm(simulated.position_m - target.position_m) < 0.003  # the world's hand went there
            assert np.linalg.norm(robot.ee_pose("arm").position_m - target.position_m) < 0.002
            assert abs(float(simulated.quat_wxyz @ target.quat_wxyz)) > np.cos(0.02 / 2)  # turned within 0.02 rad
            assert bridge.targets_received > 100  # a stream of targets, one per wrench sample
            assert robot.release("arm", 0.05).ok
            assert abs(bridge.world.hands["robot"].width_m(bridge.world.data) - 0.05) < 0.001
            assert abs(robot.gripper_width_m("arm") - 0.05) < 0.0015  # the JointState a step later
            grasp = robot.grasp("arm", force_n=20.0)
            assert grasp.outcome is Outcome.GRASP_LOST, grasp.message  # nothing between the fingers in the air
            assert bridge.world.hands["robot"].width_m(bridge.world.data) < 0.002
    finally:
        bridge.close()


TARGET_TOPIC = "/cartesian_impedance_controller/target_pose"
BAD_MESSAGES = [
    ("{", None),
    ("[" * 100_000, None),
    ("[1, 2]", None),
    ('{"op": "subscribe"}', None),
    ('{"op": "send_action_goal", "id": "g1", "action": "/fr3_gripper/grasp", "args": {"width": 0.0}}', "g1"),
    (
        '{"op": "send_action_goal", "id": "g2", "action": "/fr3_gripper/grasp", "args": {"width": 0.0, "force": NaN}}',
        "g2",
    ),
    ('{"op": "send_action_goal", "id": "g3", "action": "/fr3_gripper/move", "args": {"width": "wide"}}', "g3"),
    ('{"op": "send_action_goal", "id": "g4", "action": "/fr3_gripper/move", "args": {"width": 1e308}}', "g4"),
    ('{"op": "send_action_goal", "id": "g5", "action": "/fr3_gripper/move", "args": []}', "g5"),
]


def _target(position, quat) -> str:
    import json

    pose = {"position": dict(zip("xyz", position)), "orientation": dict(zip("wxyz", quat))}
    return json.dumps(
        {"op": "publish", "topic": TARGET_TOPIC, "msg": {"header": {"frame_id": "fr3_link0"}, "pose": pose}}
    )


def test_bad_goals_targets_and_malformed_json_get_a_status_reply_and_the_simulation_goes_on(tmp_path, capfd):
    """One bad action goal stopped the simulated rosbridge; malformed JSON printed tracebacks."""
    import json

    from websockets.sync.client import connect

    scene = random_cap_scene(3, roles=("inner",))
    bridge = SimRosbridge(Ros2Config.model_validate(_fr3()), scene).start()
    bad = [
        *BAD_MESSAGES,
        (_target([0.45, 0.0, float("nan")], [1.0, 0.0, 0.0, 0.0]), None),
        (_target([0.45, 0.0, 0.2], [0.0, 0.0, 0.0, 0.0]), None),
        (_target([0.45, 0.0, 0.2], [2.0, 0.0, 0.0, 0.0]), None),
        (_target([0.45, 0.0, 1e300], [0.0, 1.0, 0.0, 0.0]), None),  # far above the FR3 example's reach
    ]
    try:
        hand = bridge.world.hands["robot"]
        with connect(f"ws://127.0.0.1:{bridge.port}", max_size=None) as link:
            for text, message_id in bad:
                link.send(text)
                status = json.loads(link.recv(timeout=5))
                assert status["op"] == "status" and status["level"] == "error", (text[:60], status)
                assert status.get("id") == message_id
            assert bridge.targets_received == 0 and hand.command.grasp_force_n is None
            link.send(
                json.dumps(
                    {"op": "send_action_goal", "id": "ok", "action": "/fr3_gripper/move", "args": {"width": 0.05}}
                )
            )
            result = json.loads(link.recv(timeout=10))
            assert result["op"] == "action_result" and result["id"] == "ok" and result["values"]["success"]
        assert bridge.error is None and not bridge.wait(0.0)  # the physics still runs
    finally:
        bridge.close()
    assert "Traceback" not in capfd.readouterr().err


def test_a_control_msgs_gripper_command_moves_the_simulated_fingers_and_reports_its_result(tmp_path):
    scene = random_cap_scene(3, roles=("inner",))
    command = {"kind": "gripper_command", "command_action": "/gripper/gripper_cmd", "state_topic": "/gripper/joints"}
    bridge, robot_name = _serve(_fr3(gripper=command), scene, tmp_path)
    try:
        with open_robot(robot_name, scene) as session:
            robot = session.robot
            assert robot.release("arm", 0.03).ok  # position control, narrower than the open hand
            assert abs(bridge.world.hands["robot"].width_m(bridge.world.data) - 0.03) < 0.001
            assert abs(robot.gripper_width_m("arm") - 0.03) < 0.0015
            grasp = robot.grasp("arm", force_n=15.0)  # squeezes towards closed_position_m: on nothing
            assert grasp.outcome is Outcome.GRASP_LOST, grasp.message
            assert bridge.world.hands["robot"].command.grasp_force_n == 15.0  # max_effort became the squeeze
    finally:
        bridge.close()


@pytest.mark.parametrize("wrench_in", ["pose_frame", "tcp"])
def test_pressing_the_fingers_onto_the_table_reads_as_wrenchstamped_force_up(tmp_path, wrench_in):
    """The wrench the environment applies to the hand: +z in the table frame, -z in the TCP's (the hand points
    down); the push's condition sees it through the ros2 robot's tare and filter."""
    scene = random_cap_scene(3, roles=("inner",))
    bridge, robot_name = _serve(_fr3(wrench_in=wrench_in), scene, tmp_path)
    try:
        with open_robot(robot_name, scene) as session:
            robot = session.robot
            above = top_down(np.array([0.45, 0.0, PAD_HALF_HEIGHT_M + 0.015]), 0.0)  # the pads 15 mm above the table
            assert robot.move_to("arm", above, speed_m_s=0.2).ok
            free_n = _published_force_n(bridge)
            probe = _probe("p.resistance_force_n() > 6.0", robot)
            result = robot.push("arm", np.array([0.0, 0.0, -1.0]), probe, 30.0, speed_m_s=0.02, max_distance_m=0.04)
            assert result.outcome is Outcome.SUCCESS, result.message
            assert probe.trace.force_n[-1] > 6.0 and all(f <= 6.0 for f in probe.trace.force_n[:-1])
            assert np.allclose(np.diff(probe.trace.t_s), 0.002, atol=1e-6)  # every 500 Hz sample of the simulator
            assert bridge.world.hands["robot"].tcp_position(bridge.world.data)[2] < PAD_HALF_HEIGHT_M + 0.001
            pressed_n = _published_force_n(bridge) - free_n
            up = 1.0 if wrench_in == "pose_frame" else -1.0
            assert up * pressed_n[2] > 4.0, pressed_n  # the table pushing the hand up (the hand lags its target)
            assert np.linalg.norm(pressed_n[:2]) < 0.5 * abs(pressed_n[2])
            frame = bridge.last_published[WRENCH_TOPIC]["header"]["frame_id"]
            assert frame == ("fr3_link0" if wrench_in == "pose_frame" else "arm_tcp")
    finally:
        bridge.close()


def test_arms_that_do_not_match_the_simulated_hands_are_refused_naming_both(tmp_path):
    from lemmo.tasks.cable.scene import random_cable_scene

    with pytest.raises(RobotError, match=r"arms \['arm'\] do not match the simulated world's hands"):
        SimRosbridge(Ros2Config.model_validate(_fr3()), random_cable_scene(0, 1))


def _cap_plan():
    from lemmo.planning import SymbolicPlanner
    from lemmo.reasoning.demo_plan import ConditionVersion
    from planning.fixtures import cap_demo_plan

    seated_at = ConditionVersion(source="p.resistance_torque_nm() > 0.25")
    demo = cap_demo_plan()
    demo = demo.model_copy(update={"conditions": [demo.conditions[0].model_copy(update={"updated": seated_at})]})
    scene = random_cap_scene(3, roles=("inner",))
    planner = SymbolicPlanner(demo)
    return planner.plan(scene), scene, planner


def _skills(log) -> list:
    return [(s.step, s.outcome, [(a.kind, a.outcome) for a in s.actions]) for s in log.skills]


@pytest.mark.slow
def test_a_cap_plan_executed_through_ros2_on_the_simulated_rosbridge_seats_the_cap_as_it_does_locally(tmp_path):
    """The plan of tests/robots/test_remote.py, once on the simulator itself and once through the ros2 robot, its
    PoseStamped/WrenchStamped/Franka actions over rosbridge, with the same world behind them in real time."""
    from lemmo.planning import execute

    plan, scene, planner = _cap_plan()
    with open_robot("sim", scene, seed=0) as local:
        local_log = execute(plan, local.robot, scene, planner)
        local_outcome = local.outcome()
    bridge, robot_name = _serve(_fr3(), scene, tmp_path)
    try:
        with open_robot(robot_name, scene, seed=0) as session:
            ros2_log = execute(plan, session.robot, scene, planner)
            assert session.outcome() is None  # the ros2 robot has no world truth: the simulator behind it does
        ros2_outcome = bridge.outcome()
    finally:
        bridge.close()
    assert local_outcome.done == ros2_outcome.done == {"inner_cap": True}
    assert ros2_log.status == local_log.status == "completed"
    assert _skills(ros2_log) == _skills(local_log)
    strokes = [s for s in ros2_log.skills if s.skill == "tighten"]
    assert len(strokes) >= 2 and strokes[-1].outcome == "success"
    twist = strokes[-1].actions[-1]
    assert twist.samples_t_s and np.allclose(np.diff(twist.samples_t_s), 0.002, atol=1e-6)


@pytest.mark.slow
def test_lemmo_robot_serve_rosbridge_sim_runs_lemmo_execute_on_ros2_and_prints_the_outcome(tmp_path):
    """The user's path: the simulated rosbridge in one process, `lemmo execute --robot ros2:...` in another."""
    from lemmo.scene import save_scene
    from robots.conftest import free_port

    plan, scene, _ = _cap_plan()
    plan.save(tmp_path / "plan.json")
    save_scene(scene, tmp_path / "scene.yaml")
    data = _fr3()
    data["rosbridge"].update(host="127.0.0.1", port=free_port(), connect_timeout_s=20.0)
    (tmp_path / "fr3.yaml").write_text(yaml.safe_dump(data))
    lemmo = str(Path(sys.executable).parent / "lemmo")
    env = {**os.environ, "MUJOCO_GL": "egl", "PYTHONUNBUFFERED": "1"}
    server = subprocess.Popen(
        [lemmo, "robot", "serve-rosbridge-sim", "fr3.yaml", "--scene", "scene.yaml"],
        cwd=tmp_path,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        assert "simulated rosbridge for fr3.yaml" in server.stdout.readline()
        command = [lemmo, "execute", "plan.json", "--scene", "scene.yaml", "--robot", "ros2:fr3.yaml"]
        executed = subprocess.run(command, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300)
        assert executed.returncode == 0, executed.stdout + executed.stderr
        assert "execution completed" in " ".join(executed.stdout.split())
        server.send_signal(signal.SIGTERM)
        out, _ = server.communicate(timeout=30)
    finally:
        server.kill()
        server.wait()
    assert '"done": {"inner_cap": true}' in " ".join(out.split()), out
