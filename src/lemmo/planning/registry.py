"""The planners, found by name through the entry-point group `lemmo.planners`, as tasks and robots are.

The planner is named as the reasoner is (`--reasoner NAME[:ARGUMENT]`): `symbolic` and `llm:MODEL` ship with lemmo.
Each registration is a `PlannerSpec` that says what the planner needs (the network, the new scene's camera image) and
whether it decides deterministically, before anything is built; its factory, called as
`factory(argument, demo_plan, options)` with a `PlannerOptions`, returns a `Planner` (`lemmo.planning.planner`).
Looking a planner up imports only this module: the factory's module is imported when the planner is built.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

from lemmo.errors import LemmoError
from lemmo.utils.choice import ChoiceRegistry, ChoiceSpec

ENTRY_POINT_GROUP = "lemmo.planners"


class PlannerError(LemmoError):
    """A planner is not registered, its registration is broken, or its argument is missing or unexpected."""


@dataclass(frozen=True, kw_only=True)
class PlannerSpec(ChoiceSpec):
    """One registered planner and what it needs."""

    kind: ClassVar[str] = "planner"

    needs_network: bool = False
    """It calls a remote service (an LLM endpoint) while planning or monitoring."""
    reads_images: bool = False
    """It looks at the new scene's camera image: `plan(scene, image=...)` should be given one."""
    deterministic: bool = False
    """The same plan and the same returns give the same decisions, so the evaluation may execute an identical plan
    once for several groups (`lemmo.eval.sharing`)."""


@dataclass(frozen=True)
class PlannerOptions:
    """What every planner factory is given besides its argument and the demonstration task plan.

    Args:
        engine: the symbolic planner's engine (auto, fast-downward, pyperplan).
        llm: the LLM planner's endpoint and model (`lemmo.llm.LLMConfig`); None: from the argument and the
            environment.
        max_rounds: the LLM planner's answers checked before it gives up.
        library: the skill library (a `SkillLibrary` subclass) the command line chose (`--library PATH`); None: the
            one the demonstration task plan names, found by name only.
    """

    engine: str = "auto"
    llm: Any = None
    max_rounds: int = 3
    library: Any = None


_REGISTRY = ChoiceRegistry(ENTRY_POINT_GROUP, "planner", PlannerSpec, PlannerError, check=PlannerSpec.problem)

SYMBOLIC = PlannerSpec(
    name="symbolic",
    description="A classical planner on the learned PDDL domain; re-plans from the abstract state",
    factory="lemmo.planning.planner:symbolic_planner",
    deterministic=True,
)
LLM = PlannerSpec(
    name="llm",
    description="A chat model with the demonstration task plan as its example and the scene's image; every plan "
    "validated against the domain",
    factory="lemmo.planning.planner:llm_planner",
    argument="MODEL",
    example="llm:gpt-4o, llm:llava:13b",
    needs_network=True,
    reads_images=True,
)


refresh = _REGISTRY.refresh
"""Forget what was found, so that planners installed since (`pip install -e`) are found."""
planner_names = _REGISTRY.names
"""Every registered planner's name, sorted."""
get_planner = _REGISTRY.get
"""`get_planner(name)`: the planner registered as `name`; PlannerError listing the registered ones otherwise."""
parse_planner = _REGISTRY.parse
"""`parse_planner(text)`: the registered planner and its argument ('' for none) of `NAME` or `NAME:ARGUMENT`;
PlannerError naming the expected form otherwise."""
