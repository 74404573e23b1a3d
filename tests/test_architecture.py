"""The layering, asserted: the pipeline sees only what real sensors give (nothing outside sim/, eval/ and the tasks
reaches the simulator or its truth), and the core names no task (a task is a plugin found through the registry)."""

from __future__ import annotations

import ast
from pathlib import Path

import lemmo

PACKAGE = Path(lemmo.__file__).parent
WORLD_SIDE = ("sim", "eval", "tasks")  # may read simulator internals and ground truth
FORBIDDEN = {
    "lemmo.sim": "simulator internals",
    "lemmo.demonstration.ground_truth.read_ground_truth": "simulator ground truth",
    "lemmo.scene.physics.draw_physics": "the simulated world's physical parameters",
}
# The CLI and the end-to-end pipeline may name these (they drive the simulator, as a user would).
ALLOWED_ELSEWHERE = {"cli", "pipeline.py"}
TASK_SHIMS = {"tasks/__init__.py", "tasks/spec.py"}  # the deprecated names of the task API, for one release


def _imports(path: Path) -> set[str]:
    names = set()
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
            names.update(f"{node.module}.{a.name}" for a in node.names)
    return names


def test_no_pipeline_module_reads_the_simulated_world():
    offenders = []
    for path in PACKAGE.rglob("*.py"):
        top = path.relative_to(PACKAGE).parts[0]
        if top in WORLD_SIDE or top in ALLOWED_ELSEWHERE:
            continue
        if path.name == "ground_truth.py" and top == "demonstration":
            continue  # the format module that defines the record
        for name in _imports(path):
            for forbidden, what in FORBIDDEN.items():
                if name == forbidden or name.startswith(forbidden + "."):
                    offenders.append(f"{path.relative_to(PACKAGE)} imports {name} ({what})")
    assert not offenders, "\n".join(offenders)


def _core_modules():
    for path in PACKAGE.rglob("*.py"):
        if path.relative_to(PACKAGE).parts[0] != "tasks":
            yield path


def test_the_core_imports_no_task():
    """Outside the task packages nothing imports lemmo.tasks at all: the core finds tasks through lemmo.registry."""
    offenders = []
    for path in _core_modules():
        for name in _imports(path):
            if name == "lemmo.tasks" or name.startswith("lemmo.tasks."):
                offenders.append(f"{path.relative_to(PACKAGE)} imports {name}")
    assert not offenders, "\n".join(offenders)


def test_the_task_shims_only_re_export_the_core():
    """lemmo/tasks/__init__.py and spec.py hold the deprecated names: they import the core, never a task."""
    for shim in TASK_SHIMS:
        tasks = {n for n in _imports(PACKAGE / shim) if n.startswith("lemmo.tasks.") and n != "lemmo.tasks.spec"}
        assert not tasks, f"{shim} imports {sorted(tasks)}"


def test_the_core_names_no_registered_task():
    from lemmo.registry import task_names

    names = set(task_names())
    assert {"cable", "cap"} <= names  # the shipped tasks are registered, through their entry points
    offenders = []
    for path in _core_modules():
        for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
            if isinstance(node, ast.Constant) and isinstance(node.value, str) and node.value in names:
                offenders.append(f"{path.relative_to(PACKAGE)}:{node.lineno} names the task '{node.value}'")
    assert not offenders, "\n".join(offenders)


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _type_checking_nodes(tree: ast.Module) -> set[int]:
    """The ids of every node under an `if TYPE_CHECKING:` (imports for annotations only, never run)."""
    inside = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and (
            (isinstance(node.test, ast.Name) and node.test.id == "TYPE_CHECKING")
            or (isinstance(node.test, ast.Attribute) and node.test.attr == "TYPE_CHECKING")
        ):
            inside.update(id(n) for statement in node.body for n in ast.walk(statement))
    return inside


def _module_imports(path: Path, modules: set[str]) -> set[str]:
    """The lemmo modules `path` imports anywhere in it, function-local imports included (not TYPE_CHECKING ones):
    `from lemmo.x import y` is the module lemmo.x.y where that is a module, else lemmo.x."""
    tree = ast.parse(path.read_text(), filename=str(path))
    skipped = _type_checking_nodes(tree)
    name = _module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(tree):
        if id(node) in skipped:
            continue
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name in modules)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parent = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*parent, base] if base else parent)
            for alias in node.names:
                full = f"{base}.{alias.name}"
                if full in modules:
                    found.add(full)
                elif base in modules:
                    found.add(base)
    return found - {name}


def _cycle(graph: dict[str, set[str]]) -> list[str]:
    """One cycle of `graph` (its modules in import order, the first repeated at the end); [] when it has none."""
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    path: list[str] = []

    def visit(module: str) -> list[str]:
        state[module] = 1
        path.append(module)
        for imported in sorted(graph[module]):
            if state.get(imported) == 1:
                return [*path[path.index(imported) :], imported]
            if imported not in state and (found := visit(imported)):
                return found
        state[module] = 2
        path.pop()
        return []

    for module in sorted(graph):
        if module not in state and (found := visit(module)):
            return found
    return []


def test_cycle_finder_finds_a_cycle():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": set()}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) == []


def test_the_import_graph_is_acyclic_function_local_imports_included():
    """No module imports, at module level or inside a function, a module that leads back to it."""
    paths = {_module_name(p): p for p in PACKAGE.rglob("*.py")}
    graph = {name: _module_imports(path, set(paths)) for name, path in paths.items()}
    cycle = _cycle(graph)
    assert not cycle, "import cycle: " + " -> ".join(cycle)


def _lemmo_packages(path: Path) -> set[str]:
    """The lemmo packages a module imports ('lemmo.scene', 'lemmo.errors', 'lemmo' for the package itself)."""
    return {".".join(name.split(".")[:2]) for name in _imports(path) if name == "lemmo" or name.startswith("lemmo.")}


DEPRECATED_PATHS = {"demonstration/rosbag.py": "lemmo.interop"}
"""Deprecation shims and the package they forward to: the one import each may make against the layering."""


def _shim_forwards_only(path: Path) -> set[str]:
    """What a deprecation shim may import beyond the rules: the package it forwards to."""
    shim = path.relative_to(PACKAGE).as_posix()
    return {DEPRECATED_PATHS[shim]} if shim in DEPRECATED_PATHS else set()


def test_the_demonstration_format_depends_on_no_stage():
    """Recordings are read and written below every stage; video coding lives there too."""
    allowed = {"lemmo", "lemmo.demonstration", "lemmo.errors", "lemmo.utils", "lemmo.scene", "lemmo.__version__"}
    offenders = [
        f"{path.relative_to(PACKAGE)} imports {sorted(_lemmo_packages(path) - allowed - _shim_forwards_only(path))}"
        for path in (PACKAGE / "demonstration").rglob("*.py")
        if _lemmo_packages(path) - allowed - _shim_forwards_only(path)
    ]
    assert not offenders, "\n".join(offenders)


INTEROP_BELOW = {
    "lerobot": {"lemmo.demonstration", "lemmo.tactile", "lemmo.errors", "lemmo.utils"},
    "rosbag": {"lemmo.demonstration", "lemmo.scene", "lemmo.errors", "lemmo.utils"},
}
"""What each interchange format may import: the demonstration format and what it is written from (a bag carries
its scene; a LeRobot episode the tactile patterns)."""


def test_interchange_formats_are_used_only_by_the_command_line():
    """lemmo.interop (LeRobot data sets, ROS bags) sits above the format; only the CLI reaches it (and the shim of
    its deprecated path)."""
    assert {p.name for p in (PACKAGE / "interop").iterdir() if p.is_dir() and p.name != "__pycache__"} == set(
        INTEROP_BELOW
    )
    offenders = []
    for path in PACKAGE.rglob("*.py"):
        top = path.relative_to(PACKAGE).parts[0]
        if top in ("interop", "cli") or "lemmo.interop" in _shim_forwards_only(path):
            continue
        if "lemmo.interop" in _lemmo_packages(path):
            offenders.append(f"{path.relative_to(PACKAGE)} imports lemmo.interop")
    for name, allowed in INTEROP_BELOW.items():
        for path in (PACKAGE / "interop" / name).rglob("*.py"):
            below = _lemmo_packages(path) - {"lemmo.interop"} - allowed
            if below:
                offenders.append(f"{path.relative_to(PACKAGE)} imports {sorted(below)}")
    assert not offenders, "\n".join(offenders)


# The world side playing a robot's other end: the simulator behind a rosbridge (`lemmo robot serve-rosbridge-sim`)
# reads a ros2 robot's configuration (its topic and action names) and speaks the protocol; it is no stage, and it
# imports nothing that drives a robot (not lemmo.robots.ros2.robot).
ROBOT_SIDE_OF = {"sim/rosbridge.py": ("lemmo.robots.ros2.config", "lemmo.robots.ros2.bridge_server")}


def test_the_stages_reach_a_robot_only_through_the_registry():
    """A robot is a plugin too: outside robots/ and the command line nothing imports a robot implementation (but
    the robot-side pieces ROBOT_SIDE_OF names). What a robot is (`spec`) and the limits every robot checks its
    commands against (`limits`) are the robot core, not an implementation."""
    robots = PACKAGE / "robots"
    core = ("__init__", "spec", "limits", "__pycache__")
    implementations = {p.stem for p in robots.iterdir() if p.stem not in core}
    assert {"remote", "conformance"} <= implementations
    offenders = []
    for path in PACKAGE.rglob("*.py"):
        if path.relative_to(PACKAGE).parts[0] in ("robots", "cli"):
            continue
        for name in _imports(path):
            parts = name.split(".")
            allowed = ROBOT_SIDE_OF.get(path.relative_to(PACKAGE).as_posix(), ())
            if any(name == a or name.startswith(a + ".") for a in allowed):
                continue
            if parts[:2] == ["lemmo", "robots"] and len(parts) > 2 and parts[2] in implementations:
                offenders.append(f"{path.relative_to(PACKAGE)} imports {name}")
    assert not offenders, "\n".join(offenders)
