"""The messages between the planning side and `lemmo robot serve`, as pydantic models sent as JSON over ZeroMQ.

Every request carries an `id` its reply repeats; while a request is being served both sides send `Heartbeat`s
every `HEARTBEAT_S`, so each notices within the server's link timeout that the other is gone. Floats travel as
JSON numbers (exact: Python writes the shortest repr that reads back to the same double), NaN included.
"""

from __future__ import annotations

import base64
import json
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict

from lemmo.conditions.wire import ConditionWire, to_wire
from lemmo.geometry import Pose
from lemmo.skills.controller import ActionResult, Condition, Outcome
from lemmo.skills.motion import MotionKind, MotionLimits, MotionSpec

HEARTBEAT_S = 0.01
LINK_TIMEOUT_S = 0.05
"""The server's default: a motion is stopped when the planning side has been silent this long."""
CONNECT_TIMEOUT_S = 5.0
"""How long the planning side waits for the server's first word (it may be building a simulated world)."""


class _Message(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Heartbeat(_Message):
    kind: Literal["heartbeat"] = "heartbeat"


class Request(_Message):
    kind: Literal["request"] = "request"
    id: int
    method: str
    params: dict[str, Any] = {}


class Reply(_Message):
    kind: Literal["reply"] = "reply"
    id: int
    result: Any = None
    error: str | None = None
    error_type: str | None = None


class OpenParams(_Message):
    """Open a session: the scene (its YAML text) and the seed, as `RobotSpec.connect` takes them."""

    scene_yaml: str
    seed: int = 0


class Opened(_Message):
    robots: list[str]
    pushes_together: bool
    link_timeout_s: float
    robot: str
    """The served robot, as `--robot` named it on the server."""


class PerceiveParams(_Message):
    what: Literal["time_s", "resistance_force_n", "resistance_torque_nm", "is_grasped", "gripper_width_m", "ee_pose"]
    robot: str | None = None


class MoveToParams(_Message):
    robot: str
    position_m: list[float]
    quat_wxyz: list[float]
    speed_m_s: float
    timeout_s: float


class GraspParams(_Message):
    robot: str
    force_n: float
    timeout_s: float


class ReleaseParams(_Message):
    robot: str
    width_m: float
    timeout_s: float


class MotionParams(_Message):
    """A guarded motion (`lemmo.skills.motion.MotionSpec`) on the wire, sent as the `push` (one robot or several
    together) or `twist` request: its condition as data, every number as given."""

    kind: MotionKind
    robots: list[str]
    direction: list[float] | list[list[float]]
    until: ConditionWire
    limits: MotionLimits

    @classmethod
    def of(cls, spec: MotionSpec) -> MotionParams:
        """`spec` as sent; its condition must have a wire form (`lemmo.conditions.wire.to_wire`)."""
        direction = np.asarray(spec.direction, dtype=float).tolist()
        return cls(
            kind=spec.kind, robots=list(spec.robots), direction=direction, until=to_wire(spec.until), limits=spec.limits
        )

    @property
    def request(self) -> str:
        """The request it is sent as: `twist`, or `push` for one robot or several."""
        return "twist" if self.kind == "twist" else "push"

    def spec(self, until: Condition) -> MotionSpec:
        """The motion as the planning side asked for it, with `until` (the condition rebuilt from its wire form)."""
        return MotionSpec(self.kind, tuple(self.robots), np.asarray(self.direction, dtype=float), until, self.limits)


class ConditionSamples(_Message):
    """Every evaluation of an action's condition on the robot side, one entry per F/T sample (as `ActionTrace`):
    times, resistance force and torque as little-endian float64 and the condition's values as bytes, each in
    base64 (exact, and thousands of samples cost no JSON number parsing)."""

    t_s: str
    force_n: str
    torque_nm: str
    value: str
    consulted_from_s: float | None
    error: str | None

    @classmethod
    def of(cls, t_s, force_n, torque_nm, value, consulted_from_s, error) -> ConditionSamples:
        def packed(values, dtype) -> str:
            return base64.b64encode(np.asarray(values, dtype=dtype).tobytes()).decode()

        return cls(
            t_s=packed(t_s, "<f8"),
            force_n=packed(force_n, "<f8"),
            torque_nm=packed(torque_nm, "<f8"),
            value=packed(value, "u1"),
            consulted_from_s=consulted_from_s,
            error=error,
        )

    def unpacked(self) -> dict[str, Any]:
        """The samples as the lists `Probe.take` takes."""

        def values(text: str, dtype) -> list:
            return np.frombuffer(base64.b64decode(text), dtype=dtype).tolist()

        return {
            "t_s": values(self.t_s, "<f8"),
            "force_n": values(self.force_n, "<f8"),
            "torque_nm": values(self.torque_nm, "<f8"),
            "value": [bool(v) for v in values(self.value, "u1")],
            "consulted_from_s": self.consulted_from_s,
            "error": self.error,
        }


class ActionReply(_Message):
    outcome: Outcome
    message: str
    duration_s: float
    resistance_force_n: float
    resistance_torque_nm: float
    extra: dict[str, Any]
    samples: ConditionSamples | None = None

    @classmethod
    def of(cls, result: ActionResult, samples: ConditionSamples | None = None) -> ActionReply:
        return cls(
            outcome=result.outcome,
            message=result.message,
            duration_s=result.duration_s,
            resistance_force_n=result.resistance_force_n,
            resistance_torque_nm=result.resistance_torque_nm,
            extra={k: _plain(v) for k, v in result.extra.items()},
            samples=samples,
        )

    def result(self) -> ActionResult:
        return ActionResult(
            self.outcome, self.message, self.duration_s, self.resistance_force_n, self.resistance_torque_nm, self.extra
        )


class ImageReply(_Message):
    height_px: int
    width_px: int
    rgb_base64: str


def _plain(value: Any) -> Any:
    """numpy scalars and arrays as plain JSON values."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return value


def encode(message: _Message) -> bytes:
    return json.dumps(message.model_dump(), default=_plain).encode()


def decode(payload: bytes) -> Heartbeat | Request | Reply:
    """A message from its JSON; ValueError naming the problem for anything else."""
    data = json.loads(payload)
    kind = data.get("kind") if isinstance(data, dict) else None
    model = {"heartbeat": Heartbeat, "request": Request, "reply": Reply}.get(kind)
    if model is None:
        raise ValueError(f"not a lemmo robot message (kind {kind!r})")
    return model.model_validate(data)


def pose_to_lists(pose: Pose) -> tuple[list[float], list[float]]:
    return pose.position_m.tolist(), pose.quat_wxyz.tolist()


def pose_from_lists(position_m: list[float], quat_wxyz: list[float]) -> Pose:
    """The pose exactly as sent: it was normalised where it was made, and normalising again could move the last
    bit of a component (and a plan that runs remotely must run as it does locally)."""
    pose = object.__new__(Pose)
    object.__setattr__(pose, "position_m", np.asarray(position_m, dtype=float).reshape(3))
    object.__setattr__(pose, "quat_wxyz", np.asarray(quat_wxyz, dtype=float).reshape(4))
    return pose
