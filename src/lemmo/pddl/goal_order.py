"""Compile a problem's goal order into the planning task, so one call of any classical planner respects it.

For goals g_1..g_n in order, goal k may first become true only once goal k-1 has been reached. Each action that
adds an atom of a goal predicate P is split into copies:
- `A__lemmo_k` for goal k: its P-atom must be g_k (static `(lemmo-goal-k ...)`), goal k must be open
  (`(lemmo-open-k)`), and it opens goal k+1;
- `A__lemmo_other`: its P-atom must be one that is no goal (static `(lemmo-other-P ...)`).
Copies keep the original parameters, so a plan maps back by name alone (`original_action`). The compiled task is
for the planner only; plans are validated against the original domain.
"""

from __future__ import annotations

import itertools
from dataclasses import replace

from lemmo.pddl.domain import Action, Atom, Domain, Literal, Predicate
from lemmo.pddl.problem import Problem

_MARK = "__lemmo_"


def original_action(name: str) -> str:
    """The domain action a compiled copy stands for."""
    return name.split(_MARK, 1)[0]


def _tuples(domain: Domain, problem: Problem, pred: Predicate) -> list[tuple[str, ...]]:
    pools = [[n for n, t in problem.objects if domain.is_subtype(t, p.type)] for p in pred.parameters]
    return list(itertools.product(*pools))


def compile_goal_order(domain: Domain, problem: Problem) -> tuple[Domain, Problem] | None:
    """The compiled (domain, problem), or None when the order needs no compiling or an action adds two goal atoms."""
    if len(problem.goal) < 2:
        return None
    goal_preds = {g.predicate for g in problem.goal}
    adders = {
        a.name: [lit for lit in a.effect if lit.positive and lit.atom.predicate in goal_preds] for a in domain.actions
    }
    if any(len(lits) > 1 for lits in adders.values()):
        return None
    n = len(problem.goal)
    predicates = list(domain.predicates)
    init = set(problem.init) | {Atom("lemmo-open-1")}
    for k, goal in enumerate(problem.goal, start=1):
        signature = domain.predicate(goal.predicate).parameters  # type: ignore[union-attr]  # goals are checked
        predicates.append(Predicate(f"lemmo-goal-{k}", signature))
        predicates.append(Predicate(f"lemmo-open-{k}"))
        init.add(Atom(f"lemmo-goal-{k}", goal.args))
        if goal in problem.init:
            init.add(Atom(f"lemmo-open-{k + 1}"))
    predicates.append(Predicate(f"lemmo-open-{n + 1}"))
    goal_set = set(problem.goal)
    for name in sorted(goal_preds):
        pred = domain.predicate(name)
        predicates.append(Predicate(f"lemmo-other-{name}", pred.parameters))  # type: ignore[union-attr]
        for args in _tuples(domain, problem, pred):  # type: ignore[arg-type]
            if Atom(name, args) not in goal_set:
                init.add(Atom(f"lemmo-other-{name}", args))
    actions: list[Action] = []
    for action in domain.actions:
        if not adders[action.name]:
            actions.append(action)
            continue
        added = adders[action.name][0].atom
        actions.append(
            replace(
                action,
                name=f"{action.name}{_MARK}other",
                precondition=(*action.precondition, Literal(Atom(f"lemmo-other-{added.predicate}", added.args))),
            )
        )
        for k, goal in enumerate(problem.goal, start=1):
            if goal.predicate != added.predicate:
                continue
            actions.append(
                replace(
                    action,
                    name=f"{action.name}{_MARK}{k}",
                    precondition=(
                        *action.precondition,
                        Literal(Atom(f"lemmo-goal-{k}", added.args)),
                        Literal(Atom(f"lemmo-open-{k}")),
                    ),
                    effect=(*action.effect, Literal(Atom(f"lemmo-open-{k + 1}"))),
                )
            )
    compiled_domain = Domain(domain.name, domain.types, tuple(predicates), tuple(actions))
    return compiled_domain, replace(problem, init=frozenset(init))
