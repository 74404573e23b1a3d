"""The paper's reported numbers (shared/paper/LEMMo-Plan.tex, Section "Experiments"), for side-by-side tables.

Table II is `\\label{tab: evaluation_task}` ("Evaluation on Task Planning"), Table I `\\label{tab: skill_condition}`
("Evaluation on Skill Condition"); values are read off those tables as printed (two decimals; real-robot trials,
GPT-4o as analyzer and planner; Table I with 20 trials per row). Each task that the paper evaluates carries its
numbers in its TaskSpec (`TaskSimulator.paper_table_ii`, `ConditionRow.paper`).
"""

from __future__ import annotations

from lemmo.tasks import get_task

SOURCE = "LEMMo-Plan (ICRA 2025), Table II 'Evaluation on Task Planning' and Table I 'Evaluation on Skill Condition'"


def table_ii(task: str) -> dict[str, dict[str, float]]:
    """The paper's Table II for `task`: group -> metric -> value (empty where the paper reports none)."""
    spec = get_task(task)
    return {g: dict(m) for g, m in spec.simulator.paper_table_ii.items()} if spec.simulator else {}


def table_i(task: str, row: str) -> dict[str, tuple[str, float]]:
    """The paper's Table I row of `task`: version -> (condition as printed, success) (empty where it has none)."""
    spec = get_task(task)
    found = spec.simulator.condition_rows.get(row) if spec.simulator else None
    return dict(found.paper) if found else {}
