"""PDDL domain text (written by a reasoner, or read from a file) parsed with the `pddl` package into a `Domain`.

Every problem found is reported with the line of the text and the action it is in: syntax errors, constructs lemmo
domains do not take (disjunctions, quantifiers, conditional effects: conditions are conjunctions of literals, and a
precondition may hold one variant's literal, `(imply (kind-tight ?context) (found ?target))`),
untyped parameters, undeclared predicates or types, wrong arity, variables that are not parameters, and — given a
skill library — actions that name no skill or whose parameters do not fit the skill's target and contextual object.
"""

from __future__ import annotations

import re
from pathlib import Path

from pddl.exceptions import PDDLValidationError
from pddl.logic.base import And, Imply, Not
from pddl.logic.predicates import Predicate as PddlPredicate
from pddl.logic.terms import Variable
from pddl.parser.domain import DomainParser

from lemmo.pddl.domain import (
    ROOT_TYPE,
    VARIANT_PREFIX,
    Action,
    Atom,
    Domain,
    Literal,
    Parameter,
    Predicate,
    VariantPrecondition,
)
from lemmo.pddl.errors import Issue, PddlError
from lemmo.pddl.skill_domain import consistency_issues, library_issues
from lemmo.skills.library import SkillLibrary

_CONSTRUCT_NAMES = {
    "Or": "'or'",
    "Imply": "'imply'",
    "ForallCondition": "'forall'",
    "ExistsCondition": "'exists'",
    "EqualTo": "'='",
    "When": "'when'",
    "Forall": "'forall'",
}


class _Lines:
    """Line numbers of actions, and of a predicate's uses inside an action or the :predicates section."""

    def __init__(self, text: str):
        self.text = text
        headers = [(m.group(1).lower(), m.start()) for m in re.finditer(r"\(\s*:action\s+([^\s()]+)", text, re.I)]
        self.spans: dict[str, tuple[int, int]] = {}
        for i, (name, start) in enumerate(headers):
            end = headers[i + 1][1] if i + 1 < len(headers) else len(text)
            self.spans.setdefault(name, (start, end))
        preds = re.search(r"\(\s*:predicates", text, re.I)
        pred_end = headers[0][1] if headers else len(text)
        self.predicates_span = (preds.start(), pred_end) if preds else None

    def line_at(self, offset: int) -> int:
        return self.text.count("\n", 0, offset) + 1

    def __call__(self, action: str | None, token: str | None) -> int | None:
        span = self.spans.get(action.lower()) if action else self.predicates_span
        if span is None:
            return None
        if token is not None:
            found = re.compile(rf"\(\s*{re.escape(token)}(?=[\s()])", re.I).search(self.text, span[0], span[1])
            if found:
                return self.line_at(found.start())
        return self.line_at(span[0])

    def action_at(self, line: int) -> str | None:
        for name, (start, end) in self.spans.items():
            if self.line_at(start) <= line and (end == len(self.text) or line < self.line_at(end)):
                return name
        return None


def _term(term) -> str:
    return f"?{term.name}" if isinstance(term, Variable) else str(term.name)


def _typed(name: str, tags, what: str, line: int | None, action: str | None, issues: list[Issue]) -> Parameter:
    tags = sorted(tags)
    if not tags:
        issues.append(Issue(f"{what} ?{name} has no type; write '?{name} - TYPE'", line, action))
        return Parameter(name, ROOT_TYPE)
    if len(tags) > 1:
        issues.append(Issue(f"{what} ?{name} has several types {tags} ('either'); give it one", line, action))
    return Parameter(name, tags[0])


def _literal(formula) -> Literal | None:
    """An atom or a negated atom, else None."""
    positive = not isinstance(formula, Not)
    inner = formula if positive else formula.argument
    if isinstance(inner, PddlPredicate):
        return Literal(Atom(str(inner.name), tuple(_term(t) for t in inner.terms)), positive)
    return None


def _variant_precondition(formula) -> VariantPrecondition | None:
    """`(imply (kind-V ?p) LITERAL)`, the one implication lemmo domains take, else None."""
    if not isinstance(formula, Imply) or len(formula.operands) != 2:
        return None
    guard, then = (_literal(f) for f in formula.operands)
    if guard is None or then is None or not guard.positive or len(guard.atom.args) != 1:
        return None
    if not guard.atom.predicate.startswith(VARIANT_PREFIX) or not guard.atom.args[0].startswith("?"):
        return None
    return VariantPrecondition(guard.atom.predicate.removeprefix(VARIANT_PREFIX), guard.atom.args[0][1:], then)


def _literals(
    formula, part: str, action: str, lines: _Lines, issues: list[Issue]
) -> tuple[tuple[Literal, ...], tuple[VariantPrecondition, ...]]:
    """The conjunction's literals, and (in a precondition) its variant preconditions."""
    if formula is None:
        return (), ()
    conjuncts = formula.operands if isinstance(formula, And) else (formula,)
    literals, variants = [], []
    for c in conjuncts:
        literal = _literal(c)
        if literal is not None:
            literals.append(literal)
            continue
        variant = _variant_precondition(c) if part == "precondition" else None
        if variant is not None:
            variants.append(variant)
            continue
        inner = c if not isinstance(c, Not) else c.argument
        construct = _CONSTRUCT_NAMES.get(type(inner).__name__, f"'{type(inner).__name__}'")
        keyword = construct.strip("'")
        issues.append(
            Issue(
                f"{part} uses {construct}; lemmo domains take a conjunction of literals (atoms and negated atoms) "
                f"and, in a precondition, '(imply ({VARIANT_PREFIX}VARIANT ?param) LITERAL)' only",
                lines(action, keyword),
                action,
            )
        )
    return tuple(literals), tuple(variants)


def _syntax_issue(err: Exception, lines: _Lines) -> Issue:
    line = getattr(err, "line", None)
    if isinstance(line, int) and line > 0:
        token, expected = getattr(err, "token", None), sorted(getattr(err, "expected", None) or ())
        if token is not None:
            reason = f"does not parse: unexpected '{token}' at column {err.column}"  # type: ignore[attr-defined]
            reason += f", expected one of {', '.join(expected)}" if expected else ""
        else:
            reason = f"does not parse: {str(err).strip().splitlines()[0]}"
        return Issue(reason, line, lines.action_at(line))
    message = str(err)
    if isinstance(err, PDDLValidationError) and "['object']" in message:
        offset = re.search(r"-\s*object\b", lines.text)
        line = lines.line_at(offset.start()) if offset else None
        return Issue(
            f"does not parse: {message}; this parser takes no 'object' in parameter lists: declare a root type "
            f"(lemmo's is 'thing') and type parameters with it",
            line,
            lines.action_at(line) if line else None,
        )
    return Issue(f"does not parse: {message}")


def parse_domain(text: str, library: type[SkillLibrary] | None = None, source: str | Path | None = None) -> Domain:
    """Parse PDDL domain text; with `library`, also check that every action is one of its skills, typed alike."""
    lines = _Lines(text)
    try:
        parsed = DomainParser()(text)
    except Exception as err:  # the pddl package raises lark's errors, its own validation errors, and others
        raise PddlError(_syntax_issue(err, lines), source) from None

    issues: list[Issue] = []
    types = {str(name): (str(parent) if parent else ROOT_TYPE) for name, parent in parsed.types.items()}
    predicates = []
    for pred in parsed.predicates:
        line = lines(None, str(pred.name))
        params = tuple(
            _typed(t.name, t.type_tags, f"predicate '{pred.name}' argument", line, None, issues) for t in pred.terms
        )
        predicates.append((line or 0, Predicate(str(pred.name), params)))
    actions = []
    for act in parsed.actions:
        name = str(act.name)
        line = lines(name, None)
        params = tuple(_typed(v.name, v.type_tags, "parameter", line, name, issues) for v in act.parameters)
        precondition, variants = _literals(act.precondition, "precondition", name, lines, issues)
        effect, _ = _literals(act.effect, "effect", name, lines, issues)
        actions.append((line or 0, Action(name, params, precondition, effect, variants)))
    domain = Domain(
        str(parsed.name),
        types,
        tuple(p for _, p in sorted(predicates, key=lambda x: (x[0], x[1].name))),
        tuple(a for _, a in sorted(actions, key=lambda x: (x[0], x[1].name))),
    )
    if issues:  # untyped parameters and unsupported constructs: further checks would only repeat them
        raise PddlError(sorted(issues, key=lambda i: i.line or 0), source)
    issues += consistency_issues(domain, lines)
    if library is not None:
        issues += library_issues(domain, library, lines)
    if issues:
        raise PddlError(sorted(issues, key=lambda i: i.line or 0), source)
    return domain


def read_domain(path: str | Path, library: type[SkillLibrary] | None = None) -> Domain:
    """Parse a domain file (see `parse_domain`)."""
    path = Path(path)
    if not path.is_file():
        raise PddlError(Issue("no such file"), path)
    return parse_domain(path.read_text(encoding="utf-8"), library, source=path)
