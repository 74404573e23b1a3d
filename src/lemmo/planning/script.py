"""A plan as the paper prints it: a Python script calling the skill library, one line per step
(`cable_skill_library.insert('cable', 'clip1')`), that runs on any registered robot.

`plan_script(plan, scene_path)` writes the script's text (`lemmo plan --format python`); the script calls
`run_script`, which opens the robot (`--robot NAME[:OPTIONS]`, default the simulator), sets the plan's learned
success conditions (compiled through the sandbox), and runs the steps in order, stopping at the first skill that
fails. It neither monitors nor re-plans: that is `lemmo execute`. Only validated plan content goes into the text,
and only as literals: skill names (identifiers of the library's methods), object names, parameter values (numbers
in their declared ranges, `Plan.check_params`), the
scene file, the task and the planner's name (`repr`), condition sources as strings that the sandbox compiles at run
time. The docstring is fixed text: nothing from the plan or the command line is written into it. The script finds
its library by name (`LIBRARY`) unless its own command line gives `--library PATH`.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from lemmo.conditions.sandbox.compiled import compile_condition
from lemmo.planning.plan import Plan
from lemmo.skills.library import SkillLibrary
from lemmo.skills.loading import library_by_name, load_library

EXIT_SKILL_FAILED = 1


def plan_script(plan: Plan, scene_path: str | Path, library: type[SkillLibrary] | None = None) -> str:
    """The script of `plan` for the scene file at `scene_path` (kept as an absolute path; `--scene` overrides).

    Args:
        plan: the validated plan.
        scene_path: the scene file it was made for.
        library: the skill library the command line chose (`--library PATH`); None: the one the plan names, found
            by name only.

    Returns:
        The script's text.

    Raises:
        SkillError: the plan names no registered library (and `library` is None), or a step's skill is not one of
            the library's.
        PlanError: a step's parameter is not one its skill allows (`Plan.check_params`).
    """
    library = library or library_by_name(plan.library, "plan")
    plan.check_params(library)  # every value a number of its range: its repr is a literal (not nan or inf)
    name = f"{plan.library}_skill_library"
    if not name.isidentifier():
        name = "skill_library"
    conditions: dict[tuple[str, str], str] = {}
    lines = []
    for step in plan.steps:
        library.spec(step.skill)  # a skill of the library, so a method of it
        if not step.skill.isidentifier():
            raise ValueError(f"plan step {step}: skill name {step.skill!r} is not an identifier")
        args = [repr(step.target), *([repr(step.context)] if step.context else [])]
        args += [f"{key}={value!r}" for key, value in step.params.items() if key.isidentifier()]
        lines.append(f"    {name}.{step.skill}({', '.join(args)})")
        if step.condition is not None:
            conditions.setdefault((step.condition.skill, step.condition.variant), step.condition.source)
    condition_lines = [f"    ({skill!r}, {variant!r}, {source!r})," for (skill, variant), source in conditions.items()]
    scene = str(Path(scene_path).resolve())
    return "\n".join(
        [
            '"""The plan for SCENE (task TASK, planned by PLANNER), one skill call per step. Written by',
            "`lemmo plan --format python`; run it on any registered robot:",
            "`python THIS_FILE [--robot NAME[:OPTIONS]] [--scene SCENE] [--seed N] [--library PATH]` (default: the",
            "simulator, and the library named LIBRARY).",
            '"""',
            "",
            "from lemmo.planning.script import run_script",
            "",
            f"SCENE = {scene!r}",
            f"TASK = {plan.task!r}",
            f"PLANNER = {plan.provenance.reasoner!r}",
            f"LIBRARY = {plan.library!r}",
            "CONDITIONS = [  # (skill, variant, the learned success condition: compiled by lemmo's sandbox)",
            *condition_lines,
            "]",
            "",
            "",
            f"def plan({name}):",
            *(lines or ["    pass"]),
            "",
            "",
            'if __name__ == "__main__":',
            "    raise SystemExit(run_script(plan, SCENE, LIBRARY, CONDITIONS))",
            "",
        ]
    )


class SkillFailed(Exception):
    """A skill of the script returned a failure: the script stops there."""


class _Stepwise:
    """The library as the script calls it: each skill runs, prints its return, and stops the script on a failure."""

    def __init__(self, library: SkillLibrary, say: Callable[[str], None]):
        self._library = library
        self._say = say
        self.returns: list[Any] = []

    def __getattr__(self, skill: str) -> Callable[..., Any]:
        self._library.spec(skill)

        def call(target: str, *context: str, **params: Any):
            ret = self._library.run(skill, target, *context, **params)
            self.returns.append(ret)
            step = f"({' '.join([skill, target, *context])})"
            self._say(
                f"{len(self.returns):3d} {step:<28} {ret.outcome.value}{': ' + ret.message if ret.message else ''}"
            )
            if not ret.ok:
                raise SkillFailed(f"{step} returned {ret.outcome.value}")
            return ret

        return call


def run_script(
    body: Callable[[Any], None],
    scene: str,
    library: str,
    conditions: Sequence[tuple[str, str, str]],
    argv: Sequence[str] | None = None,
    say: Callable[[str], None] = print,
) -> int:
    """Run a plan script's `body` on the robot `--robot` names; 0 when every skill succeeded, 1 otherwise."""
    from lemmo.robots import DEFAULT_ROBOT, open_robot
    from lemmo.scene import load_scene

    parser = argparse.ArgumentParser(description="Run this plan on a registered robot.")
    parser.add_argument("--robot", default=DEFAULT_ROBOT, help="NAME[:OPTIONS] of a registered robot")
    parser.add_argument("--scene", default=scene, help="the scene file (default: the one it was planned for)")
    parser.add_argument("--seed", type=int, default=0, help="seed of a simulator's noise")
    parser.add_argument("--library", help="a skill library file or module to use (default: LIBRARY, by name)")
    args = parser.parse_args(argv)
    library_type = load_library(args.library) if args.library else library_by_name(library, "the script's LIBRARY")
    loaded = load_scene(args.scene)
    with open_robot(args.robot, loaded, seed=args.seed) as session:
        skills = library_type(session.robot, loaded)
        for skill, variant, source in conditions:
            skills.set_condition(
                skill, compile_condition(source, f"{skill}{'_' + variant if variant else ''}"), variant
            )
        stepwise = _Stepwise(skills, say)
        try:
            body(stepwise)
            status = 0
        except SkillFailed as failed:
            say(f"stopped: {failed}")
            status = EXIT_SKILL_FAILED
        outcome = session.outcome()
    if outcome is not None:
        done = ", ".join(f"{k}: {'done' if v else 'not done'}" for k, v in outcome.done.items())
        say(f"ground truth from {args.robot}: {'success' if outcome.success else 'failure'} ({done})")
    return status
