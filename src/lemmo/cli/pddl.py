"""`lemmo pddl ...`: a skill library's PDDL domain, checking a domain text, planning a scene, validating a plan."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import typer

if TYPE_CHECKING:
    from lemmo.pddl.domain import Domain

app = typer.Typer(help="PDDL domains from skill libraries, planning and plan validation.", no_args_is_help=True)

# The engines of `lemmo.pddl.planner.ENGINES`, named here so that the help needs no planner import.
ENGINES_HELP = "auto, fast-downward, pyperplan"
_LIBRARY_HELP = "a library by name (a registered task's, or 'objects'), a .py file or a module, optionally ':ClassName'"


def _with_preconditions(domain: Domain, added: list[str]) -> Domain:
    """ACTION:LITERAL for every grounding, ACTION[VARIANT]:LITERAL where the contextual object is of that kind."""
    from lemmo.pddl.errors import Issue, PddlError

    for item in added:
        head, sep, literal = item.partition(":")
        action, bracket, variant = head.strip().partition("[")
        if not sep or (bracket and not variant.endswith("]")):
            raise PddlError(
                Issue(
                    f"--precondition '{item}': expected ACTION:LITERAL or ACTION[VARIANT]:LITERAL, "
                    "e.g. 'insert:(stretched ?target)' or 'insert[tight]:(found ?target)'"
                )
            )
        domain = domain.with_precondition(action.strip(), literal.strip(), variant.removesuffix("]").strip())
    return domain


def _emit(text: str, output: Path | None) -> None:
    from lemmo.utils.atomic import write_text_atomic

    if output is None:
        typer.echo(text, nl=False)
    else:
        write_text_atomic(output, text)


@app.command("domain")
def domain_cmd(
    library: str = typer.Argument(..., help=_LIBRARY_HELP),
    precondition: list[str] = typer.Option(
        [],
        "--precondition",
        "-p",
        help="add ACTION:LITERAL, or ACTION[VARIANT]:LITERAL for one kind of contextual object (repeatable)",
    ),
    output: Path | None = typer.Option(None, "--output", "-o", help="write the domain here instead of printing it"),
) -> None:
    """Print the PDDL domain a skill library declares."""
    from lemmo.pddl.skill_domain import domain_from_library
    from lemmo.skills import load_library

    domain = _with_preconditions(domain_from_library(load_library(library)), precondition)
    _emit(domain.to_pddl(), output)


@app.command("check")
def check_cmd(
    domain_file: Path = typer.Argument(..., help="PDDL domain file, e.g. one a reasoner wrote"),
    library: str = typer.Option(..., "--library", "-l", help=_LIBRARY_HELP),
) -> None:
    """Check a domain file: it parses, and every action is a skill of the library with typed parameters."""
    from lemmo.pddl.reader import read_domain
    from lemmo.skills import load_library

    domain = read_domain(domain_file, load_library(library))
    typer.echo(f"{domain_file}: domain '{domain.name}' matches library '{library}' ({len(domain.actions)} actions)")


@app.command("plan")
def plan_cmd(
    domain_file: Path = typer.Argument(..., help="PDDL domain file"),
    scene_file: Path = typer.Argument(..., help="scene YAML"),
    library: str | None = typer.Option(None, "--library", "-l", help=f"{_LIBRARY_HELP}; default: the scene's task"),
    fact: list[str] = typer.Option([], "--fact", help="a fact that holds now, e.g. '(grasped cable)' (repeatable)"),
    engine: str = typer.Option("auto", "--engine", "-e", help=ENGINES_HELP),
    output: Path | None = typer.Option(None, "--output", "-o", help="write the plan here instead of printing it"),
    problem_out: Path | None = typer.Option(None, "--problem-out", help="also write the PDDL problem here"),
) -> None:
    """Plan a scene: print one grounded skill per line."""
    from lemmo.pddl.grounded import plan_to_text
    from lemmo.pddl.planner import solve
    from lemmo.pddl.problem import problem_from_scene
    from lemmo.pddl.reader import read_domain
    from lemmo.scene import load_scene
    from lemmo.skills import load_library
    from lemmo.utils.atomic import write_text_atomic

    scene = load_scene(scene_file)
    lib = load_library(library or scene.task)
    domain = read_domain(domain_file, lib)
    problem = problem_from_scene(scene, domain, lib, fact)
    if problem_out is not None:
        write_text_atomic(problem_out, problem.to_pddl())
    _emit(plan_to_text(solve(domain, problem, engine)), output)


@app.command("validate")
def validate_cmd(
    domain_file: Path = typer.Argument(..., help="PDDL domain file"),
    scene_file: Path = typer.Argument(..., help="scene YAML"),
    plan_file: Path = typer.Argument(..., help="plan: one grounded skill per line, e.g. '(insert cable clip1)'"),
    library: str | None = typer.Option(None, "--library", "-l", help=f"{_LIBRARY_HELP}; default: the scene's task"),
    fact: list[str] = typer.Option([], "--fact", help="a fact that holds now (repeatable)"),
) -> None:
    """Validate a plan step by step; exit 1 naming the failing step and the unmet precondition."""
    from lemmo.pddl.grounded import read_plan
    from lemmo.pddl.problem import problem_from_scene
    from lemmo.pddl.reader import read_domain
    from lemmo.pddl.validate import validate_plan
    from lemmo.scene import load_scene
    from lemmo.skills import load_library

    scene = load_scene(scene_file)
    lib = load_library(library or scene.task)
    domain = read_domain(domain_file, lib)
    plan = read_plan(plan_file)
    check = validate_plan(domain, problem_from_scene(scene, domain, lib, fact), plan)
    check.raise_if_failed()
    typer.echo(f"{plan_file}: valid ({len(plan)} steps)")


def register(main: typer.Typer) -> None:
    """Add the `pddl` group to the main app."""
    main.add_typer(app, name="pddl")
