"""Planning new scenes from a demonstration task plan, and executing plans with the planner in the loop.

`plan` the Plan artifact; `grounding` grounded skills -> plan steps (poses, parameters, conditions); `planner` the
symbolic and LLM planners; `state` the abstract state for re-planning; `monitor` the controller wrapper that
records every action; `executor` the skill-by-skill loop; `log` the execution log artifact.
"""

from lemmo.planning.errors import PlanError, PlanningFailed
from lemmo.planning.executor import ExecutionBounds, ExecutionError, Executor, SkillMemory, execute
from lemmo.planning.log import ExecutionLog, SkillRecord, load_execution_log
from lemmo.planning.plan import Plan, PlanStep, load_plan
from lemmo.planning.planner import LLMPlanner, Planner, StepDecision, SymbolicPlanner, make_planner, planner_for

__all__ = [
    "ExecutionBounds",
    "ExecutionError",
    "ExecutionLog",
    "Executor",
    "LLMPlanner",
    "Plan",
    "PlanError",
    "PlanStep",
    "Planner",
    "PlanningFailed",
    "SkillMemory",
    "SkillRecord",
    "StepDecision",
    "SymbolicPlanner",
    "execute",
    "load_execution_log",
    "load_plan",
    "make_planner",
    "planner_for",
]
