"""Table I's peg rows: one peg carried over one hole of a kind (random shape and physics), then the row's skills
under the conditions judged: search and insert for a tight hole, insert for a loose one."""

from __future__ import annotations

from lemmo.eval.benchmark import ConditionRow
from lemmo.eval.table1 import ConditionSpec, ConditionTrial, row_condition
from lemmo.sim.sim_robot import SimRobot
from lemmo.tasks.peg.scene import random_peg_scene
from lemmo.tasks.peg.skills import PegSkillLibrary
from lemmo.tasks.peg.world import build_world


def peg_trial(spec: ConditionSpec, row: ConditionRow) -> ConditionTrial:
    kind = row.skills[-1][1]
    scene = random_peg_scene(spec.seed, kinds=[kind])
    hole = scene.goal_order[0]
    peg = scene.object(hole).peg
    world = build_world(scene, spec.seed)
    library = PegSkillLibrary(SimRobot(world), scene)
    returns = []
    ok = library.grasp(peg).ok and library.move_object(peg, hole).ok
    for skill, variant in row.skills if ok else ():
        condition = row_condition(spec, skill, variant)
        library.set_condition(skill, condition, variant)
        condition.reset()
        args = (peg, hole) if skill == "insert" else (peg,)
        result = library.run(skill, *args, **spec.params.get(skill, {}))
        returns.append(f"{skill}: {result.outcome.value}")
        if not result.ok:
            ok = False
            break
    seated = bool(world.seated()[hole])
    return ConditionTrial(
        row=spec.row, version=spec.version, index=spec.index, success=ok and seated, returns=returns, seated=seated
    )
