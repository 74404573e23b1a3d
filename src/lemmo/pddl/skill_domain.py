"""A skill library as a PDDL domain, and the check that a domain (e.g. one a reasoner wrote) matches its library.

Translation (the paper's Table I): O_t and O_e become the action's parameters `?target` and `?context`, typed by
the library; C_p the precondition, C_s the effect; the library's TYPES and PREDICATES the domain's declarations.
"""

from __future__ import annotations

from collections.abc import Callable

from lemmo.pddl.domain import Action, Domain, Literal, Parameter, Predicate
from lemmo.pddl.errors import Issue, PddlError
from lemmo.skills.library import ROOT_TYPE, SkillLibrary


def domain_from_library(library: type[SkillLibrary]) -> Domain:
    """The domain the library's author declared; PddlError names the skill whose declaration is wrong."""
    issues: list[Issue] = []

    def parsed(parse: Callable, text: str, skill_name: str | None):
        try:
            return parse(text)
        except PddlError as err:
            issues.extend(Issue(i.reason, action=skill_name) for i in err.issues)
            return None

    predicates = tuple(p for p in (parsed(Predicate.parse, d, None) for d in library.predicates()) if p is not None)
    actions = []
    for spec in library.skill_specs().values():
        precondition = tuple(lit for lit in (parsed(Literal.parse, t, spec.name) for t in spec.precondition) if lit)
        effect = tuple(lit for lit in (parsed(Literal.parse, t, spec.name) for t in spec.effect) if lit)
        parameters = tuple(Parameter(name, type_) for name, type_ in spec.pddl_parameters)
        actions.append(Action(spec.name, parameters, precondition, effect))
    if issues:
        raise PddlError(issues, source=f"library '{library.NAME}'")
    domain = Domain(library.NAME, library.types(), predicates, tuple(actions))
    problems = consistency_issues(domain)
    if problems:
        raise PddlError(problems, source=f"library '{library.NAME}'")
    return domain


def consistency_issues(domain: Domain, lines: Callable[[str, str | None], int | None] | None = None) -> list[Issue]:
    """What is wrong inside a domain: undeclared types or predicates, wrong arity or argument types, free variables.

    `lines(action, predicate)` gives the text line to name, when the domain came from text.
    """
    where = lines or (lambda action, token: None)
    issues: list[Issue] = []
    known_types = set(domain.types) | {"object"}
    for pred in domain.predicates:
        for param in pred.parameters:
            if param.type not in known_types:
                issues.append(
                    Issue(
                        f"predicate '{pred.name}' argument ?{param.name} has undeclared type '{param.type}'",
                        where(None, pred.name),
                    )
                )
    for action in domain.actions:
        for param in action.parameters:
            if param.type not in known_types:
                issues.append(
                    Issue(
                        f"parameter ?{param.name} has undeclared type '{param.type}'",
                        where(action.name, None),
                        action.name,
                    )
                )
        guards = [Literal(v.guard) for v in action.variant_preconditions]
        variant_literals = [v.literal for v in action.variant_preconditions]
        for part, literals in (
            ("precondition", (*action.precondition, *guards, *variant_literals)),
            ("effect", action.effect),
        ):
            for lit in literals:
                issues.extend(_literal_issues(domain, action, part, lit, where))
    return issues


def _literal_issues(domain: Domain, action: Action, part: str, lit: Literal, where) -> list[Issue]:
    line = where(action.name, lit.atom.predicate)
    pred = domain.predicate(lit.atom.predicate)
    if pred is None:
        declared = ", ".join(p.name for p in domain.predicates)
        return [
            Issue(
                f"{part} uses predicate '{lit.atom.predicate}', which is not declared (declared: {declared})",
                line,
                action.name,
            )
        ]
    if len(lit.atom.args) != pred.arity:
        return [
            Issue(
                f"{part} {lit} gives {len(lit.atom.args)} argument(s); '{pred.name}' takes {pred.arity}",
                line,
                action.name,
            )
        ]
    issues = []
    for arg, declared in zip(lit.atom.args, pred.parameters):
        param = action.parameter(arg[1:]) if arg.startswith("?") else None
        if param is None:
            issues.append(
                Issue(f"{part} {lit} uses '{arg}', which is not a parameter of the action", line, action.name)
            )
        elif not domain.is_subtype(param.type, declared.type):
            issues.append(
                Issue(
                    f"{part} {lit}: ?{param.name} is a {param.type}, '{pred.name}' expects a {declared.type} there",
                    line,
                    action.name,
                )
            )
    return issues


def library_issues(domain: Domain, library: type[SkillLibrary], lines: Callable | None = None) -> list[Issue]:
    """How a domain fails to match a library: an action that names no skill, or whose parameters differ from it."""
    where = lines or (lambda action, token: None)
    specs = library.skill_specs()
    issues: list[Issue] = []
    for action in domain.actions:
        spec = specs.get(action.name)
        if spec is None:
            issues.append(
                Issue(
                    f"names no skill of library '{library.NAME}' (skills: {', '.join(specs)})",
                    where(action.name, None),
                    action.name,
                )
            )
            continue
        expected = spec.pddl_parameters
        if len(action.parameters) != len(expected):
            roles = " and ".join(f"{role} ({type_})" for role, type_ in expected)
            issues.append(
                Issue(
                    f"has {len(action.parameters)} parameter(s); skill '{spec.name}' takes {roles}",
                    where(action.name, None),
                    action.name,
                )
            )
            continue
        for param, (role, type_) in zip(action.parameters, expected):
            fits = type_ == ROOT_TYPE and ROOT_TYPE not in domain.types or domain.is_subtype(param.type, type_)
            if not fits:
                issues.append(
                    Issue(
                        f"parameter ?{param.name} is a {param.type}; skill '{spec.name}' takes a {type_} as its {role}",
                        where(action.name, None),
                        action.name,
                    )
                )
    covered = {a.name for a in domain.actions}
    issues.extend(
        Issue(f"skill '{name}' of library '{library.NAME}' has no action in the domain")
        for name in specs
        if name not in covered
    )
    return issues


def check_domain(domain: Domain, library: type[SkillLibrary], source: str | None = None) -> Domain:
    """The domain, if it is consistent and matches the library; PddlError listing every problem otherwise."""
    issues = consistency_issues(domain) + library_issues(domain, library)
    if issues:
        raise PddlError(issues, source)
    return domain
