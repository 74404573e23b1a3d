"""Scripted tactile recordings from the synthesiser, with the events they should produce."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from lemmo.sim.tactile import LoadPhase, LoadScript, PadLoad, TactileImageSynth

FPS = 30.0
# What each scripted phase does to the object's status, and whether the change shows at the phase's start or end.
PHASE_EVENTS = {
    "grasp": ("grasped", "start"),
    "pull": ("under_linear_force", "start"),
    "ease": ("grasped", "end"),
    "twist": ("under_torque", "start"),
    "untwist": ("grasped", "end"),
    "release": ("released", "start"),
}


@dataclass
class Recording:
    """One sensor's scripted recording: times, frames, reference image and the script behind them."""

    t_s: np.ndarray
    frames: np.ndarray
    reference: np.ndarray
    script: LoadScript


def expected_events(script: LoadScript) -> list[tuple[float, str]]:
    """(t_s, status) of every status change the script makes; contact ends when a release phase ends."""
    events = []
    for start, phase in zip(script.phase_starts_s(), script.phases):
        if phase.label in PHASE_EVENTS:
            status, when = PHASE_EVENTS[phase.label]
            events.append((start if when == "start" else start + phase.duration_s, status))
        if phase.label == "release":
            events.append((start + phase.duration_s, "contact_ended"))
    return events


def task_script(kind: str, grip_n: float = 18.0, centre_m=(0.001, -0.001), load: float = 1.0, mirror: bool = False) -> LoadScript:
    """A cable-like (grasp, pull, ease, release) or cap-like (grasp, twist, untwist, release) script.

    `mirror` flips the shear's u component, as the facing finger of a parallel gripper sees it.
    """
    sign = -1.0 if mirror else 1.0
    grip = PadLoad(grip_n, center_m=centre_m)
    free = PadLoad(0.0, center_m=centre_m)
    if kind == "cable":
        loaded = PadLoad(grip_n, shear_force_n=(sign * 4.0 * load, 1.0 * load), center_m=centre_m)
        action, undo = LoadPhase(0.5, loaded, "pull"), LoadPhase(0.4, grip, "ease")
    elif kind == "cap":
        loaded = PadLoad(grip_n, torsion_nm=0.12 * load, center_m=centre_m)
        action, undo = LoadPhase(0.6, loaded, "twist"), LoadPhase(0.3, grip, "untwist")
    else:
        raise ValueError(kind)
    return LoadScript(
        (
            LoadPhase(0.6, free, "idle"),
            LoadPhase(0.4, grip, "grasp"),
            LoadPhase(0.7, grip, "hold"),
            action,
            LoadPhase(0.6, action.end, "hold"),
            undo,
            LoadPhase(0.7, grip, "hold"),
            LoadPhase(0.3, free, "release"),
            LoadPhase(0.6, free, "idle"),
        ),
        start=free,
    )


def record(script: LoadScript, seed: int = 0) -> Recording:
    synth = TactileImageSynth(seed=seed)
    t_s, frames = script.render(synth, FPS)
    return Recording(t_s, frames, synth.reference_image(), script)


def match_events(detected: list[tuple[float, str]], truth: list[tuple[float, str]], tol_s: float = 0.3):
    """(precision, recall): a detection is right when an unused true event of its status is within `tol_s`."""
    used = set()
    hits = 0
    for t, status in detected:
        best = None
        for k, (tt, ts) in enumerate(truth):
            if k not in used and ts == status and abs(tt - t) <= tol_s and (best is None or abs(tt - t) < abs(truth[best][0] - t)):
                best = k
        if best is not None:
            used.add(best)
            hits += 1
    precision = hits / len(detected) if detected else 1.0
    recall = hits / len(truth) if truth else 1.0
    return precision, recall


@pytest.fixture(scope="session")
def cable_recording() -> Recording:
    return record(task_script("cable"), seed=11)


@pytest.fixture(scope="session")
def cap_recording() -> Recording:
    return record(task_script("cap"), seed=12)


def two_finger_recordings(kind: str, robot: str = "leader", seed: int = 0) -> dict[str, Recording]:
    """Left and right finger of one gripper: facing pads (mirrored shear), slightly different contact centres."""
    return {
        f"{robot}/left": record(task_script(kind, centre_m=(0.001, -0.001)), seed=seed),
        f"{robot}/right": record(task_script(kind, centre_m=(-0.0015, 0.0005), mirror=True), seed=seed + 1),
    }


def tactile_demonstration(recordings: dict[str, Recording], with_reference: bool = True):
    """An in-memory Demonstration with the recordings as tactile streams, a small camera and a wrench stream."""
    from lemmo.demonstration import CameraStream, Demonstration, DemonstrationMeta, TactileStream, WrenchStream

    robots = sorted({name.split("/")[0] for name in recordings})
    demo = Demonstration(meta=DemonstrationMeta(task="cable", robots=robots, source="test"))
    span = max(float(r.t_s[-1]) for r in recordings.values())
    for name, rec in recordings.items():
        demo.add(TactileStream(name, rec.t_s, frames=rec.frames, reference=rec.reference if with_reference else None))
    t_cam = np.arange(0.0, span, 0.1)
    frames = np.zeros((len(t_cam), 24, 32, 3), np.uint8)
    frames[..., 0] = (np.arange(len(t_cam)) % 256)[:, None, None]
    demo.add(CameraStream("top", t_cam, frames=frames))
    t_ft = np.arange(0.0, span, 0.01)
    for robot in robots:
        demo.add(WrenchStream(robot, t_ft, wrench=np.random.default_rng(0).normal(0, 0.1, (len(t_ft), 6))))
    return demo


@pytest.fixture(scope="session")
def cable_pair() -> dict[str, Recording]:
    return two_finger_recordings("cable", seed=21)


@pytest.fixture(scope="session")
def cap_pair() -> dict[str, Recording]:
    return two_finger_recordings("cap", seed=31)
