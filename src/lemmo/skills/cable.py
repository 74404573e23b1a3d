"""`CableSkillLibrary`: mounting a cable onto clips with two robots, "leader" and "follower" (the paper's task).

The leader holds the cable throughout and carries it over each clip, drawing it taut along the slot (`move_object`;
the cable runs along each slot towards the next goal clip); the follower joins the grasp
near the clip (`grasp`), both pull the cable taut (`stretch`), push it down into the clip (`insert`), and the
follower lets go (`release`). `(grasped cable)` is the follower's grasp: the leader's never changes.

The author-declared domain deliberately lacks "stretched before insert": that precondition is learned from the
demonstration, and added with `Domain.with_precondition("insert", "(stretched ?target)")`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lemmo.geometry import Pose
from lemmo.scene.model import Scene
from lemmo.skills.conditions import ForceAbove, ForceBelow
from lemmo.skills.controller import ActionResult, PushesTogether
from lemmo.skills.object_skills import GraspParams, ObjectSkillLibrary, ReleaseParams, top_down, yaw_of
from lemmo.skills.library import skill

LEADER = "leader"
FOLLOWER = "follower"
_UP = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class CarryParams:
    """How the leader brings the cable over a clip and draws it taut along the slot."""

    carry_height_m: float = 0.045  # leader's hand above the clip's base while the cable lies over the slot
    lead_m: float = 0.03  # leader's hand this far past the clip along the slot when it comes down
    approach_height_m: float = 0.12  # travel height above the clip's base
    taut_force_n: float = 3.0  # then the leader draws the cable on along the slot until it pulls back this much
    draw_max_m: float = 0.35
    draw_speed_m_s: float = 0.03
    draw_force_limit_n: float = 15.0
    speed_m_s: float = 0.1
    timeout_s: float = 20.0


@dataclass(frozen=True)
class JoinParams(GraspParams):
    """Where the follower joins the grasp: `join_m` before the clip along the slot, at the carry height."""

    join_m: float = 0.03
    grasp_height_m: float = 0.04


@dataclass(frozen=True)
class StretchParams:
    """How far and how hard the follower pulls away from the leader to tension the cable."""

    force_limit_n: float = 30.0
    speed_m_s: float = 0.01
    max_distance_m: float = 0.05
    timeout_s: float = 10.0


@dataclass(frozen=True)
class InsertParams:
    """How the cable is pushed down into the clip: to the lips, then until the success condition holds."""

    engage_height_m: float = 0.03  # both hands come down to this height above the clip's base first
    engage_force_u_n: float = 6.0  # the push presses the cable onto the clip's lips until this force (U clip) ...
    engage_force_c_n: float = 12.0  # ... or this one (C clip, stiffer lips)
    force_limit_n: float = 30.0
    speed_m_s: float = 0.01
    max_depth_m: float = 0.03
    timeout_s: float = 10.0


class CableSkillLibrary(ObjectSkillLibrary):
    """Cable-centric skills: stretch and insert, with move_object, grasp and release assigned to two robots."""

    NAME = "cable"
    TYPES = {"cable": "thing", "clip": "thing"}
    PREDICATES = ("(stretched ?c - cable)", "(inserted ?c - cable ?k - clip)")

    def __init__(self, controller, scene):
        super().__init__(controller, scene)
        self._over: dict[str, tuple[str, np.ndarray]] = {}  # cable -> (clip it was carried over, slot direction)

    def robots_needed(self) -> tuple[str, ...]:
        return (LEADER, FOLLOWER)

    def hand(self, skill_name: str) -> str:
        return LEADER if skill_name == "move_object" else FOLLOWER

    @classmethod
    def goal_atoms(cls, scene: Scene) -> tuple[str, ...]:
        cable = scene.of_type("cable")[0].name
        return tuple(f"(inserted {cable} {clip})" for clip in scene.goal_order)

    @skill(
        target="cable",
        context="clip",
        pre=("(not (grasped ?target))", "(not (placed ?target))"),
        effect=("(at ?target ?context)", "(placed ?target)"),
        params=CarryParams,
    )
    def move_object(self, target, context, p):
        """The leader carries the cable over the clip, comes down past it and draws the cable taut along the slot."""
        here = self.controller.perception.ee_pose(LEADER)
        clip = self.object_pose(context)
        slot = self.run_direction(context)
        dest = clip.position_m + p.lead_m * slot
        travel_z = clip.position_m[2] + p.approach_height_m
        hand = top_down(dest, yaw_of(clip))
        for position in (np.r_[here.position_m[:2], travel_z], np.r_[dest[:2], travel_z], dest + p.carry_height_m * _UP):
            self.act(self.controller.move_to(LEADER, Pose(position, hand.quat_wxyz), p.speed_m_s, p.timeout_s))
        taut = ForceAbove(p.taut_force_n)
        self.act(self.controller.push(LEADER, slot, taut, p.draw_force_limit_n, p.draw_speed_m_s, p.draw_max_m, p.timeout_s))
        self._over[target] = (context, slot)

    @skill(target="cable", pre=("(not (holding))",), effect=("(grasped ?target)", "(holding)"), params=JoinParams)
    def grasp(self, target, p):
        """The follower joins the grasp on the cable just before the clip the leader carried it over."""
        self.require(target in self._over, f"grasp: '{target}' has not been carried over a clip, so there is no join point")
        clip_name, slot = self._over[target]
        clip = self.object_pose(clip_name)
        at = top_down(clip.position_m - p.join_m * slot + p.grasp_height_m * _UP, yaw_of(clip))
        self.grasp_at(FOLLOWER, target, at, p)

    @skill(
        target="cable",
        pre=("(grasped ?target)",),
        effect=("(not (grasped ?target))", "(not (holding))", "(not (stretched ?target))"),
        params=ReleaseParams,
    )
    def release(self, target, p):
        """The follower lets go of the cable (its tension goes with it) and backs off."""
        self.release_from(FOLLOWER, target, p)

    @skill(target="cable", pre=("(grasped ?target)",), effect=("(stretched ?target)",), params=StretchParams, success=ForceAbove(10.0))
    def stretch(self, target, p):
        """The follower pulls away from the leader along the cable until the cable is taut."""
        self._require_both_hands(target)
        perception = self.controller.perception
        apart = perception.ee_pose(FOLLOWER).position_m - perception.ee_pose(LEADER).position_m
        apart[2] = 0.0
        norm = float(np.linalg.norm(apart))
        self.require(norm > 1e-3, "stretch: the hands are at the same place, so there is no direction to pull in")
        self.act(
            self.controller.push(
                FOLLOWER, apart / norm, self.condition("stretch"), p.force_limit_n, p.speed_m_s, p.max_distance_m, p.timeout_s
            )
        )

    @skill(
        target="cable",
        context="clip",
        pre=("(at ?target ?context)", "(grasped ?target)"),
        effect=("(inserted ?target ?context)", "(not (at ?target ?context))", "(not (placed ?target))"),
        params=InsertParams,
        success={"U": ForceBelow(5.0), "C": ForceBelow(10.0)},
    )
    def insert(self, target, context, p):
        """Both hands come down over the clip and press the cable onto the lips, then through them.

        The success condition is evaluated only in the second push, which starts pressed on the lips: a condition
        such as "f_r < 5 N" then means the force fell after the cable snapped in. Variants are the clip kinds.
        """
        self._require_both_hands(target)
        kind = self.scene.object(context).kind
        clip_z = self.object_pose(context).position_m[2]
        perception = self.controller.perception
        for robot in (LEADER, FOLLOWER):
            here = perception.ee_pose(robot)
            low = Pose(np.r_[here.position_m[:2], clip_z + p.engage_height_m], here.quat_wxyz)
            self.act(self.controller.move_to(robot, low, p.speed_m_s, p.timeout_s))
        down = -_UP
        engage = ForceAbove(p.engage_force_u_n if kind == "U" else p.engage_force_c_n)
        for until in (engage, self.condition("insert", kind)):
            self.act(self._push_down(down, until, p))

    def _push_down(self, down: np.ndarray, until, p: InsertParams) -> ActionResult:
        """Both hands together where the controller can (follower first: the condition reads it), else the follower."""
        if isinstance(self.controller, PushesTogether):
            return self.controller.push_together(
                (FOLLOWER, LEADER), down, until, p.force_limit_n, p.speed_m_s, p.max_depth_m, p.timeout_s
            )
        return self.controller.push(FOLLOWER, down, until, p.force_limit_n, p.speed_m_s, p.max_depth_m, p.timeout_s)

    def run_direction(self, clip: str) -> np.ndarray:
        """The clip's slot direction (-sin yaw, cos yaw, 0), pointed the way the cable runs: to the next goal clip."""
        pose = self.object_pose(clip)
        slot = np.array([-np.sin(yaw_of(pose)), np.cos(yaw_of(pose)), 0.0])  # yaw 0: the slot runs along +y
        order = self.scene.goal_order
        i = order.index(clip) if clip in order else -1
        if 0 <= i < len(order) - 1:
            run = self.object_pose(order[i + 1]).position_m - pose.position_m
        elif i > 0:
            run = pose.position_m - self.object_pose(order[i - 1]).position_m
        else:
            return slot
        return slot if np.dot(run[:2], slot[:2]) >= 0.0 else -slot

    def _require_both_hands(self, target: str) -> None:
        perception = self.controller.perception
        for robot in (LEADER, FOLLOWER):
            self.require(perception.is_grasped(robot), f"both hands must hold '{target}'; {robot} holds nothing")
