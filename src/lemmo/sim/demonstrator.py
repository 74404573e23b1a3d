"""The generic demonstration recorder: a task's scripted demonstrator run in its simulated world, every sensor
recorded into a demonstration file with the ground truth beside it (each task's demonstrator supplies the script:
`lemmo.tasks.<task>.demonstrator`)."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from lemmo.demonstration import DemonstrationWriter
from lemmo.demonstration.video import ImageStorage
from lemmo.scene.model import Scene
from lemmo.sim.preview import write_preview
from lemmo.sim.recorder import CAMERA_SIZE_PX, Recorder, camera_calibration, demonstration_meta
from lemmo.sim.sim_robot import SimRobot
from lemmo.sim.world import SimWorld
from lemmo.skills.controller import ActionResult


def span(result: ActionResult, duration_s: float) -> ActionResult:
    """`result` with its duration replaced by the span of a composite step."""
    return ActionResult(
        outcome=result.outcome,
        message=result.message,
        duration_s=duration_s,
        resistance_force_n=result.resistance_force_n,
        resistance_torque_nm=result.resistance_torque_nm,
        extra=result.extra,
    )


@dataclass(frozen=True)
class RecordReport:
    """What a recording did: the file, the simulated and wall durations, each clip's final state."""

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
    a contact sheet and a video there (which need the camera)."""
    if preview_dir is not None and not camera:
        raise ValueError("a preview shows the camera: record with the camera to write one")
    started = time.perf_counter()
    world = make_world()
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
