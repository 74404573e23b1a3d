"""Classical planning for a domain and problem through unified-planning: Fast Downward, or pyperplan.

Engines: "fast-downward" (`up-fast-downward`, lama-first) is preferred when installed; "pyperplan" (greedy
best-first search with the FF heuristic, in process) is the fallback; "auto" picks the first available. Pyperplan
takes no negative or disjunctive preconditions (a variant's `imply`), so for it unified-planning compiles them away
and maps the plan back.

Goals are reached in the problem's order (the scene's goal order): the order is compiled into the task the
engine sees (`lemmo.pddl.goal_order`), so one engine call plans the whole scene. The plan is then validated step by
step against the original domain before it is returned.
"""

from __future__ import annotations

import contextlib
import functools
import os
import tempfile
import threading
import warnings
from typing import TYPE_CHECKING

from lemmo.errors import LemmoError
from lemmo.pddl.domain import Domain
from lemmo.pddl.goal_order import compile_goal_order, original_action
from lemmo.pddl.grounded import GroundedSkill
from lemmo.pddl.problem import Problem
from lemmo.pddl.validate import validate_plan

if TYPE_CHECKING:
    from unified_planning.environment import Environment

# unified-planning takes about a second to import; it is imported when a plan is first asked for, so the `lemmo`
# command starts fast.
ENGINES = ("fast-downward", "pyperplan")
_ENGINE_PARAMS = {
    "fast-downward": {"fast_downward_alias": "lama-first"},
    "pyperplan": {"search": "gbf", "heuristic": "hff"},
}


_CWD_LOCK = threading.Lock()


@contextlib.contextmanager
def _private_cwd():
    """Run the engine in a fresh temporary directory: Fast Downward's driver writes its translated task
    (output.sas) into the working directory, so two solves sharing one (parallel evaluation workers) clash."""
    with _CWD_LOCK, tempfile.TemporaryDirectory(prefix="lemmo-plan-") as tmp:
        here = os.getcwd()
        os.chdir(tmp)
        try:
            yield
        finally:
            os.chdir(here)


class PlanningError(LemmoError):
    """No plan was found (unsolvable, or the engine gave up), or the engine asked for is not installed."""


def _environment() -> Environment:
    """A fresh environment per solve: one shared across problems keeps their names and refuses to reuse them."""
    from unified_planning.environment import Environment

    env = Environment()
    env.credits_stream = None
    env.error_used_name = False  # scene objects are often named like their type ('cable' of type cable)
    return env


@functools.cache
def available_engines() -> tuple[str, ...]:
    """The engines of ENGINES that are installed here, in order of preference."""
    installed = set(_environment().factory.engines)
    return tuple(e for e in ENGINES if e in installed)


def resolve_engine(engine: str) -> str:
    """The engine 'auto' stands for, or `engine` itself once checked to be installed."""
    available = available_engines()
    if engine == "auto":
        if not available:
            raise PlanningError(f"no planning engine installed; lemmo uses {' or '.join(ENGINES)}")
        return available[0]
    if engine not in ENGINES:
        raise PlanningError(f"unknown engine '{engine}'; engines: auto, {', '.join(ENGINES)}")
    if engine not in available:
        raise PlanningError(f"engine '{engine}' is not installed here (installed: {', '.join(available) or 'none'})")
    return engine


def _solve_once(domain: Domain, problem: Problem, engine: str, timeout_s: float) -> list[GroundedSkill]:
    from unified_planning.engines import CompilationKind, PlanGenerationResultStatus
    from unified_planning.io import PDDLReader

    env = _environment()
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*already (defined|used)")  # allowed: see _environment
        warnings.filterwarnings("ignore", message="Pyperplan does not support timeout")
        up_problem = PDDLReader(env).parse_problem_string(domain.to_pddl(), problem.to_pddl())
        compiled = []
        for kind, present in (
            (CompilationKind.DISJUNCTIVE_CONDITIONS_REMOVING, up_problem.kind.has_disjunctive_conditions),
            (CompilationKind.NEGATIVE_CONDITIONS_REMOVING, up_problem.kind.has_negative_conditions),
        ):
            if engine != "pyperplan" or not present():
                continue
            with env.factory.Compiler(problem_kind=up_problem.kind, compilation_kind=kind) as compiler:
                compiled.append(compiler.compile(up_problem, kind))
            up_problem = compiled[-1].problem
        with _private_cwd(), env.factory.OneshotPlanner(name=engine, params=_ENGINE_PARAMS[engine]) as planner:
            result = planner.solve(up_problem, timeout=timeout_s)
    if result.status not in (
        PlanGenerationResultStatus.SOLVED_SATISFICING,
        PlanGenerationResultStatus.SOLVED_OPTIMALLY,
    ):
        goals = " ".join(g.to_pddl() for g in problem.goal)
        raise PlanningError(f"{engine} found no plan for {goals}: {result.status.name.lower()}")
    plan = result.plan
    for step in reversed(compiled):
        plan = plan.replace_action_instances(step.map_back_action_instance)
    return [
        GroundedSkill(original_action(ai.action.name), tuple(str(p.object()) for p in ai.actual_parameters))
        for ai in plan.actions
    ]


def solve(domain: Domain, problem: Problem, engine: str = "auto", timeout_s: float = 60.0) -> tuple[GroundedSkill, ...]:
    """A plan reaching the problem's goals in order; PlanningError when there is none or no engine to find it."""
    engine = resolve_engine(engine)
    task = compile_goal_order(domain, problem) or (domain, problem)
    plan = tuple(_solve_once(*task, engine, timeout_s))
    check = validate_plan(domain, problem, plan)
    if not check.ok:
        raise PlanningError(f"{engine}'s plan does not validate against domain '{domain.name}': {check.failure}")
    return plan
