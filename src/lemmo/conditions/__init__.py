"""Success conditions: the built-in threshold conditions library authors write (`builtin`), and the sandbox that
checks, compiles and runs the ones a reasoner writes as source text (`sandbox`). Reasoning writes conditions and
planning runs them, so they live apart from both.
"""

from lemmo.conditions.builtin import (
    FORCE_SIGNAL,
    TORQUE_SIGNAL,
    AllOf,
    AnyOf,
    ForceAbove,
    ForceBelow,
    ThresholdCondition,
    TorqueAbove,
    Travelled,
)
from lemmo.conditions.sandbox.compiled import CompiledCondition, compile_condition
from lemmo.conditions.sandbox.errors import ConditionError, ConditionRejected, SandboxError

__all__ = [
    "FORCE_SIGNAL",
    "TORQUE_SIGNAL",
    "AllOf",
    "AnyOf",
    "CompiledCondition",
    "ConditionError",
    "ConditionRejected",
    "ForceAbove",
    "ForceBelow",
    "SandboxError",
    "ThresholdCondition",
    "TorqueAbove",
    "Travelled",
    "compile_condition",
]
