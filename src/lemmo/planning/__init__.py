"""Planning new scenes from a demonstration task plan, and executing plans with the planner in the loop.

`plan` the Plan artifact; `grounding` grounded skills -> plan steps (poses, parameters, conditions); `planner` the
symbolic and LLM planners; `state` the abstract state for re-planning; `monitor` the controller wrapper that
records every action; `executor` the skill-by-skill loop; `log` the execution log artifact.

The names below are imported when first used, so that `lemmo.planning.registry` is found without the planners'
dependencies (the LLM planner's openai client).
"""

from __future__ import annotations

import importlib

_EXPORTS = {
    "PlanError": "errors",
    "PlanningFailed": "errors",
    "ExecutionBounds": "executor",
    "ExecutionError": "executor",
    "Executor": "executor",
    "StepResult": "executor",
    "StepRun": "executor",
    "StepRunner": "executor",
    "execute": "executor",
    "run_step": "executor",
    "ExecutionLog": "log",
    "SkillRecord": "log",
    "load_execution_log": "log",
    "Plan": "plan",
    "PlanStep": "plan",
    "load_plan": "plan",
    "LLMPlanner": "planner",
    "Planner": "planner",
    "StepDecision": "planner",
    "SymbolicPlanner": "planner",
    "make_planner": "planner",
    "planner_for": "planner",
}


def __getattr__(name: str):
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'lemmo.planning' has no attribute {name!r}")
    value = getattr(importlib.import_module(f"lemmo.planning.{module}"), name)
    globals()[name] = value
    return value


__all__ = sorted(_EXPORTS)
