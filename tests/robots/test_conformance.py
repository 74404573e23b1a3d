"""The conformance suite: the simulator passes every check, and a robot that breaks an assumption fails the check
that states it."""

from __future__ import annotations

import json
import os

from typer.testing import CliRunner

from lemmo.cli.main import app
from lemmo.geometry import Pose
from lemmo.robots import open_robot
from lemmo.robots.conformance import run_checks
from lemmo.scene import default_scene_path, load_scene

os.environ.setdefault("MUJOCO_GL", "egl")
CAP_SCENE = default_scene_path("cap")  # one hand, free of the bottle and caps where it waits


def test_lemmo_robot_check_passes_the_simulator_on_every_check():
    result = CliRunner().invoke(app, ["robot", "check", "sim", "--scene", str(CAP_SCENE), "--json"])
    assert result.exit_code == 0, result.output
    report = json.loads(result.output)
    assert report["passed"] and not [c for c in report["checks"] if not c["passed"]]
    names = [c["name"] for c in report["checks"]]
    assert names[:4] == ["names", "perception", "clock", "move_to"] and "push_together" in names


class _Millimetres:
    """A robot that reports its TCP position in millimetres, and evaluates a push's condition every 10th step."""

    def __init__(self, inner):
        self.inner = inner

    def __getattr__(self, name):
        return getattr(self.inner, name)

    @property
    def perception(self):
        return self

    def ee_pose(self, robot=None):
        pose = self.inner.ee_pose(robot)
        return Pose(pose.position_m * 1000.0, pose.quat_wxyz)

    def push(self, robot, direction, until, *args):
        every = [0]

        def sparse(p):
            every[0] += 1
            return every[0] % 10 == 0 and until(p)

        return self.inner.push(robot, direction, sparse, *args)


def test_a_robot_that_breaks_the_units_and_the_condition_rate_fails_those_checks():
    scene = load_scene(CAP_SCENE)
    with open_robot("sim", scene) as session:
        results = {r.name: r for r in run_checks(_Millimetres(session.robot), scene)}
    assert not results["perception"].passed and "is not in metres" in results["perception"].detail
    assert not results["condition_rate"].passed and "less than 250 Hz" in results["condition_rate"].detail
    assert results["names"].passed and results["unreachable"].passed
