"""The PDDL domain as typed data: types, predicates and actions whose preconditions and effects are literals.

This is the one representation every path shares: a skill library's declarations build it, a reasoner's PDDL text
is parsed into it (`lemmo.pddl.reader`), a learned precondition is added to it (`Domain.with_precondition`), and
`to_pddl()` writes it back as text. Conditions are conjunctions of literals (STRIPS with negative preconditions),
which is what both planners lemmo drives accept and what plan validation can explain atom by atom. The one
exception is a precondition for one variant of a contextual object (a tight hole, not a loose one), learned from a
demonstration: `(imply (kind-tight ?context) (found ?target))`, whose guard is a static fact of the scene.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, replace

from lemmo.pddl.errors import Issue, PddlError

VARIANT_PREFIX = "kind-"  # (kind-tight ?h): the object's `kind` is 'tight' (a static fact the scene gives)
ROOT_TYPE = "object"  # PDDL's implicit root; never written in parameter lists (the `pddl` parser rejects it there)

_NAME = r"[A-Za-z][A-Za-z0-9_\-]*"
_LITERAL = re.compile(rf"^\(\s*(?:(not)\s*\(\s*({_NAME})((?:\s+\??{_NAME})*)\s*\)|({_NAME})((?:\s+\??{_NAME})*))\s*\)$")
_TYPED_PARAMS = re.compile(rf"((?:\?{_NAME}\s+)*\?{_NAME})\s*-\s*({_NAME})")


@dataclass(frozen=True)
class Parameter:
    """A typed parameter of an action or predicate; `name` without the leading '?'."""

    name: str
    type: str

    def to_pddl(self) -> str:
        return f"?{self.name} - {self.type}"


@dataclass(frozen=True)
class Predicate:
    """A declared predicate and the types of its arguments."""

    name: str
    parameters: tuple[Parameter, ...] = ()

    @property
    def arity(self) -> int:
        return len(self.parameters)

    def to_pddl(self) -> str:
        return "(" + " ".join([self.name, *(p.to_pddl() for p in self.parameters)]) + ")"

    @classmethod
    def parse(cls, text: str) -> Predicate:
        """From a declaration such as '(inserted ?cable - cable ?clip - clip)'; every argument must be typed."""
        match = re.fullmatch(rf"\(\s*({_NAME})(.*)\)", text.strip(), flags=re.S)
        if not match:
            raise PddlError(Issue(f"'{text}' is not a predicate declaration like '(name ?x - type)'"))
        name, rest = match.group(1), match.group(2).strip()
        params: list[Parameter] = []
        consumed = 0
        for group in _TYPED_PARAMS.finditer(rest):
            if rest[consumed : group.start()].strip():
                break
            params.extend(Parameter(v.lstrip("?"), group.group(2)) for v in group.group(1).split())
            consumed = group.end()
        if rest[consumed:].strip():
            raise PddlError(
                Issue(f"predicate '{text}': every argument needs a type ('?x - type'), got '{rest[consumed:].strip()}'")
            )
        return cls(name, tuple(params))


@dataclass(frozen=True)
class Atom:
    """A predicate applied to arguments: variables ('?target') in a domain, object names in a problem or state."""

    predicate: str
    args: tuple[str, ...] = ()

    def to_pddl(self) -> str:
        return "(" + " ".join([self.predicate, *self.args]) + ")"

    def ground(self, binding: Mapping[str, str]) -> Atom:
        """Replace each variable by the object `binding` gives for it (variable names without '?')."""
        return Atom(self.predicate, tuple(binding[a[1:]] if a.startswith("?") else a for a in self.args))

    @classmethod
    def parse(cls, text: str) -> Atom:
        """From '(inserted cable clip1)'; a negated literal is not an atom."""
        literal = Literal.parse(text)
        if not literal.positive:
            raise PddlError(Issue(f"'{text}' is negated; a fact is a positive atom"))
        return literal.atom

    def __str__(self) -> str:
        return self.to_pddl()


@dataclass(frozen=True)
class Literal:
    """An atom or its negation: one conjunct of a precondition, or one add (positive) / delete (negative) effect."""

    atom: Atom
    positive: bool = True

    def to_pddl(self) -> str:
        return self.atom.to_pddl() if self.positive else f"(not {self.atom.to_pddl()})"

    def ground(self, binding: Mapping[str, str]) -> Literal:
        return Literal(self.atom.ground(binding), self.positive)

    @classmethod
    def parse(cls, text: str) -> Literal:
        """From '(stretched ?target)' or '(not (grasped ?target))'."""
        match = _LITERAL.match(text.strip())
        if not match:
            raise PddlError(Issue(f"'{text}' is not a literal like '(name ?x obj)' or '(not (name ?x))'"))
        if match.group(1):
            return cls(Atom(match.group(2), tuple(match.group(3).split())), positive=False)
        return cls(Atom(match.group(4), tuple(match.group(5).split())))

    def __str__(self) -> str:
        return self.to_pddl()


def variant_predicate(variant: str) -> str:
    """The static predicate that says an object is of `variant` (its kind)."""
    return f"{VARIANT_PREFIX}{variant}"


@dataclass(frozen=True)
class VariantPrecondition:
    """A precondition literal that applies only where the action's `parameter` is of `variant`."""

    variant: str
    parameter: str
    literal: Literal

    @property
    def guard(self) -> Atom:
        return Atom(variant_predicate(self.variant), (f"?{self.parameter}",))

    def to_pddl(self) -> str:
        return f"(imply {self.guard.to_pddl()} {self.literal.to_pddl()})"


def _literals(values: Iterable[Literal | str]) -> tuple[Literal, ...]:
    return tuple(v if isinstance(v, Literal) else Literal.parse(v) for v in values)


@dataclass(frozen=True)
class Action:
    """A skill as PDDL: typed parameters (O_t, then O_e), its pre-condition C_p and its effect C_s."""

    name: str
    parameters: tuple[Parameter, ...]
    precondition: tuple[Literal, ...] = ()
    effect: tuple[Literal, ...] = ()
    variant_preconditions: tuple[VariantPrecondition, ...] = ()

    def parameter(self, name: str) -> Parameter | None:
        return next((p for p in self.parameters if p.name == name), None)

    @property
    def context(self) -> Parameter | None:
        """The contextual object's parameter (O_e), which a variant is of; None for a skill without one."""
        return self.parameters[1] if len(self.parameters) > 1 else None

    def with_precondition(self, literal: Literal | str, variant: str = "") -> Action:
        """This action with one more precondition literal, for every grounding or (`variant`) only where its
        contextual object is of that variant; no change if it already has it."""
        (literal,) = _literals([literal])
        if not variant:
            return self if literal in self.precondition else replace(self, precondition=(*self.precondition, literal))
        if self.context is None:
            raise PddlError(Issue(f"'{self.name}' has no contextual object, so it has no variants", action=self.name))
        added = VariantPrecondition(variant, self.context.name, literal)
        if added in self.variant_preconditions:
            return self
        return replace(self, variant_preconditions=(*self.variant_preconditions, added))

    def to_pddl(self) -> str:
        def conj(parts: list[str]) -> str:
            return "(and " + " ".join(parts) + ")" if parts else "(and)"

        pre = [lit.to_pddl() for lit in self.precondition] + [v.to_pddl() for v in self.variant_preconditions]
        return (
            f"  (:action {self.name}\n"
            f"    :parameters ({' '.join(p.to_pddl() for p in self.parameters)})\n"
            f"    :precondition {conj(pre)}\n"
            f"    :effect {conj([lit.to_pddl() for lit in self.effect])})"
        )


@dataclass(frozen=True)
class Domain:
    """A PDDL domain: `types` maps each declared type to its parent (ROOT_TYPE for a top-level type)."""

    name: str
    types: Mapping[str, str]
    predicates: tuple[Predicate, ...]
    actions: tuple[Action, ...]

    def __post_init__(self) -> None:
        object.__setattr__(self, "types", dict(self.types))

    def action(self, name: str) -> Action | None:
        return next((a for a in self.actions if a.name == name), None)

    def predicate(self, name: str) -> Predicate | None:
        return next((p for p in self.predicates if p.name == name), None)

    def is_subtype(self, type_: str, ancestor: str) -> bool:
        """True when `type_` is `ancestor` or below it in the type hierarchy (every type is below ROOT_TYPE)."""
        if ancestor == ROOT_TYPE:
            return True
        seen: set[str] = set()
        while type_ != ROOT_TYPE and type_ not in seen:
            if type_ == ancestor:
                return True
            seen.add(type_)
            type_ = self.types.get(type_, ROOT_TYPE)
        return False

    @property
    def requirements(self) -> tuple[str, ...]:
        """What the domain uses: always STRIPS with typing; negative preconditions when any precondition is negated,
        disjunctive ones when a precondition is for one variant (an `imply`)."""
        reqs = [":strips", ":typing"]
        negated = [not lit.positive for a in self.actions for lit in a.precondition]
        negated += [not v.literal.positive for a in self.actions for v in a.variant_preconditions]
        if any(negated):
            reqs.append(":negative-preconditions")
        if any(a.variant_preconditions for a in self.actions):
            reqs.append(":disjunctive-preconditions")
        return tuple(reqs)

    def with_precondition(self, action: str, literal: Literal | str, variant: str = "") -> Domain:
        """This domain with one more precondition on `action`, e.g. a precondition learned from a demonstration;
        with `variant`, only where the action's contextual object is of that variant (its predicate is declared)."""
        found = self.action(action)
        if found is None:
            raise PddlError(
                Issue(
                    f"no action '{action}' in domain '{self.name}'; actions: {[a.name for a in self.actions]}",
                    action=action,
                )
            )
        changed = found.with_precondition(literal, variant)
        predicates = self.predicates
        if variant and self.predicate(variant_predicate(variant)) is None:
            kind = Predicate(variant_predicate(variant), (Parameter("o", found.context.type),))  # type: ignore[union-attr]
            predicates = (*predicates, kind)
        return replace(
            self, predicates=predicates, actions=tuple(changed if a.name == action else a for a in self.actions)
        )

    def to_pddl(self) -> str:
        by_parent: dict[str, list[str]] = {}
        for child, parent in self.types.items():
            by_parent.setdefault(parent, []).append(child)
        groups = [f"{' '.join(children)} - {parent}" for parent, children in by_parent.items() if parent != ROOT_TYPE]
        groups += by_parent.get(ROOT_TYPE, [])  # top-level types last, untyped: they are of type object
        lines = [
            f"(define (domain {self.name})",
            f"  (:requirements {' '.join(self.requirements)})",
            f"  (:types {' '.join(groups)})",
            "  (:predicates",
            *(f"    {p.to_pddl()}" for p in self.predicates),
            "  )",
            *(a.to_pddl() for a in self.actions),
            ")",
        ]
        return "\n".join(lines) + "\n"
