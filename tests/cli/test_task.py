"""`lemmo task list | show | new`, and a new task's skeleton installed and used by the real command line."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tomllib
from importlib.metadata import entry_points
from pathlib import Path

import pytest
from typer.testing import CliRunner

from lemmo.cli.main import app
from lemmo.cli.task import describe, write_skeleton
from lemmo.errors import LemmoError
from lemmo.registry import ENTRY_POINT_GROUP, TaskError, get_task

runner = CliRunner()
WIDE = {"COLUMNS": "200"}  # rich wraps tables at the terminal's width
LEMMO = [sys.executable, "-c", "from lemmo.cli.main import run; run()"]


def lemmo(*args: str, cwd=None) -> subprocess.CompletedProcess:
    """The console script in a fresh interpreter: it reads the entry points installed now."""
    return subprocess.run([*LEMMO, *args], capture_output=True, text=True, cwd=cwd, timeout=120)


def test_list_names_the_shipped_tasks_and_their_simulators():
    result = runner.invoke(app, ["task", "list"], env=WIDE)
    assert result.exit_code == 0, result.output
    rows = {line.split("│")[1].strip(): line for line in result.output.splitlines() if line.count("│") == 4}
    assert {"cable", "cap"} <= set(rows)
    assert "yes" in rows["cable"] and "Two robots mount a cable" in rows["cable"]
    assert "yes" in rows["cap"]


def test_list_shows_a_broken_registration_and_exits_nonzero(monkeypatch):
    import lemmo.cli.task as task_cli

    def get(name):
        if name == "ghost":
            raise TaskError("task 'ghost': loading its entry point 'ghost_pkg:TASK' failed: ModuleNotFoundError")
        return get_task(name)

    monkeypatch.setattr(task_cli, "task_names", lambda: ["cable", "ghost"])
    monkeypatch.setattr(task_cli, "get_task", get)
    result = runner.invoke(app, ["task", "list"], env=WIDE)
    assert "cable" in result.output and "ghost_pkg:TASK" in result.output
    assert result.exit_code == 1 and "registered but not loadable: ghost" in str(result.exception)


def test_show_cable_gives_its_skills_object_types_and_table_rows():
    result = runner.invoke(app, ["task", "show", "cable"], env=WIDE)
    assert result.exit_code == 0, result.output
    out = result.output
    for skill in ("grasp", "move_object", "stretch", "insert", "release"):
        assert f"│ {skill} " in out, skill
    assert "│ insert      │ cable  │ clip " in out  # target and context types
    assert "│ clip  │ position " in out and "kind" in out and "'U' | 'C'" in out
    assert "goal type  clip" in out and str(get_task("cable").demo_scene) in out and "simulator  yes" in out
    assert "clip spacing" in out  # scene ranges
    assert "Stretch + Insert U" in out and "stretch, insert[U]" in out  # Table I rows


def test_show_json_is_what_the_task_declares():
    result = runner.invoke(app, ["task", "show", "cap", "--json"])
    assert result.exit_code == 0, result.output
    info = json.loads(result.output)
    assert info == json.loads(json.dumps(describe(get_task("cap")), default=str))
    skills = {s["name"]: s for s in info["skills"]}
    assert skills["tighten"]["target"] == "cap" and skills["tighten"]["context"] == "bottle"
    assert [t["type"] for t in info["object_types"]] == ["bottle", "cap"]
    role = next(f for f in info["object_types"][1]["fields"] if f["name"] == "role")
    assert role["type"] == "'inner' | 'outer'" and role["required"]
    assert info["goal_type"] == "cap" and info["goal_counts"] == [1, 2] and info["simulator"] is True
    assert [r["row"] for r in info["condition_rows"]] == ["tighten"]


def test_show_unknown_task_names_the_registered_ones():
    result = runner.invoke(app, ["task", "show", "nope"])
    assert result.exit_code != 0 and isinstance(result.exception, TaskError)
    proc = lemmo("task", "show", "nope")
    assert proc.returncode == 1 and "Traceback" not in proc.stderr
    said = " ".join(proc.stderr.split())
    assert "error: task 'nope' is not registered; registered tasks:" in said and "cable" in said and "cap" in said


@pytest.mark.parametrize("bad", ["My-Task", "MyTask", "2fast", "class", "either", "cable", "objects", "mytask\n"])
def test_new_refuses_a_bad_name(tmp_path, bad):
    out = tmp_path / "pkg"
    result = runner.invoke(app, ["task", "new", bad, "--out", str(out)])
    assert result.exit_code == 1 and isinstance(result.exception, LemmoError), result.output
    assert str(result.exception).startswith(f"task name {bad!r}: ")
    assert not out.exists()


def test_new_refuses_a_long_name_before_writing_anything(tmp_path):
    out = tmp_path / "pkg"
    name = "a" * 300  # its package folder's name would pass the file system's limit
    result = runner.invoke(app, ["task", "new", name, "--out", str(out)])
    assert result.exit_code == 1 and isinstance(result.exception, LemmoError), result.output
    assert str(result.exception) == f"task name '{'a' * 40}...': 300 characters; at most 40"
    assert list(tmp_path.iterdir()) == []


def test_a_package_that_cannot_be_written_leaves_nothing_behind(tmp_path):
    (tmp_path / "file").write_text("not a folder")
    out = tmp_path / "file" / "pkg"  # its parent is a file
    with pytest.raises(LemmoError, match=r"--out .*/file/pkg: cannot write the package there: "):
        write_skeleton("mytask", out)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]


def test_new_says_what_a_name_must_be():
    proc = lemmo("task", "new", "My-Task", "--out", "unused")
    assert proc.returncode == 1 and "Traceback" not in proc.stderr
    said = " ".join(proc.stderr.split())  # rich wraps it at the terminal's width
    assert "error: task name 'My-Task': lowercase letters, digits and '_', starting with a letter" in said


def test_new_refuses_a_folder_that_is_not_empty(tmp_path):
    (tmp_path / "notes.txt").write_text("mine")
    result = runner.invoke(app, ["task", "new", "mytask", "--out", str(tmp_path)])
    assert result.exit_code == 1 and "exists and is not an empty folder" in str(result.exception), result.output
    assert [p.name for p in tmp_path.iterdir()] == ["notes.txt"]


def test_new_fills_in_every_template(tmp_path):
    out = tmp_path / "empty"
    out.mkdir()  # an empty folder is fine
    result = runner.invoke(app, ["task", "new", "press_fit", "--out", str(out)])
    assert result.exit_code == 0, result.output
    files = sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file())
    package = "src/lemmo_task_press_fit"
    assert files == [
        "README.md",
        "pyproject.toml",
        *(f"{package}/{n}" for n in ("__init__.py", "demo_scene.yaml", "scene.py", "skills.py")),
    ]
    for path in out.rglob("*.*"):
        assert "{{" not in path.read_text(), path
    for path in out.rglob("*.py"):
        compile(path.read_text(), str(path), "exec")
    assert "class PressFitSkillLibrary(ObjectSkillLibrary)" in (out / package / "skills.py").read_text()
    project = tomllib.loads((out / "pyproject.toml").read_text())
    assert project["project"]["entry-points"]["lemmo.tasks"] == {"press_fit": "lemmo_task_press_fit:TASK"}
    assert "lemmo" in project["project"]["dependencies"]


_RUN_PRESS = """
from lemmo.geometry import Pose
from lemmo.scene import load_scene
from lemmo.skills.controller import ActionResult, Outcome
from lemmo.registry import get_task

class Perception:
    def time_s(self): return 0.0
    def resistance_force_n(self, robot=None): return 8.0
    def resistance_torque_nm(self, robot=None): return 0.0
    def is_grasped(self, robot=None): return False
    def gripper_width_m(self, robot=None): return 0.04
    def ee_pose(self, robot=None): return Pose.from_xyz_yaw([0.5, 0.0, 0.2], 0.0)

class Controller:
    robots = ("arm",)
    perception = Perception()
    calls = []
    def move_to(self, robot, pose, speed_m_s=0.1, timeout_s=10.0):
        self.calls.append(f"move_to {robot} {[round(float(v), 3) for v in pose.position_m]}")
        return ActionResult(Outcome.SUCCESS)
    def push(self, robot, direction, until, force_limit_n, speed_m_s=0.01, max_distance_m=0.05, timeout_s=10.0):
        self.calls.append(f"push {robot} {[float(v) for v in direction]}")
        return ActionResult(Outcome.SUCCESS if until(self.perception) else Outcome.CONDITION_NEVER_MET)

spec = get_task("mytask")
controller = Controller()
result = spec.library(controller, load_scene(spec.demo_scene)).press("part2")
print(result.outcome.value, *controller.calls, sep="; ")
"""


def _installed(tmp_path, name: str, *options: str):
    """`lemmo task new NAME [OPTIONS]`, installed editable into this interpreter; uninstalled again, whatever
    happens (a generator for a fixture)."""
    if any(point.name == name for point in entry_points(group=ENTRY_POINT_GROUP)):  # read afresh, not cached
        pytest.skip(f"a task '{name}' is installed already")
    out = tmp_path / f"lemmo-task-{name}"
    result = runner.invoke(app, ["task", "new", name, *options, "--out", str(out)])
    assert result.exit_code == 0, result.output
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "-q"]
    try:
        subprocess.run(
            [*pip, "install", "--no-deps", "--no-build-isolation", "--no-index", "-e", str(out)],
            check=True,
            capture_output=True,
            text=True,
            timeout=300,
        )
        yield out
    finally:
        subprocess.run([*pip, "uninstall", "-y", f"lemmo-task-{name}"], capture_output=True, timeout=300)


@pytest.fixture
def installed_skeleton(tmp_path):
    """`lemmo task new mytask`, installed editable into this interpreter."""
    yield from _installed(tmp_path, "mytask")


@pytest.fixture
def installed_simulated_skeleton(tmp_path):
    """`lemmo task new mysimtask --simulated`, installed editable into this interpreter."""
    yield from _installed(tmp_path, "mysimtask", "--simulated")


def test_new_task_installs_and_the_commands_take_it(installed_skeleton, tmp_path):
    out = installed_skeleton
    demo = out / "src" / "lemmo_task_mytask" / "demo_scene.yaml"

    listed = lemmo("task", "list", cwd=tmp_path)
    assert listed.returncode == 0, listed.stderr
    assert any("mytask" in line and "│ no " in line for line in listed.stdout.splitlines()), listed.stdout

    shown = lemmo("task", "show", "mytask", "--json", cwd=tmp_path)
    assert shown.returncode == 0, shown.stderr
    info = json.loads(shown.stdout)
    press = next(s for s in info["skills"] if s["name"] == "press")
    assert press["target"] == "part" and press["effect"] == ["(pressed ?target)"]
    assert info["simulator"] is False and info["demo_scene"] == str(demo) and info["goal_type"] == "part"

    domain = tmp_path / "mytask.pddl"
    made = lemmo("pddl", "domain", "mytask", "--output", str(domain), cwd=tmp_path)
    assert made.returncode == 0, made.stderr
    text = domain.read_text()
    assert "(define (domain mytask)" in text and "(:action press" in text and "(pressed ?p - part)" in text

    checked = lemmo("scene", "check", str(demo), cwd=tmp_path)
    assert checked.returncode == 0 and checked.stdout.startswith("ok: mytask scene, 2 objects"), checked.stderr

    drawn = tmp_path / "random.yaml"
    assert (
        lemmo(
            "scene", "random", "--task", "mytask", "--goals", "3", "--seed", "5", "--out", str(drawn), cwd=tmp_path
        ).returncode
        == 0
    )
    checked = lemmo("scene", "check", str(drawn), cwd=tmp_path)
    assert checked.returncode == 0 and "goal part1 -> part2 -> part3" in checked.stdout, checked.stderr

    planned = lemmo("pddl", "plan", str(domain), str(demo), cwd=tmp_path)  # the library's goal_atoms, planned
    assert planned.returncode == 0, planned.stderr
    assert planned.stdout.split("\n")[:2] == ["(press part1)", "(press part2)"]

    ran = subprocess.run([sys.executable, "-c", _RUN_PRESS], capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert ran.returncode == 0, ran.stderr
    # over part2's top (0.03 m tall) by the approach height, down until it pushes back, and up again
    assert ran.stdout.strip() == (
        "success; move_to arm [0.55, 0.1, 0.08]; push arm [-0.0, -0.0, -1.0]; move_to arm [0.55, 0.1, 0.08]"
    )


_ANALYZE_AND_PLAN = """
from lemmo.demonstration.meta import DemonstrationMeta
from lemmo.demonstration.model import Demonstration
from lemmo.planning import SymbolicPlanner
from lemmo.reasoning.analyzer import analyze
from lemmo.reasoning.reasoner import make_reasoner
from lemmo.scene import default_scene_path, load_scene, random_scene

scene = load_scene(default_scene_path("mytask"))
demo = Demonstration(meta=DemonstrationMeta(task="mytask", scene=scene, robots=["arm"], source="a real rig"))
demo_plan = analyze(demo, "mytask", make_reasoner("symbolic"), ablation="D")
plan = SymbolicPlanner(demo_plan).plan(random_scene("mytask", 3, 3))
print(demo_plan.library, *[str(step) for step in plan.steps], sep="; ")
"""


def test_a_task_without_a_simulator_is_analyzed_and_planned_not_recorded(installed_skeleton, tmp_path):
    ran = subprocess.run(
        [sys.executable, "-c", _ANALYZE_AND_PLAN], capture_output=True, text=True, cwd=tmp_path, timeout=120
    )
    assert ran.returncode == 0, ran.stderr
    assert ran.stdout.strip() == "mytask; (press part1); (press part2); (press part3)"
    recorded = lemmo("record", "--task", "mytask", "--out", str(tmp_path / "d.h5"), cwd=tmp_path)
    assert recorded.returncode != 0 and "task 'mytask' has no simulator" in recorded.stderr + recorded.stdout
    assert not (tmp_path / "d.h5").exists()


def test_show_prints_each_rows_variants_as_written():
    result = runner.invoke(app, ["task", "show", "peg"])
    assert result.exit_code == 0, result.output
    assert "search, insert[tight]" in result.output and "insert[loose]" in result.output


_SIMULATED = """
from lemmo.eval.reference import Step, judge
from lemmo.eval.world import missing_for_eval
from lemmo.registry import get_task
from lemmo.scene import load_scene

spec = get_task("simtask")
scene = load_scene(spec.demo_scene)
world = spec.simulator.world(scene, 0)
steps = [Step(skill, name) for name in scene.goal_order for skill in ("grasp", "slide", "release")]
print(
    sorted(spec.library.skill_specs()),
    spec.simulator.outcome(world, scene).done,
    judge(scene, steps).reasonable,
    judge(scene, steps[:-3]).reason,
    missing_for_eval("simtask"),
    sep="; ",
)
"""


def _registered(package: Path, name: str) -> Path:
    """A folder that registers the generated package `name` as an installed distribution would (its entry point in
    a .dist-info beside the package), for a fresh interpreter that has it on its path."""
    site = package.parent / "site"
    info = site / f"lemmo_task_{name}-0.1.0.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: lemmo-task-{name}\nVersion: 0.1.0\n")
    (info / "entry_points.txt").write_text(f"[lemmo.tasks]\n{name} = lemmo_task_{name}:TASK\n")
    (site / f"lemmo_task_{name}").symlink_to(package / "src" / f"lemmo_task_{name}")
    return site


def test_new_simulated_writes_a_package_whose_world_judge_and_reference_model_load(tmp_path):
    out = tmp_path / "simtask"
    result = runner.invoke(app, ["task", "new", "simtask", "--simulated", "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert "lemmo demo --task simtask" in result.output
    package = "src/lemmo_task_simtask"
    files = sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file())
    modules = ("__init__", "demonstrator", "judge", "physics", "scene", "simulator", "skills", "world")
    assert files == sorted(
        ["README.md", "pyproject.toml", f"{package}/demo_scene.yaml", *(f"{package}/{m}.py" for m in modules)]
    )
    for path in out.rglob("*.*"):
        assert "{{" not in path.read_text(), path
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(_registered(out, "simtask")), *sys.path])}
    shown = subprocess.run([*LEMMO, "task", "show", "simtask", "--json"], capture_output=True, text=True, env=env)
    assert shown.returncode == 0, shown.stderr
    info = json.loads(shown.stdout)
    assert info["simulator"] is True and info["goal_type"] == "slider"
    ran = subprocess.run([sys.executable, "-c", _SIMULATED], capture_output=True, text=True, env=env, timeout=120)
    assert ran.returncode == 0, ran.stderr
    assert ran.stdout.strip() == (
        "['grasp', 'move_object', 'release', 'slide']; {'slider1': False, 'slider2': False}; True; "
        "the plan ends with slider2 not slid; []"
    )


@pytest.mark.slow
def test_a_new_simulated_task_installs_and_lemmo_demo_and_eval_run_it_as_it_stands(
    installed_simulated_skeleton, tmp_path
):
    env = {**os.environ, "OMP_NUM_THREADS": "1", "PYTHONPATH": os.pathsep.join(sys.path)}  # this lemmo, in any cwd
    demo = subprocess.run(
        [*LEMMO, "demo", "--task", "mysimtask", "--runs", str(tmp_path / "runs"), "--no-video"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=env,
        timeout=900,
    )
    assert demo.returncode == 0, demo.stderr + demo.stdout
    said = " ".join(demo.stdout.split())
    assert "sliders done 2/2" in said and "task succeeded per the simulator" in said, said
    evaluated = subprocess.run(
        [*LEMMO, "eval", "--task", "mysimtask", "--trials", "2"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=env,
        timeout=900,
    )
    assert evaluated.returncode == 0, evaluated.stderr
    groups = json.loads((tmp_path / "eval_mysimtask.json").read_text())["groups"]  # the default --json
    assert set(groups) == {"ours", "ours_plain", "A", "B", "C", "D"}
    assert all(g["n"] == 2 and g["errors"] == 0 for g in groups.values()), groups
