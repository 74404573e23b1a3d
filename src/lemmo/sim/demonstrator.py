"""The generic demonstration recorder: a task's scripted demonstrator run in its simulated world, every sensor
recorded into a demonstration file with the ground truth beside it (each task's demonstrator supplies the script:
`lemmo.tasks.<task>.demonstrator`, or a task package's own).

What it needs, checked before anything is recorded (`RecorderError` naming what is missing):
- the world (what `make_world` returns) is a `lemmo.sim.world.SimWorld` (a `lemmo.sim.builder.ComposedWorld` is
  one) with a truth reader `seated()`: per goal object, whether it is done (a `ComposedWorld` asks its props);
- the demonstrator type is constructed as `demonstrator_type(world, robot, seed=seed)` (robot: a
  `lemmo.sim.sim_robot.SimRobot` on the world) and has `demonstrate(goals)`, which performs the demonstration of
  the scene's goal objects in their goal order, and `ground_truth()`, which returns its
  `lemmo.demonstration.ground_truth.GroundTruth` (the segments it performed, the objects' final states).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

from lemmo.demonstration import DemonstrationWriter
from lemmo.demonstration.video import ImageStorage
from lemmo.errors import LemmoError
from lemmo.scene.model import Scene
from lemmo.sim.preview import write_preview
from lemmo.sim.recorder import CAMERA_SIZE_PX, Recorder, camera_calibration, demonstration_meta
from lemmo.sim.sim_robot import SimRobot
from lemmo.sim.world import SimWorld
from lemmo.skills.controller import ActionResult


def span(result: ActionResult, duration_s: float) -> ActionResult:
    """`result` with its duration replaced by the span of a composite step."""
    return replace(result, duration_s=duration_s)


class RecorderError(LemmoError):
    """A world or demonstrator lacks what the recorder needs (the module docstring lists it)."""


WORLD_NEEDS = ("seated",)
"""Methods the recorder calls on a world beyond a `SimWorld`'s own."""
DEMONSTRATOR_NEEDS = ("demonstrate", "ground_truth")
"""Methods the recorder calls on a demonstrator."""


def check_world(world: object) -> None:
    """Refuse a world the recorder cannot record.

    Args:
        world: what the task's `make_world` built.

    Raises:
        RecorderError: it is not a `SimWorld`, or lacks a method of `WORLD_NEEDS` (naming it).
    """
    name = type(world).__name__
    if not isinstance(world, SimWorld):
        raise RecorderError(
            f"world {name}: not a lemmo.sim.world.SimWorld; build it as a lemmo.sim.builder.ComposedWorld"
        )
    for method in WORLD_NEEDS:
        if not callable(getattr(world, method, None)):
            raise RecorderError(
                f"world {name} has no {method}(); the recorder needs it (per goal object, whether it is done): "
                "build the world as a lemmo.sim.builder.ComposedWorld, whose props answer it"
            )


def check_demonstrator(demonstrator_type: type) -> None:
    """Refuse a demonstrator type the recorder cannot run.

    Args:
        demonstrator_type: the task's demonstrator class.

    Raises:
        RecorderError: it lacks a method of `DEMONSTRATOR_NEEDS` (naming it).
    """
    for method in DEMONSTRATOR_NEEDS:
        if not callable(getattr(demonstrator_type, method, None)):
            raise RecorderError(
                f"demonstrator {demonstrator_type.__name__} has no {method}(); the recorder calls "
                "demonstrate(goals) and then ground_truth() (lemmo.sim.demonstrator)"
            )


@dataclass(frozen=True)
class RecordReport:
    """What a recording did: the file, the simulated and wall durations, per goal object whether it is done (the
    world's `seated()`: the field keeps the name results files carry)."""

    path: Path
    duration_s: float
    wall_s: float
    seated: dict[str, bool]
    preview: tuple[Path, Path] | None = None


def record_demonstration(
    scene: Scene,
    out: str | Path,
    make_world: Callable[[], SimWorld],
    demonstrator_type: type,
    seed: int = 0,
    preview_dir: str | Path | None = None,
    images: ImageStorage = "video",
    camera: bool = True,
) -> RecordReport:
    """Record a scripted demonstration of `scene` in the world `make_world` builds (every sensor, the camera unless
    `camera` is False) into `out` (HDF5, images stored as `images`), ground truth beside it; with `preview_dir`, also
    a contact sheet and a video there (which need the camera).

    Args:
        scene: the scene demonstrated.
        out: the demonstration file written.
        make_world: builds the world (what it must have: the module docstring).
        demonstrator_type: the task's demonstrator (what it must have: the module docstring).
        seed: the demonstrator's seed.
        preview_dir: where a contact sheet and a video are written too (None: none).
        images: how the file stores images.
        camera: False: record without the camera.

    Returns:
        What the recording did.

    Raises:
        ValueError: a preview without the camera.
        RecorderError: the world or the demonstrator lacks what the recorder needs; checked before anything is
            written.
    """
    if preview_dir is not None and not camera:
        raise ValueError("a preview shows the camera: record with the camera to write one")
    check_demonstrator(demonstrator_type)
    started = time.perf_counter()
    world = make_world()
    check_world(world)
    robot = SimRobot(world)
    demonstrator = demonstrator_type(world, robot, seed=seed)
    size = CAMERA_SIZE_PX if camera else None
    calibration = camera_calibration(world.model, world.data, *size) if size else None
    with DemonstrationWriter(out, demonstration_meta(scene, world, calibration), images=images) as writer:
        recorder = Recorder(world, writer, camera_size_px=size, seed=seed)
        t0 = world.t_s
        demonstrator.demonstrate(scene.goal_order)
        recorder.close()
        truth = demonstrator.ground_truth()
        truth.tactile_loads = recorder.load_tracks()
        writer.set_ground_truth(truth)
    preview = (
        write_preview(out, preview_dir, truth, recorder.loads, recorder.synths) if preview_dir is not None else None
    )
    return RecordReport(
        path=Path(out),
        duration_s=world.t_s - t0,
        wall_s=time.perf_counter() - started,
        seated=world.seated(),
        preview=preview,
    )
