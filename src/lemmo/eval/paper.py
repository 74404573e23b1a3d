"""The paper's reported numbers (shared/paper/LEMMo-Plan.tex, Section "Experiments"), for side-by-side tables.

Table II is `\\label{tab: evaluation_task}` ("Evaluation on Task Planning"), Table I `\\label{tab: skill_condition}`
("Evaluation on Skill Condition"); values are read off those tables as printed (two decimals; real-robot trials,
GPT-4o as analyzer and planner; Table I with 20 trials per row).
"""

from __future__ import annotations

SOURCE = "LEMMo-Plan (ICRA 2025), Table II 'Evaluation on Task Planning' and Table I 'Evaluation on Skill Condition'"

# task -> group -> metric -> value (Table II)
TABLE_II: dict[str, dict[str, dict[str, float]]] = {
    "cable": {
        "ours": {"reasonableness": 1.00, "executability": 0.91, "success": 0.91, "overall": 0.94},
        "A": {"reasonableness": 0.00, "executability": 0.95, "success": 0.15, "overall": 0.36},
        "B": {"reasonableness": 0.00, "executability": 0.95, "success": 0.15, "overall": 0.36},
        "C": {"reasonableness": 1.00, "executability": 1.00, "success": 0.00, "overall": 0.66},
        "D": {"reasonableness": 0.00, "executability": 0.90, "success": 0.00, "overall": 0.30},
    },
    "cap": {
        "ours": {"reasonableness": 1.00, "executability": 1.00, "success": 1.00, "overall": 1.00},
        "A": {"reasonableness": 0.00, "executability": 0.00, "success": 0.00, "overall": 0.00},
        "B": {"reasonableness": 0.00, "executability": 0.00, "success": 0.00, "overall": 0.00},
        "C": {"reasonableness": 1.00, "executability": 1.00, "success": 0.00, "overall": 0.66},
        "D": {"reasonableness": 1.00, "executability": 1.00, "success": 0.00, "overall": 0.66},
    },
}

# row -> version -> (condition as printed, success) (Table I; stretch is judged together with the insert)
TABLE_I: dict[str, dict[str, tuple[str, float]]] = {
    "insert_U": {"before": ("stretch f_r > 10 N; insert U f_r < 5 N", 0.00),
                 "after": ("stretch f_r > 9.5 N; insert U f_r < 2.5 N", 0.90)},
    "insert_C": {"before": ("stretch f_r > 10 N; insert C f_r < 10 N", 0.00),
                 "after": ("stretch f_r > 9.5 N; insert C f_r < 4.5 N", 0.50)},
    "tighten": {"before": ("tau_r > 0.02 N*m", 0.00), "after": ("tau_r > 2 N*m", 1.00)},
}
