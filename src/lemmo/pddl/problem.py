"""A PDDL problem from a scene: its objects, the current facts, and the goal in the scene's order.

At the start of a task the facts are empty (nothing grasped, placed or done: closed world); during execution the
caller passes what is known now — effects of the skills that returned success, and what perception reports
(`lemmo.skills` libraries' `observed_facts`) — and re-plans from there.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from lemmo.pddl.domain import VARIANT_PREFIX, Atom, Domain
from lemmo.pddl.errors import Issue, PddlError
from lemmo.scene.model import Scene
from lemmo.skills.library import SkillLibrary
from lemmo.skills.loading import load_library


@dataclass(frozen=True)
class Problem:
    """Objects (name -> type), the facts that hold now, and goal atoms in the order they are to be reached.
    `static` facts (which variant each object is: `(kind-tight hole1)`) are part of `init` in every state."""

    name: str
    domain: str
    objects: tuple[tuple[str, str], ...]
    init: frozenset[Atom]
    goal: tuple[Atom, ...]
    static: frozenset[Atom] = frozenset()

    def __post_init__(self) -> None:
        object.__setattr__(self, "init", frozenset(self.init) | self.static)

    def object_type(self, name: str) -> str | None:
        return next((t for n, t in self.objects if n == name), None)

    def with_state(self, facts: Iterable[Atom], goal: tuple[Atom, ...] | None = None) -> Problem:
        """The same objects from another state (and optionally fewer goals): one step of re-planning."""
        goal = self.goal if goal is None else goal
        return Problem(self.name, self.domain, self.objects, frozenset(facts), goal, self.static)

    def to_pddl(self) -> str:
        by_type: dict[str, list[str]] = {}
        for name, type_ in self.objects:
            by_type.setdefault(type_, []).append(name)
        objects = " ".join(f"{' '.join(names)} - {type_}" for type_, names in by_type.items())
        init = " ".join(a.to_pddl() for a in sorted(self.init, key=lambda a: (a.predicate, a.args)))
        goal = " ".join(a.to_pddl() for a in self.goal)
        return (
            f"(define (problem {self.name})\n"
            f"  (:domain {self.domain})\n"
            f"  (:objects {objects})\n"
            f"  (:init {init})\n"
            f"  (:goal (and {goal})))\n"
        )


def _atom(value: Atom | str) -> Atom:
    return value if isinstance(value, Atom) else Atom.parse(value)


def check_atom(domain: Domain, objects: dict[str, str], atom: Atom, what: str) -> Issue | None:
    """Why a ground atom does not fit the domain and objects, or None when it does."""
    pred = domain.predicate(atom.predicate)
    if pred is None:
        return Issue(f"{what} {atom}: domain '{domain.name}' declares no predicate '{atom.predicate}'")
    if len(atom.args) != pred.arity:
        return Issue(f"{what} {atom}: '{pred.name}' takes {pred.arity} argument(s)")
    for arg, param in zip(atom.args, pred.parameters):
        if arg not in objects:
            return Issue(f"{what} {atom}: '{arg}' is not an object of the problem ({', '.join(objects)})")
        if not domain.is_subtype(objects[arg], param.type):
            return Issue(f"{what} {atom}: '{arg}' is a {objects[arg]}, '{pred.name}' expects a {param.type}")
    return None


def problem_from_scene(
    scene: Scene,
    domain: Domain,
    library: type[SkillLibrary] | None = None,
    facts: Iterable[Atom | str] = (),
    name: str = "scene",
) -> Problem:
    """Objects typed by the scene, `facts` as the initial state, and the library's goal atoms for the scene.

    `library` defaults to the shipped library of the scene's task. PddlError when an object's type, a fact or a
    goal does not fit the domain.
    """
    if library is None:
        library = load_library(scene.task)
    objects = {o.name: o.type for o in scene.objects}
    issues = [
        Issue(
            f"scene object '{n}' has type '{t}', which domain '{domain.name}' does not declare (types: {', '.join(domain.types)})"
        )
        for n, t in objects.items()
        if t not in domain.types
    ]
    init = [_atom(f) for f in facts]
    goal = [_atom(g) for g in library.goal_atoms(scene)]
    static = {
        Atom(pred.name, (o.name,))
        for pred in domain.predicates
        if pred.name.startswith(VARIANT_PREFIX) and pred.arity == 1
        for o in scene.objects
        if getattr(o, "kind", None) == pred.name.removeprefix(VARIANT_PREFIX)
        and domain.is_subtype(o.type, pred.parameters[0].type)
    }
    if not issues:
        issues += [i for a in init if (i := check_atom(domain, objects, a, "fact")) is not None]
        issues += [i for a in goal if (i := check_atom(domain, objects, a, "goal")) is not None]
    if issues:
        raise PddlError(issues, source=f"problem for {scene.task} scene")
    return Problem(name, domain.name, tuple(objects.items()), frozenset(init), tuple(goal), frozenset(static))
