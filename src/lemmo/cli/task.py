"""`lemmo task ...`: the registered tasks (`lemmo.registry`), what one declares, and a skeleton package for a new one.

`task new` copies the templates in `task_skeleton/` (every file ends in `.txt`, so none is taken for lemmo's own
code, docs or scenes): those of `common/`, then those of `plain/` (a task without a simulator) or, with
`--simulated`, of `simulated/` (a single-arm MuJoCo world, demonstrator, judge and reference model); `{{name}}`,
`{{package}}` and `{{Class}}` are filled in, `.txt` dropped, and `package/` becomes `src/<package>/`.
"""

from __future__ import annotations

import json
import keyword
import re
from importlib.resources import files
from importlib.resources.abc import Traversable
from pathlib import Path
from types import UnionType
from typing import TYPE_CHECKING, Annotated, Any, Literal, Union, get_args, get_origin

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from lemmo.errors import LemmoError
from lemmo.registry import TaskError, get_task, task_names

if TYPE_CHECKING:
    from pydantic.fields import FieldInfo

    from lemmo.scene.model import SceneObject
    from lemmo.task import Task

app = typer.Typer(
    help="Tasks: list the registered ones, show one, write a skeleton package for a new one.", no_args_is_help=True
)

_NAME = re.compile(r"[a-z][a-z0-9_]*")  # matched whole (`fullmatch`): a trailing newline is no part of a name
MAX_NAME_CHARS = 40  # the package `lemmo_task_<name>` and its files' paths stay well within every file system's limits
_PDDL_WORDS = {"define", "domain", "problem", "object", "either", "forall", "exists", "when", "imply"}


def _console() -> Console:
    return Console(highlight=False)


@app.command("list")
def list_cmd() -> None:
    """One line per registered task: its name, whether it has a simulator, what it is."""
    table = Table("task", "simulator", "description")
    broken = []
    for name in task_names():
        try:
            spec = get_task(name)
        except TaskError as err:
            broken.append(name)
            table.add_row(name, "?", f"[red]{escape(str(err))}[/red]")
            continue
        table.add_row(name, "yes" if spec.has_simulator else "no", escape(spec.description))
    _console().print(table)
    if broken:
        raise TaskError(f"registered but not loadable: {', '.join(broken)}")


# --- show ---


def _type_name(annotation: Any) -> str:
    """A field's type as a person writes it: `float`, `list[float] | None`, `'U' | 'C'`."""
    origin, args = get_origin(annotation), get_args(annotation)
    if origin is Annotated:
        return _type_name(args[0])
    if origin is Literal:
        return " | ".join(repr(a) for a in args)
    if origin in (Union, UnionType):
        return " | ".join(_type_name(a) for a in args)
    if origin is not None:
        return f"{getattr(origin, '__name__', origin)}[{', '.join(_type_name(a) for a in args)}]"
    return "None" if annotation is type(None) else getattr(annotation, "__name__", str(annotation))


_BOUNDS = {"gt": ">", "ge": ">=", "lt": "<", "le": "<="}


def _bounds(info: FieldInfo) -> list[str]:
    """A field's numeric bounds and list length, e.g. ['> 0.2', '<= 2.0'] or ['length 3']."""
    metadata = list(info.metadata)
    for arg in get_args(info.annotation):  # `Position | None`: the bounds sit on the Annotated member
        if get_origin(arg) is Annotated:
            metadata += [m for extra in get_args(arg)[1:] for m in getattr(extra, "metadata", [extra])]
    found = [f"{op} {getattr(m, attr)}" for m in metadata for attr, op in _BOUNDS.items() if hasattr(m, attr)]
    lo = next((m.min_length for m in metadata if hasattr(m, "min_length")), None)
    hi = next((m.max_length for m in metadata if hasattr(m, "max_length")), None)
    if lo is not None or hi is not None:
        found.append(f"length {lo}" if lo == hi else f"length {lo or 0}-{'' if hi is None else hi}")
    return found


def _field(name: str, info: FieldInfo) -> dict[str, Any]:
    out: dict[str, Any] = {"name": name, "type": _type_name(info.annotation), "required": info.is_required()}
    if not info.is_required():
        out["default"] = info.get_default(call_default_factory=True)
    return out | {"bounds": _bounds(info), "description": info.description or ""}


def _object_type(cls: type[SceneObject]) -> dict[str, Any]:
    from lemmo.scene.model import SceneObject, object_type_name

    base = SceneObject.model_fields  # name, type, description: every object has them
    return {
        "type": object_type_name(cls),
        "class": f"{cls.__module__}.{cls.__qualname__}",
        "fields": [_field(n, f) for n, f in cls.model_fields.items() if n not in base],
    }


def describe(spec: Task) -> dict[str, Any]:
    """What a task declares, as plain data (`lemmo task show --json`)."""
    from lemmo.eval.benchmark import benchmark

    lib = spec.library
    rows = benchmark(spec.name).rows if spec.has_simulator else {}
    return {
        "name": spec.name,
        "description": spec.description,
        "library": {"class": f"{lib.__module__}.{lib.__qualname__}", "domain": lib.NAME, "types": lib.types()},
        "skills": [
            {
                "name": s.name,
                "target": s.target_type,
                "context": s.context_type,
                "precondition": list(s.precondition),
                "effect": list(s.effect),
                "doc": " ".join(s.doc.split("\n\n")[0].split()),
            }
            for s in lib.skill_specs().values()
        ],
        "object_types": [_object_type(t) for t in spec.object_types],
        "goal_type": spec.goal_type,
        "goal_counts": list(spec.goal_counts) if spec.goal_counts else None,
        "eval_goals": list(spec.eval_goals) if spec.eval_goals else None,
        "scene_ranges": dict(spec.scene_ranges),
        "demo_scene": str(spec.demo_scene) if spec.demo_scene is not None else None,
        "physics_ranges": {
            n: {"low": r.low, "high": r.high, "unit": r.unit, "doc": r.doc} for n, r in spec.physics_ranges.items()
        },
        "simulator": spec.has_simulator,
        "condition_rows": [
            {
                "row": key,
                "title": row.title,
                "skills": [list(s) for s in row.skills],
                "seed_stream": row.seed_stream,
                "paper": {v: {"condition": c, "success": s} for v, (c, s) in row.paper.items()},
            }
            for key, row in rows.items()
        ],
    }


def _print(info: dict[str, Any]) -> None:
    console = _console()
    lib = info["library"]
    counts = [
        f"{span[0]}-{span[1]} {where}"
        for span, where in ((info["goal_counts"], "in a random scene"), (info["eval_goals"], "in the evaluation's"))
        if span
    ]
    goals = info["goal_type"] + (f" ({', '.join(counts)})" if counts else "")
    console.print(f"[bold]{info['name']}[/bold]: {escape(info['description'])}")
    for key, value in (
        ("library", f"{lib['class']} (PDDL domain '{lib['domain']}')"),
        ("goal type", goals),
        ("demo scene", info["demo_scene"] or "none"),
        ("simulator", "yes" if info["simulator"] else "no"),
    ):
        console.print(f"  {key:<11}{escape(value)}")

    skills = Table(
        "skill",
        "target",
        "context",
        "what it does",
        title=f"skills (lemmo pddl domain {info['name']}: their pre-conditions and effects)",
        title_justify="left",
    )
    for s in info["skills"]:
        skills.add_row(s["name"], s["target"], s["context"] or "-", escape(s["doc"]))
    types = Table(
        "type",
        "field",
        "field type",
        "default",
        "meaning",
        title="scene object types (besides name, type, description)",
        title_justify="left",
    )
    for t in info["object_types"]:
        if not t["fields"]:
            types.add_row(t["type"], "-", "", "", "")
        for i, f in enumerate(t["fields"]):
            default = "required" if f["required"] else repr(f["default"])
            kind = escape(f["type"] + "".join(f", {b}" for b in f["bounds"]))
            types.add_row(t["type"] if i == 0 else "", f["name"], kind, escape(default), escape(f["description"]))
    tables = [skills, types]
    if info["scene_ranges"]:
        ranges = Table("what", "range", title="random scenes", title_justify="left")
        for name, value in info["scene_ranges"].items():
            ranges.add_row(escape(name), escape(value))
        tables.append(ranges)
    if info["condition_rows"]:
        rows = Table("row", "title", "skills", "paper", title="Table I rows", title_justify="left")
        for r in info["condition_rows"]:
            judged = ", ".join(f"{s}[{v}]" if v else s for s, v in r["skills"])
            paper = "\n".join(f"{v}: {p['condition']} -> {p['success']:.2f}" for v, p in r["paper"].items())
            rows.add_row(r["row"], escape(r["title"]), escape(judged), escape(paper))
        tables.append(rows)
    for table in tables:
        console.print()
        console.print(table)


@app.command("show")
def show_cmd(
    name: str = typer.Argument(..., help="a registered task (lemmo task list)"),
    as_json: bool = typer.Option(False, "--json", help="print it as JSON"),
) -> None:
    """What a task declares: skills, scene object types, goal type, scene ranges, demonstration scene, simulator."""
    info = describe(get_task(name))
    if as_json:
        typer.echo(json.dumps(info, indent=2, default=str))
    else:
        _print(info)


# --- new ---


def check_name(name: str) -> None:
    """Refuse a name that cannot be a task's, before anything is written.

    Args:
        name: the new task's name.

    Raises:
        LemmoError: the name is not lowercase letters, digits and '_' starting with a letter (the whole of it), is
            longer than `MAX_NAME_CHARS`, is a Python or PDDL keyword, or is taken.
    """
    why = None
    if len(name) > MAX_NAME_CHARS:
        why = f"{len(name)} characters; at most {MAX_NAME_CHARS}"
    elif not _NAME.fullmatch(name):
        why = "lowercase letters, digits and '_', starting with a letter (a Python identifier and a PDDL name)"
    elif keyword.iskeyword(name) or keyword.issoftkeyword(name) or name in _PDDL_WORDS:
        why = "a Python or PDDL keyword; pick another name"
    elif name in task_names():
        why = "a registered task already (lemmo task list); pick another name"
    elif name == "objects":
        why = "the name of lemmo's generic skill library; pick another name"
    if why:
        shown = name if len(name) <= MAX_NAME_CHARS else f"{name[:MAX_NAME_CHARS]}..."
        raise LemmoError(f"task name {shown!r}: {why}")


def _templates(folder: Traversable, under: tuple[str, ...] = ()):
    for item in sorted(folder.iterdir(), key=lambda t: t.name):
        if item.is_dir():
            yield from _templates(item, (*under, item.name))
        elif item.name.endswith(".txt"):
            yield (*under, item.name.removesuffix(".txt")), item


def write_skeleton(name: str, out: Path, simulated: bool = False) -> list[Path]:
    """Write the skeleton package of task `name` into `out` (new or empty).

    Args:
        name: the task's name (checked: `check_name`).
        out: the folder written into.
        simulated: with a simulator (a MuJoCo world, demonstrator, judge, reference model), else without.

    Returns:
        The files written.

    Raises:
        LemmoError: `name` is not a task name (`check_name`), or the folder cannot be written (nothing is left
            behind: the package is written beside `out` and moved into place whole, `lemmo.utils.atomic.atomic_dir`).
    """
    check_name(name)
    package = f"lemmo_task_{name}"
    values = {"name": name, "package": package, "Class": "".join(part.capitalize() for part in name.split("_"))}
    root = files("lemmo.cli") / "task_skeleton"
    from lemmo.utils.atomic import atomic_dir

    given, out = out, out.absolute()
    written = []
    try:
        with atomic_dir(out) as staging:
            for folder in (root / "common", root / ("simulated" if simulated else "plain")):
                for parts, template in _templates(folder):
                    text = template.read_text(encoding="utf-8")
                    for key, value in values.items():
                        text = text.replace("{{" + key + "}}", value)
                    where = ("src", package, *parts[1:]) if parts[0] == "package" else parts
                    path = staging.joinpath(*where)
                    path.parent.mkdir(parents=True, exist_ok=True)
                    path.write_text(text, encoding="utf-8")
                    written.append(given.joinpath(*where))
            if out.is_dir():
                out.rmdir()  # new or empty: checked by the caller (rmdir refuses a folder that is not empty)
    except OSError as err:
        raise LemmoError(f"--out {out}: cannot write the package there: {err.strerror or err}") from None
    return written


@app.command("new")
def new_cmd(
    name: str = typer.Argument(..., help="the new task's name, e.g. 'press_fit': a Python identifier and PDDL name"),
    out: Path = typer.Option(..., "--out", "-o", help="folder to write the package into: new or empty"),
    simulated: bool = typer.Option(
        False,
        "--simulated",
        help="with a simulator: a single-arm MuJoCo world (sliders on rails), a scripted demonstrator, a judge and a "
        "reference model, so that lemmo demo and lemmo eval run it as it stands",
    ),
) -> None:
    """Write a skeleton package of a new task into a folder: it installs and works as it stands."""
    check_name(name)
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise LemmoError(f"--out {out}: exists and is not an empty folder; give a new or empty one")
    for path in write_skeleton(name, out, simulated):
        typer.echo(f"wrote {path}")
    then = (
        f"lemmo demo --task {name}; lemmo eval --task {name} --trials 2 --json results.json"
        if simulated
        else (f"lemmo task show {name}; lemmo pddl domain {name}")
    )
    typer.echo(f"\nnext: pip install -e {out}  (then: {then}; README.md says what to fill in)")


def register(main: typer.Typer) -> None:
    """Add the `task` group to the main app."""
    main.add_typer(app, name="task")
