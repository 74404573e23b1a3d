"""A scripted cable demonstration (test double): the streams and the tactile segmentation a correct recording of
the paper's procedure gives, per clip: the leader carries the cable over the clip and draws it taut, the follower
closes on it, pulls it taut across the table, both push it down (the resistance peaks on the lips and drops as it
snaps in), the follower opens and backs off."""

from __future__ import annotations

import numpy as np
import pytest

from lemmo.demonstration import (
    CameraCalibration,
    CameraStream,
    Demonstration,
    DemonstrationMeta,
    GripperStream,
    PoseStream,
    WrenchStream,
)
from lemmo.scene import default_scene_path, load_scene
from lemmo.tactile.segment import EventStatus, ObjectStatus, Segmentation, StatusInterval, TactileEvent

POSE_HZ, FT_HZ, CAMERA_HZ = 100.0, 500.0, 5.0
PEAK_N = {"U": 8.0, "C": 16.0}
TENSION_N = 11.0


class Script:
    """Piecewise-linear hand motions, forces and statuses, built phase by phase."""

    def __init__(self, robots):
        self.t = 0.0
        self.keys = {r: [(0.0, np.array([0.4, -0.3 if r == "follower" else 0.3, 0.15]))] for r in robots}
        self.width = {r: [(0.0, 0.006 if r == "leader" else 0.06, 0.0 if r == "leader" else 0.06)] for r in robots}
        self.force = {r: [(0.0, np.zeros(3))] for r in robots}
        self.status = {r: [(0.0, ObjectStatus.GRASPED if r == "leader" else ObjectStatus.NO_CONTACT)] for r in robots}

    def phase(self, duration_s, moves=None, forces=None, widths=None, statuses=None):
        start, self.t = self.t, self.t + duration_s
        for r, target in (moves or {}).items():
            self.keys[r] += [(start, self.keys[r][-1][1]), (self.t, np.asarray(target, float))]
        for r, f in (forces or {}).items():
            self.force[r] += [(start, self.force[r][-1][1]), (self.t, np.asarray(f, float))]
        for r, (w, cmd) in (widths or {}).items():
            self.width[r] += [(start + 0.05, w, cmd)]
        for r, s in (statuses or {}).items():
            self.status[r] += [(start, s)]
        return start


def _interp(keys, t):
    times = np.array([k[0] for k in keys])
    values = np.array([k[1] for k in keys])
    return np.stack([np.interp(t, times, values[:, i]) for i in range(values.shape[1])], axis=1)


def cable_script(scene, peak_drop=True):
    s = Script(["leader", "follower"])
    for name in scene.goal_order:
        clip = scene.object(name)
        x, y, _ = clip.position
        s.phase(1.0, moves={"leader": [x, y + 0.05, 0.06]})
        s.phase(
            0.4,
            moves={"leader": [x, y + 0.08, 0.06]},
            forces={"leader": [0, 0, 0]},
            statuses={"leader": ObjectStatus.UNDER_LINEAR_FORCE},
        )
        s.phase(0.6, moves={"follower": [x, y - 0.03, 0.04]}, statuses={"leader": ObjectStatus.GRASPED})
        s.phase(0.3, widths={"follower": (0.006, 0.0)}, statuses={"follower": ObjectStatus.GRASPED})
        s.phase(
            0.6,
            moves={"follower": [x, y - 0.036, 0.04]},
            forces={"follower": [0, TENSION_N, 0]},
            statuses={"follower": ObjectStatus.UNDER_LINEAR_FORCE},
        )
        s.phase(0.3)
        # Pushing down: the resistance (along -z, so +z on the sensor) peaks on the lips, then drops.
        down = {"follower": [x, y - 0.036, 0.025], "leader": [x, y + 0.08, 0.045]}
        s.phase(0.5, moves=down, forces={"follower": [0, TENSION_N, PEAK_N[clip.kind]]})
        s.phase(
            0.1,
            moves={"follower": [x, y - 0.036, 0.022]},
            forces={"follower": [0, TENSION_N, 1.0 if peak_drop else PEAK_N[clip.kind]]},
        )
        s.phase(0.3, moves={"follower": [x, y - 0.036, 0.021]})
        s.phase(
            0.3,
            widths={"follower": (0.06, 0.06)},
            forces={"follower": [0, 0, 0]},
            statuses={"follower": ObjectStatus.RELEASED},
        )
        s.phase(0.5, moves={"follower": [x, y - 0.036, 0.1]}, statuses={"follower": ObjectStatus.NO_CONTACT})
    s.phase(0.5)
    return s


def build_cable_demonstration(seed: int = 0, peak_drop: bool = True) -> tuple[Demonstration, Segmentation]:
    rng = np.random.default_rng(seed)
    scene = load_scene(default_scene_path("cable"))
    script = cable_script(scene, peak_drop)
    end = script.t
    meta = DemonstrationMeta(
        task="cable",
        task_description=scene.description,
        object_descriptions={o.name: o.description for o in scene.objects if o.description},
        scene=scene,
        robots=["leader", "follower"],
        cameras={
            "scene": CameraCalibration(
                width_px=64,
                height_px=48,
                fx_px=58,
                fy_px=58,
                cx_px=32,
                cy_px=24,
                table_from_camera=[[0, 0.7071, -0.7071, 1.25], [1, 0, 0, 0], [0, -0.7071, -0.7071, 0.75], [0, 0, 0, 1]],
            )
        },
        source="test",
    )
    demo = Demonstration(meta=meta)
    t_cam = np.arange(0, end, 1 / CAMERA_HZ)
    demo.add(CameraStream("scene", t_cam, frames=rng.integers(0, 255, (len(t_cam), 48, 64, 3), dtype=np.uint8)))
    t_pose = np.arange(0, end, 1 / POSE_HZ)
    t_ft = np.arange(0, end, 1 / FT_HZ)
    intervals, events = [], []
    for robot in ("leader", "follower"):
        position = _interp(script.keys[robot], t_pose)
        pose = np.hstack([position, np.tile([1.0, 0, 0, 0], (len(t_pose), 1))])
        demo.add(PoseStream(robot, t_pose, pose=pose))
        widths = script.width[robot]
        idx = np.searchsorted([w[0] for w in widths], t_pose, side="right") - 1
        demo.add(
            GripperStream(
                robot,
                t_pose,
                width_m=np.array([widths[i][1] for i in idx]),
                command_width_m=np.array([widths[i][2] for i in idx]),
            )
        )
        force = _interp(script.force[robot], t_ft) + rng.normal(0, 0.05, (len(t_ft), 3)) + rng.uniform(-1, 1, 3)
        demo.add(WrenchStream(robot, t_ft, wrench=np.hstack([force, rng.normal(0, 0.002, (len(t_ft), 3))])))
        statuses = script.status[robot]
        for k, (t0, status) in enumerate(statuses):
            t1 = statuses[k + 1][0] if k + 1 < len(statuses) else end
            intervals.append(StatusInterval(robot=robot, status=status, start_s=t0, end_s=t1))
            if k > 0:
                kind = EventStatus.CONTACT_ENDED if status is ObjectStatus.NO_CONTACT else EventStatus(status.value)
                events.append(TactileEvent(t_s=t0, robot=robot, status=kind, fingers=["left", "right"], confidence=0.9))
    events.sort(key=lambda e: e.t_s)
    segmentation = Segmentation(
        classifier="script",
        sensors=[],
        events=events,
        timeline=intervals,
        key_timestamps_s=sorted({e.t_s for e in events}),
    )
    return demo, segmentation


@pytest.fixture
def cable_demo():
    return build_cable_demonstration()


@pytest.fixture
def chat_server():
    """The loopback chat-completions server (tests/support), scripted per test."""
    from support.chat_server import ChatServer

    with ChatServer() as server:
        yield server
