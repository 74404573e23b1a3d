"""The demonstrator's own episodes for the learned classifier: recorded pad loads rendered again, perturbed and
augmented, labelled with the evaluation's truth."""

from __future__ import annotations

import numpy as np
import pytest

from lemmo.demonstration import DemonstrationMeta, DemonstrationWriter
from lemmo.demonstration.ground_truth import GroundTruth, PadLoadTrack
from lemmo.errors import LemmoError
from lemmo.eval.tactile_truth import event_patterns
from lemmo.sim.tactile import task_script
from lemmo.sim.tactile_episodes import PhysicsRanges, demonstration_episodes, demonstration_fields, perturbed_loads
from lemmo.tactile.patterns import Pattern

FPS = 25.0


def _track(kind: str, mirror: bool = False) -> PadLoadTrack:
    script = task_script(kind, mirror=mirror)
    t_s = np.arange(0.0, script.duration_s, 1.0 / FPS)
    rows = []
    for t in t_s:
        p = script.load_at(float(t))
        rows.append([t, p.normal_force_n, *p.shear_force_n, p.torsion_nm, *p.center_m])
    return PadLoadTrack.from_array(np.array(rows))


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    """A recording that holds only pad loads as its ground truth (all the episodes need)."""
    path = tmp_path_factory.mktemp("demo") / "cap_seed1.h5"
    with DemonstrationWriter(path, DemonstrationMeta(task="cap", robots=["robot"], source="test")) as writer:
        writer.set_ground_truth(
            GroundTruth(tactile_loads={"robot/left": _track("twist"), "robot/right": _track("twist", True)})
        )
    return path


def test_physics_is_perturbed_alike_for_every_pad_and_the_centres_apart():
    loads = {"r/left": _track("pull"), "r/right": _track("pull", True)}
    out = perturbed_loads(loads, np.random.default_rng(0), PhysicsRanges())
    ratio = [out[n].array()[:, 1].max() / loads[n].array()[:, 1].max() for n in loads]
    assert ratio[0] == pytest.approx(ratio[1]) and 0.8 <= ratio[0] <= 1.25
    shift = {n: out[n].array()[:, 5:7] - loads[n].array()[:, 5:7] for n in loads}
    assert np.ptp(shift["r/left"], axis=0).max() < 1e-12  # one shift per pad, held over the recording
    assert not np.allclose(shift["r/left"], shift["r/right"])
    np.testing.assert_array_equal(out["r/left"].array()[:, 0], loads["r/left"].array()[:, 0])


def test_episodes_render_every_pad_with_the_truths_labels(recording):
    episodes = list(demonstration_episodes(recording, np.random.default_rng(1), copies=1))
    assert [name for name, _ in episodes] == ["robot/left", "robot/right"]
    t_s, frames, reference, labels = episodes[0][1]
    assert frames.shape == (len(t_s), *reference.shape) and frames.dtype == np.uint8
    assert len(labels) == len(t_s) and {"sourcing", "twisted_flow", "sinking", "no_contact"} <= set(labels)
    assert not np.array_equal(frames[0], reference)  # noise and compression differ from frame to frame


def test_fields_of_the_episodes_follow_their_markers(recording):
    ((field, labels),) = demonstration_fields([recording], seed=2)[:1]
    assert len(labels) == len(field.t_s) and field.frame_ok.mean() > 0.95
    grip = labels.index(Pattern.TWISTED_FLOW.value)
    assert np.nanmax(np.abs(field.displacement_px[grip])) > 0.5


def test_a_recording_without_pad_loads_is_refused(tmp_path):
    path = tmp_path / "real.h5"
    with DemonstrationWriter(path, DemonstrationMeta(task="cap", robots=["robot"], source="test")):
        pass
    with pytest.raises(LemmoError, match="tactile_loads: missing"):
        next(demonstration_episodes(path, np.random.default_rng(0)))


def test_labels_are_the_evaluations_event_patterns_of_the_perturbed_loads(recording):
    from lemmo.demonstration.ground_truth import read_ground_truth

    rng = np.random.default_rng(3)
    episodes = dict(demonstration_episodes(recording, rng))
    again = perturbed_loads(read_ground_truth(recording).tactile_loads, np.random.default_rng(3), PhysicsRanges())
    assert episodes["robot/left"][3] == [p.value for p in event_patterns(again)["robot/left"]]
