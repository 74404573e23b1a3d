"""The scripted demonstrator of the peg task: for each goal hole, grasp its peg, carry it over the hole, search
where the hole is tight, push it home, let go.

Like a person at the haptic device it sees the scene (it reads the simulated pegs' state, which only `sim/` may):
it ends the search once the peg has dropped past the rim's chamfer into the hole, and the push once the peg is at the bottom and
the push feels firm (`FIRM_N`). It acts through the peg library's own skills on a `SimRobot`, so each skill
becomes one ground-truth `Segment`. It does not vary its motions with the seed, as the cable's and the cap's
demonstrators do; the seed draws the sensors' noise. The generic recorder (`lemmo.sim.demonstrator`) records it.
"""

from __future__ import annotations

from pathlib import Path

from lemmo.demonstration.ground_truth import GroundTruth, Segment
from lemmo.demonstration.video import ImageStorage
from lemmo.scene.model import Scene
from lemmo.sim.demonstrator import RecordReport, record_demonstration
from lemmo.sim.sim_robot import SimRobot
from lemmo.skills.library import SkillReturn
from lemmo.tasks.peg.skills import PegSkillLibrary
from lemmo.tasks.peg.world import ROBOT, PegWorld, world_spec

DROPPED_M = 0.0003  # the searching peg's tip this far below the rim's chamfer: it has found the hole
FIRM_N = 6.0  # the push home ends once the peg is at the bottom and resists this much
PAUSE_S = 0.3


class PegDemonstrator:
    """Performs the peg demonstration on a PegWorld through a SimRobot and logs the segments."""

    def __init__(self, world: PegWorld, robot: SimRobot, seed: int = 0):
        self.world = world
        self.scene = world.scene
        self.library = PegSkillLibrary(robot, self.scene)
        self.segments: list[Segment] = []

    def _run(self, skill: str, *args: str) -> SkillReturn:
        start = self.world.t_s
        result = self.library.run(skill, *args)
        self.segments.append(
            Segment(
                skill=skill,
                robot=ROBOT,
                start_s=start,
                end_s=self.world.t_s,
                target=args[0],
                context=args[1] if len(args) > 1 else None,
            )
        )
        self.world.run(PAUSE_S)
        return result

    def insert(self, hole: str) -> None:
        """Grasp the hole's peg, carry it over, search (a tight hole), push it home, release."""
        obj = self.scene.object(hole)
        peg, world = obj.peg, self.world
        dropped = lambda p: world.hole_of(peg) == hole and world.depth_m(peg) > world.spec.chamfer_m + DROPPED_M  # noqa: E731
        home = lambda p: world.inserted(peg, hole) and p.resistance_force_n() > FIRM_N  # noqa: E731
        self.library.set_condition("search", dropped)
        self.library.set_condition("insert", home, obj.kind)
        steps = [
            ("grasp", peg),
            ("move_object", peg, hole),
            *([("search", peg)] if obj.kind == "tight" else []),
            ("insert", peg, hole),
            ("release", peg),
        ]
        for step in steps:
            if not self._run(*step).ok and step[0] != "search":
                break

    def demonstrate(self, holes: list[str]) -> None:
        self.world.run(PAUSE_S)
        for hole in holes:
            self.insert(hole)

    def ground_truth(self) -> GroundTruth:
        """Segments so far and each peg's final state (its hole, depth, bottomed)."""
        return GroundTruth(
            segments=list(self.segments),
            object_states=self.world.peg_states(),
            extra={"physics": self.world.spec.physics},
        )


def record_peg(
    scene: Scene,
    out: str | Path,
    seed: int = 0,
    preview_dir: str | Path | None = None,
    images: ImageStorage = "video",
    camera: bool = True,
) -> RecordReport:
    """Record the peg demonstration in `scene` into `out` (see `record_demonstration`)."""
    return record_demonstration(
        scene,
        out,
        lambda: PegWorld(world_spec(scene), seed=seed, scene=scene),
        PegDemonstrator,
        seed,
        preview_dir,
        images,
        camera,
    )
