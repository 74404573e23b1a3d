"""No demonstrated span is dropped in silence: a carry the library's move skill does not fit, a carry that ends at no
object, and a force no skill shows are reported with their time span and why no skill fitted; what the plan's
steps explain is not."""

from __future__ import annotations

from lemmo.reasoning.demo_plan import DemoStep
from lemmo.reasoning.observed_state import HandState, ObservedState
from lemmo.reasoning.recognition import observations, recognize, unexplained_spans
from lemmo.reasoning.recognition.observing import Observation
from lemmo.reasoning.signals import Track
from lemmo.scene import default_scene_path, load_scene
from lemmo.skills.library import skill
from lemmo.tasks.cap.skills import CapSkillLibrary
from lemmo.tasks.peg.skills import CarryParams, PegSkillLibrary
from support.recognition import domain_and_problem, piecewise_track

TRAY = (0.42, -0.06, 0.1)  # over peg1
HOLE = (0.59, -0.04, 0.1)  # over hole1
NOWHERE = (0.42, 0.25, 0.1)  # over no object of the peg scene


class CarryNeedsFound(PegSkillLibrary):
    """A library whose carry does not fit a plain grasp, carry, release: it asks for a found peg first."""

    NAME = "carry_needs_found"

    @skill(
        target="peg",
        context="hole",
        pre=("(grasped ?target)", "(found ?target)"),
        effect=("(at ?target ?context)", "(placed ?target)"),
        params=CarryParams,
    )
    def move_object(self, target, context, p):
        """Carry the held peg over the hole (declarations only: nothing here runs)."""


def _tracks(full):
    def get(robot, t0, t1):
        inside = (full.t_s >= t0 - 1e-9) & (full.t_s <= t1 + 1e-9)
        return Track(full.t_s[inside], full.position_m[inside], full.quat_wxyz[inside])

    return get


def _state(t, status, holding, position, near):
    return ObservedState(t, {"robot": HandState("robot", status, holding, position, near)})


def _grasp_carry_release(to, near_to):
    """The robot closes on peg1 at 1 s, carries it (2-4 s) to `to` and lets go there at 5 s."""
    track = piecewise_track([(0.0, TRAY), (2.0, TRAY), (4.0, to), (6.0, to)])
    states = [
        _state(0.0, "no_contact", False, TRAY, "peg1"),
        _state(1.0, "grasped", True, TRAY, "peg1"),
        _state(4.5, "grasped", True, to, near_to),
        _state(5.0, "released", False, to, near_to),
    ]
    return states, _tracks(track)


def _plan_steps(library, task, observed):
    domain, problem = domain_and_problem(library, task)
    steps = [
        DemoStep(
            skill=s.skill.name,
            target=s.skill.args[0],
            context=s.skill.args[1] if len(s.skill.args) > 1 else None,
            robot=s.observation.robot if s.observation else None,
            start_s=s.observation.t_s if s.observation else None,
            end_s=s.observation.end_s if s.observation else None,
            observed=s.observation is not None,
        )
        for s in recognize(domain, problem, library, observed)
    ]
    return steps, domain, problem


def test_a_carry_the_move_skill_does_not_fit_is_reported_with_its_span_and_the_unmet_precondition():
    scene = load_scene(default_scene_path("peg"))
    states, tracks = _grasp_carry_release(HOLE, "hole1")
    observed = observations(states, 6.0, tracks, scene)
    assert [o.kind for o in observed] == ["grasp", "move", "release"]
    steps, domain, problem = _plan_steps(CarryNeedsFound, "peg", observed)
    assert "move_object" not in [s.skill for s in steps if s.observed]  # recognition could not place the carry
    (span,) = unexplained_spans(observed, steps, CarryNeedsFound, domain, problem, states, 6.0, tracks, scene)
    assert (span.robot, span.kind) == ("robot", "move")
    assert (span.t_start_s, span.t_end_s) == (4.5, 5.0)  # from where the hand shows at the hole to the release
    assert "(move_object peg1 hole1) needs (found peg1)" in span.reason
    assert "move of the held object to 'hole1'" in span.line()


def test_the_same_carry_with_the_shipped_library_is_explained():
    scene = load_scene(default_scene_path("peg"))
    states, tracks = _grasp_carry_release(HOLE, "hole1")
    observed = observations(states, 6.0, tracks, scene)
    steps, domain, problem = _plan_steps(PegSkillLibrary, "peg", observed)
    assert "move_object" in [s.skill for s in steps if s.observed]
    assert unexplained_spans(observed, steps, PegSkillLibrary, domain, problem, states, 6.0, tracks, scene) == []


def test_a_carry_to_no_object_within_the_matching_radius_is_reported():
    scene = load_scene(default_scene_path("peg"))
    states, tracks = _grasp_carry_release(NOWHERE, None)
    observed = observations(states, 6.0, tracks, scene)
    assert [o.kind for o in observed] == ["grasp", "release"]  # nothing shows a move
    steps, domain, problem = _plan_steps(PegSkillLibrary, "peg", observed)
    (span,) = unexplained_spans(observed, steps, PegSkillLibrary, domain, problem, states, 6.0, tracks, scene)
    assert span.kind == "carry" and (span.t_start_s, span.t_end_s) == (1.0, 5.0)
    assert "31.0 cm from 'peg1'" in span.observed and "no scene object within 0.08 m" in span.reason


def test_a_kind_no_skill_shows_is_reported_unless_it_falls_in_a_step():
    scene = load_scene(default_scene_path("cap"))
    domain, problem = domain_and_problem(CapSkillLibrary, "cap")
    force = Observation(9.7, 10.4, "robot", "force", "bottle", True)
    moved = DemoStep(skill="move_object", target="cap", context="bottle", robot="robot", start_s=9.7, end_s=10.4)
    args = (CapSkillLibrary, domain, problem, [], 20.0, None, scene)
    assert unexplained_spans([force], [moved], *args) == []  # the cap set down on the bottle, as the move ends
    (span,) = unexplained_spans([force], [], *args)
    assert span.reason.startswith("no skill of the library shows a force")
