"""The paper's reported numbers (shared/paper/LEMMo-Plan.tex, Section "Experiments"), for side-by-side tables.

Table II is `\\label{tab: evaluation_task}` ("Evaluation on Task Planning"), Table I `\\label{tab: skill_condition}`
("Evaluation on Skill Condition"); values are read off those tables as printed (two decimals; real-robot trials,
GPT-4o as analyzer and planner; Table I with 20 trials per row). Each task that the paper evaluates has its
numbers in its benchmark (`lemmo.eval.benchmark`: `table_ii`, and each row's `paper`).
"""

from __future__ import annotations

from lemmo.eval.benchmark import benchmark

SOURCE = "LEMMo-Plan (ICRA 2025), Table II 'Evaluation on Task Planning' and Table I 'Evaluation on Skill Condition'"


def table_ii(task: str) -> dict[str, dict[str, float]]:
    """The paper's Table II for `task`: group -> metric -> value (empty where the paper reports none)."""
    return {g: dict(m) for g, m in benchmark(task).table_ii.items()}


def table_i(task: str, row: str) -> dict[str, tuple[str, float]]:
    """The paper's Table I row of `task`: version -> (condition as printed, success) (empty where it has none)."""
    found = benchmark(task).rows.get(row)
    return dict(found.paper) if found else {}
