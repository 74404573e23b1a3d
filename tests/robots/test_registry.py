"""The robot registry: robots are found by name through entry points, `--robot NAME[:OPTIONS]` is parsed and
checked, and a broken registration is named at once."""

from __future__ import annotations

from importlib.metadata import EntryPoint

import pytest
from typer.testing import CliRunner

import lemmo.registry as plugins
import lemmo.robots as registry
from lemmo.cli.main import app
from lemmo.robots import RobotError, RobotSpec, get_robot, parse_robot, robot_names
from lemmo.robots.remote import RemoteOptions
from lemmo.robots.ros2 import Ros2Options

GOOD = RobotSpec(name="arm", description="an arm", connect=lambda scene, options, seed, video: None)
MISNAMED = RobotSpec(name="other", description="an arm", connect=lambda scene, options, seed, video: None)
NOT_A_SPEC = object()


@pytest.fixture
def registered(monkeypatch):
    """Register entry points {name: [value, ...]} (this module's attributes) instead of the installed ones."""

    def register(points: dict[str, list[str]]) -> None:
        found = [
            EntryPoint(name, value, registry.ENTRY_POINT_GROUP) for name, values in points.items() for value in values
        ]
        monkeypatch.setattr(plugins, "entry_points", lambda group: [p for p in found if p.group == group])
        registry.refresh()

    yield register
    monkeypatch.undo()
    registry.refresh()


def test_the_shipped_robots_are_found_by_name_and_sim_is_the_default():
    assert {"sim", "remote"} <= set(robot_names())
    assert registry.DEFAULT_ROBOT == "sim" and get_robot("sim").options == ""
    assert get_robot("remote").options.startswith("HOST:PORT")


def test_robot_options_follow_the_first_colon_and_are_parsed_into_the_robots_model():
    spec, options = parse_robot("remote:192.168.1.20:5555")
    assert spec.name == "remote" and options == RemoteOptions(host="192.168.1.20", port=5555)
    assert str(options) == "192.168.1.20:5555" and parse_robot("remote:[::1]:5555")[1].host == "[::1]"
    assert parse_robot("ros2:arm.yaml")[1] == Ros2Options(config_path="arm.yaml")
    assert parse_robot("sim") == (get_robot("sim"), None)


def test_a_wrong_option_names_the_robot_the_option_and_what_was_expected():
    with pytest.raises(
        RobotError, match=r"robot 'remote': option 'port': Input should be less than 65536 \(got 99999\)"
    ):
        parse_robot("remote:host:99999")
    with pytest.raises(
        RobotError, match="option 'port': Input should be a valid integer .got '[+]5'.; expected remote"
    ):
        parse_robot("remote:host:+5")
    with pytest.raises(RobotError, match="robot 'ros2': option 'config_path' is missing; expected ros2:CONFIG.yaml"):
        parse_robot("ros2")


def test_bad_robot_names_and_options_are_named():
    with pytest.raises(RobotError, match="robot 'arm' is not registered; registered robots: remote, ros2, sim"):
        parse_robot("arm")
    with pytest.raises(RobotError, match="robot 'sim' takes no options, got 'fast'"):
        parse_robot("sim:fast")
    with pytest.raises(RobotError, match="expected remote:HOST:PORT"):
        registry.open_robot("remote:nohost", scene=None)


def test_a_broken_registration_is_named(registered):
    module = __name__
    registered({"arm": [f"{module}:GOOD"], "other": [f"{module}:GOOD"], "bad": [f"{module}:NOT_A_SPEC"]})
    assert get_robot("arm") is GOOD
    with pytest.raises(RobotError, match="holds the robot 'arm'"):
        get_robot("other")
    with pytest.raises(RobotError, match="is a object, expected a RobotSpec"):
        get_robot("bad")
    registered({"arm": [f"{module}:GOOD", f"{module}:MISNAMED"]})
    with pytest.raises(RobotError, match="registered twice"):
        get_robot("arm")


def test_lemmo_robot_list_shows_every_registered_robot_and_its_options():
    result = CliRunner().invoke(app, ["robot", "list"], terminal_width=200)
    assert result.exit_code == 0, result.output
    assert "sim" in result.output and "remote" in result.output and "HOST:PORT" in result.output


def test_lemmo_execute_names_an_unknown_robot(tmp_path):
    from lemmo.planning import SymbolicPlanner
    from lemmo.scene import save_scene
    from lemmo.tasks.cap.scene import random_cap_scene
    from planning.fixtures import cap_demo_plan

    scene = random_cap_scene(3, roles=("inner",))
    SymbolicPlanner(cap_demo_plan()).plan(scene).save(tmp_path / "plan.json")
    save_scene(scene, tmp_path / "scene.yaml")
    args = ["execute", str(tmp_path / "plan.json"), "--scene", str(tmp_path / "scene.yaml"), "--robot", "arm:fast"]
    result = CliRunner().invoke(app, args)
    assert isinstance(result.exception, RobotError)
    assert "robot 'arm' is not registered; registered robots: remote, ros2, sim" in str(result.exception)
