"""Plans executed in the simulated cable world, judged by the world's ground truth (`lemmo.sim.outcome`).

The demonstration task plan is the test fixture (library domain + learned "(stretched ?target)" + sandbox
conditions). The sweeps over 10 random scenes are slow (each clip takes tens of simulated seconds).
"""

from __future__ import annotations

import os

import pytest
from planning.fixtures import cable_demo_plan

from lemmo.planning import SymbolicPlanner, execute
from lemmo.scene import Scene, random_cable_scene

os.environ.setdefault("MUJOCO_GL", "egl")
SWEEP = [(100 + i, 3 + i % 4) for i in range(10)]  # (seed, clips): 3-6 clips, U and C mixed, random poses
CABLE_LENGTH_M = 1.6  # random_cable_scene's 1 m cable is too short for the route over some 6-clip rows


def _execute(seed, n_clips, updated):
    from lemmo.sim.cable_world import CableWorld, world_spec
    from lemmo.sim.outcome import task_outcome
    from lemmo.sim.sim_robot import SimRobot

    drawn = random_cable_scene(seed, n_clips).model_dump()
    drawn["objects"][0]["length_m"] = CABLE_LENGTH_M
    scene = Scene.model_validate(drawn)
    planner = SymbolicPlanner(cable_demo_plan(updated=updated))
    plan = planner.plan(scene)
    robot = SimRobot(CableWorld(world_spec(scene), seed=seed))
    log = execute(plan, robot, scene, planner)
    return log, task_outcome(robot, scene)


def test_the_executor_drives_the_simulator_and_the_log_matches_what_it_did():
    log, outcome = _execute(7, 1, updated=True)
    assert list(outcome.done) == ["clip1"]
    assert log.skills[0].step == "(move_object cable clip1)"
    for record in log.skills:
        assert record.end_s >= record.start_s and record.actions
        assert record.ok == (record.outcome == "success") and (record.ok or record.message)
    assert (log.status == "completed") == (log.goals_believed_reached == ["(inserted cable clip1)"])


@pytest.mark.slow
@pytest.mark.parametrize("seed, n_clips", SWEEP)
def test_with_the_learned_conditions_every_clip_is_mounted_without_a_skill_error(seed, n_clips):
    log, outcome = _execute(seed, n_clips, updated=True)
    errors = [f"{s.step}: {s.outcome} ({s.diagnosis or s.message})" for s in log.skills if not s.ok]
    assert not errors and log.status == "completed", errors or log.reason
    assert outcome.success, outcome.done


@pytest.mark.slow
@pytest.mark.parametrize("seed, n_clips", SWEEP)
def test_with_the_initial_conditions_the_task_fails_and_the_executor_says_why(seed, n_clips):
    log, outcome = _execute(seed, n_clips, updated=False)
    assert not outcome.success
    inserts = [s for s in log.skills if s.skill == "insert"]
    assert inserts and all(s.diagnosis.startswith(("condition met too early", "force limit reached"))
                           for s in inserts), [s.diagnosis for s in inserts]

