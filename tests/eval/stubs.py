"""Stand-ins for the slow parts of a trial (recording, segmentation, the simulated world), so the trial logic and
the runner are tested in seconds: the analyzer gives the test fixture's task plan (group C: initial conditions),
the world is the kinematic `CableBench`, whose `seated` is its ground truth."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from lemmo.eval import trial as trial_module
from planning.doubles import CableBench
from planning.fixtures import cable_demo_plan

__all__ = [
    "BenchWorld",
    "cable_demo_plan",
    "empty_segmentation",
    "fake_analyze",
    "fake_record",
    "install",
    "stub_trial",
]


class BenchWorld:
    """Stands in for `lemmo.sim.session.SimSession`."""

    def __init__(self, scene, seed=0, video=False):
        self.robot = CableBench(scene)

    def image(self):
        return None

    def outcome(self):
        return SimpleNamespace(done=dict(self.robot.seated))

    frames: list = []
    fps = 0.0

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return None


def fake_record(task, out, seed=0, camera=True):
    out.write_bytes(b"")
    return SimpleNamespace(duration_s=1.0, seated={"clip1": True})


def empty_segmentation():
    """A segmentation with no events (what a cached one needs to be: a real Segmentation)."""
    from lemmo.tactile.segment import Segmentation

    return Segmentation(classifier="analytic", sensors=[], events=[], timeline=[], key_timestamps_s=[])


def fake_analyze(demo, library, reasoner, ablation="none", segmentation=None, progress=None):
    if ablation == "A":
        raise RuntimeError("the reasoner's endpoint is down")
    return cable_demo_plan(updated=ablation != "C", ablation=ablation)


def install(monkeypatch=None) -> None:
    """Replace record, segment, analyze and the world (with a pytest monkeypatch, or for good in a worker)."""
    import lemmo.pipeline as lemmo_pipeline
    import lemmo.reasoning.analyzer as analyzer
    import lemmo.sim.session as session
    import lemmo.tactile.pipeline as pipeline

    targets = [
        (lemmo_pipeline, "record_demonstration", fake_record),
        (session, "SimSession", BenchWorld),
        (pipeline, "segment_file", lambda path: None),
        (analyzer, "analyze", fake_analyze),
    ]
    for module, name, value in targets:
        if monkeypatch is not None:
            monkeypatch.setattr(module, name, value)
        else:
            setattr(module, name, value)


def stub_trial(spec):
    """run_trial with the stand-ins installed (top-level, for worker processes); the originals come back after, so a
    sequential run in the test process leaves nothing patched."""
    with pytest.MonkeyPatch.context() as patch:
        install(patch)
        return trial_module.run_trial(spec)
