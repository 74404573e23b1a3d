"""The symbolic planner's demonstrated recovery cycles: a skill whose motion ran out before its condition held, and
which the demonstration repeated after a recovery, gets that recovery and the skill again, a bounded number of
times per target."""

from __future__ import annotations

import math

from lemmo.planning import SymbolicPlanner, execute
from lemmo.planning.executor import ExecutionBounds
from lemmo.planning.log import SkillRecord
from lemmo.planning.planner import CYCLES_PER_DEMONSTRATED, MIN_CYCLES, RecoveryCycle, recovery_cycles
from lemmo.planning.state import after_skill, initial_state
from lemmo.reasoning.demo_plan import DemoStep, DemoTaskPlan
from lemmo.tasks.cap.scene import random_cap_scene
from planning.doubles import SEAT_N_M_PER_RAD, THREAD_N_M, CapBench
from planning.fixtures import cable_demo_plan, cap_demo_plan


def cycling_demo_plan(cycles: int) -> DemoTaskPlan:
    """The cap demonstration with `cycles` release -> grasp -> tighten cycles after the first stroke."""
    demo = cap_demo_plan()
    grasp, move, tighten, release = demo.steps
    steps = [grasp, move, tighten, *[release, grasp, tighten] * cycles, release]
    return demo.model_copy(update={"steps": steps})


def test_the_cycle_is_derived_from_the_demonstrated_steps():
    assert recovery_cycles(cycling_demo_plan(3)) == {"tighten": RecoveryCycle("tighten", ("release", "grasp"), 3)}
    assert recovery_cycles(cycling_demo_plan(3))["tighten"].max_cycles == CYCLES_PER_DEMONSTRATED * 3
    assert recovery_cycles(cycling_demo_plan(1))["tighten"].max_cycles == max(MIN_CYCLES, CYCLES_PER_DEMONSTRATED)
    # One stroke: nothing repeated. The cable demonstration repeats grasp, stretch, release and (another) insert,
    # but with steps on other objects (the clips) between the repetitions.
    assert recovery_cycles(cap_demo_plan()) == {}
    assert recovery_cycles(cable_demo_plan()) == {}
    # Repeated straight away is a plain retry, not a cycle.
    demo = cap_demo_plan()
    grasp, move, tighten, release = demo.steps
    assert recovery_cycles(demo.model_copy(update={"steps": [grasp, move, tighten, tighten, release]})) == {}
    renamed = [
        DemoStep(skill=s.skill, target="lid" if s.skill == "tighten" else s.target, context=s.context)
        for s in cycling_demo_plan(2).steps
    ]
    assert recovery_cycles(demo.model_copy(update={"steps": renamed})) == {}  # the recovery is on another object


def _at_the_first_stroke(demo: DemoTaskPlan):
    """A scene, its planner, plan, and the abstract state before the plan's first tighten."""
    scene = random_cap_scene(1)
    planner = SymbolicPlanner(demo)
    plan = planner.plan(scene)
    problem = planner.problem(scene)
    state = initial_state(problem)
    first = next(i for i, s in enumerate(plan.steps) if s.skill == "tighten")
    for step in plan.steps[:first]:
        state = after_skill(state, planner.domain, problem, step.grounded())
    return scene, planner, plan.steps[first], list(plan.steps[first + 1 :]), state


def _ran_out(step, index: int = 0, outcome: str = "condition_never_met") -> SkillRecord:
    return SkillRecord(
        index=index,
        step=str(step),
        skill=step.skill,
        target=step.target,
        context=step.context,
        start_s=0.0,
        end_s=3.0,
        outcome=outcome,
    )


def test_a_tighten_that_ran_out_is_followed_by_release_grasp_tighten_then_the_rest_of_the_plan():
    scene, planner, tighten, rest, state = _at_the_first_stroke(cycling_demo_plan(2))
    decision = planner.next_step(scene, state, [_ran_out(tighten)], rest)
    assert decision.decision == "retry" and "cycle 1 of at most 4: release -> grasp -> tighten" in decision.reason
    assert [str(s) for s in decision.steps[:3]] == ["(release inner_cap)", "(grasp inner_cap)", str(tighten)]
    assert list(decision.steps[3:]) == rest
    assert decision.steps[2].condition == tighten.condition and decision.steps[2].params == tighten.params


def test_a_skill_never_repeated_in_the_demonstration_is_retried_in_place():
    scene, planner, tighten, rest, state = _at_the_first_stroke(cap_demo_plan())
    decision = planner.next_step(scene, state, [_ran_out(tighten)], rest)
    assert decision.decision == "retry" and str(decision.steps[0]) == str(tighten)
    assert "cycle" not in decision.reason


def test_only_a_motion_that_ran_out_is_cycled():
    scene, planner, tighten, rest, state = _at_the_first_stroke(cycling_demo_plan(2))
    decision = planner.next_step(scene, state, [_ran_out(tighten, outcome="torque_limit")], rest)
    assert decision.decision == "retry" and str(decision.steps[0]) == str(tighten)


def test_the_cycles_per_target_are_bounded():
    scene, planner, tighten, rest, state = _at_the_first_stroke(cycling_demo_plan(2))
    bound = planner.cycles["tighten"].max_cycles
    other = _ran_out(tighten).model_copy(update={"target": "outer_cap", "step": "(tighten outer_cap bottle)"})
    history = [other] * 3 + [_ran_out(tighten, i) for i in range(bound)]  # another cap's strokes do not count
    assert planner.next_step(scene, state, history, rest).decision == "retry"
    decision = planner.next_step(scene, state, [*history, _ran_out(tighten, bound)], rest)
    assert decision.decision == "abort" and decision.steps == ()
    assert f"{bound} demonstrated cycles of tighten on inner_cap used up (at most {bound})" in decision.reason


def test_on_the_bench_every_stroke_after_the_first_follows_a_release_and_a_grasp():
    scene = random_cap_scene(7)  # caps 150 and 100 deg from seated: 2 strokes each
    planner = SymbolicPlanner(cycling_demo_plan(2))
    log = execute(planner.plan(scene), CapBench(scene), scene, planner, ExecutionBounds(max_retries_per_step=4))
    assert log.status == "completed", log.reason
    past_seat_rad = (2.0 - THREAD_N_M) / SEAT_N_M_PER_RAD  # until the learned "tau_r > 2 N*m" holds
    for cap in scene.of_type("cap"):
        runs = [r for r in log.skills if r.target == cap.name]
        strokes = [i for i, r in enumerate(runs) if r.skill == "tighten"]
        assert len(strokes) == math.ceil((math.radians(cap.yaw_deg) + past_seat_rad) / 1.5) > 1
        for i in strokes[1:]:
            assert [r.skill for r in runs[i - 2 : i]] == ["release", "grasp"] and runs[i - 3].skill == "tighten"
            assert runs[i - 3].outcome == "condition_never_met" and runs[i - 3].decision == "retry"
        assert runs[strokes[-1]].ok


def test_the_executor_leaves_demonstrated_cycles_to_the_planners_bound():
    """A cycled retry is not capped by the per-step retry bound (the planner bounds cycles per target)."""
    from lemmo.planning.executor import ExecutionBounds, Executor
    from lemmo.planning.planner import StepDecision

    bounded = Executor._bounded
    self = type("E", (), {"bounds": ExecutionBounds(max_retries_per_step=2)})()
    step = "(tighten cap bottle)"
    attempts = {step: 5}
    assert bounded(self, StepDecision("retry", "ran out", cycle=True), step, attempts, 0).decision == "retry"
    assert bounded(self, StepDecision("retry", "ran out"), step, attempts, 0).decision == "abort"


def test_a_stroke_the_demonstrated_cycle_follows_is_a_recovery_not_a_skill_error():
    scene = random_cap_scene(7)
    planner = SymbolicPlanner(cycling_demo_plan(2))
    log = execute(planner.plan(scene), CapBench(scene), scene, planner, ExecutionBounds(max_retries_per_step=4))
    ran_out = [r for r in log.skills if r.outcome == "condition_never_met"]
    assert ran_out and all(r.recovery and not r.error for r in ran_out)
    assert log.skill_errors == [] and log.recoveries == ran_out
    assert f"{len(ran_out)} ended as the demonstrated recovery expects" in log.summary()
    assert log.summary().endswith("0 skill error(s)")
    assert {r.condition_signal for r in log.skills if r.skill == "tighten"} == {"resistance_torque_nm"}
    seated = next(r for r in log.skills if r.skill == "tighten" and r.ok)
    assert seated.diagnosis.startswith("condition held after") and "tau_r = " in seated.diagnosis  # what it reads


def test_a_stroke_retried_in_place_without_a_demonstrated_cycle_is_a_skill_error():
    scene = random_cap_scene(7)
    planner = SymbolicPlanner(cap_demo_plan())  # the demonstration tightened once: no cycle to follow
    log = execute(planner.plan(scene), CapBench(scene), scene, planner, ExecutionBounds(max_retries_per_step=4))
    ran_out = [r for r in log.skills if r.outcome == "condition_never_met"]
    assert ran_out and all(r.error and not r.recovery for r in ran_out)
    assert log.skill_errors == ran_out and f"{len(ran_out)} skill error(s): (tighten" in log.summary()
