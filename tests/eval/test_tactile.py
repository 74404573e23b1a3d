"""The tactile evaluation run: the ground-truth record of pad loads, `lemmo tactile eval` on cached recordings, a
recorded demonstration scored against its pad loads."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from lemmo.demonstration import DemonstrationMeta, DemonstrationWriter, load
from lemmo.demonstration.ground_truth import GroundTruth, PadLoadTrack, read_ground_truth
from lemmo.eval.tactile_truth import demonstration_truth
from lemmo.sim.tactile import TactileImageSynth, status_changes, task_script
from support.pad_loads import FPS, track


def _write_demo(path, task: str = "cap") -> None:
    """A short two-finger recording of a cap-like script with its pad loads as ground truth."""
    robot = "robot"
    loads = {}
    with DemonstrationWriter(path, DemonstrationMeta(task=task, robots=[robot], source="test")) as writer:
        for k, (finger, mirror) in enumerate((("left", False), ("right", True))):
            script = task_script("twist", mirror=mirror)
            synth = TactileImageSynth(seed=40 + k)
            name = f"tactile/{robot}/{finger}"
            writer.set_reference(name, synth.reference_image())
            t_s = np.arange(0.0, script.duration_s, 1.0 / FPS)
            writer.extend(name, t_s, frames=np.stack([synth.render(script.load_at(float(t)), float(t)) for t in t_s]))
            loads[f"{robot}/{finger}"] = track(script)
        writer.set_ground_truth(GroundTruth(tactile_loads=loads))


def test_pad_loads_round_trip_through_the_ground_truth_and_stay_out_of_the_demonstration(tmp_path):
    path = tmp_path / "cap_seed7.h5"
    _write_demo(path)
    truth = read_ground_truth(path)
    assert sorted(truth.tactile_loads) == ["robot/left", "robot/right"]
    expected = track(task_script("twist"))
    np.testing.assert_allclose(truth.tactile_loads["robot/left"].array(), expected.array())
    with load(path) as demo:
        assert sorted(demo.tactile) == ["robot/left", "robot/right"]
    events, patterns = demonstration_truth(truth.tactile_loads)
    assert [e.status.value for e in events] == [s for _, s in status_changes(task_script("twist"))]
    assert len(patterns["robot/left"]) == len(expected.t_s)


def test_unequal_load_columns_are_refused():
    with pytest.raises(ValueError, match="unequal lengths"):
        PadLoadTrack(
            t_s=[0.0, 0.1],
            normal_force_n=[1.0],
            shear_u_n=[0, 0],
            shear_v_n=[0, 0],
            torsion_nm=[0, 0],
            center_u_m=[0, 0],
            center_v_m=[0, 0],
        )


def test_cli_scores_a_cached_recording_and_writes_the_report(tmp_path):
    from lemmo.cli.main import app

    _write_demo(tmp_path / "cap_seed7.h5")
    out = tmp_path / "report.json"
    scored = ["tactile", "eval", "--task", "cap", "--classifier", "analytic", "--seeds", "7"]
    result = CliRunner().invoke(app, [*scored, "--demos", str(tmp_path), "--json", str(out)])
    assert result.exit_code == 0, result.output
    report = json.loads(out.read_text())
    (cap,) = report["results"]
    assert cap["task"] == "cap" and cap["classifier"] == "analytic" and cap["seeds"] == [7]
    assert cap["events"]["true_events"] == len(status_changes(task_script("twist")))
    assert cap["events"]["f1"] == 1.0  # a clean scripted grasp-twist-untwist-release
    assert sum(map(sum, cap["confusion"]["counts"])) == 2 * len(
        np.arange(0.0, task_script("twist").duration_s, 1 / FPS)
    )
    assert report["best_classifier"] == {"cap": "analytic"}
    assert "under_torque" in json.dumps(report["demos"][0]["by_status"])


def test_cli_refuses_an_unknown_classifier_and_bad_seeds(tmp_path):
    from lemmo.cli.main import app

    result = CliRunner().invoke(app, ["tactile", "eval", "--classifier", "svm", "--demos", str(tmp_path)])
    assert result.exit_code != 0 and "svm" in result.output
    result = CliRunner().invoke(app, ["tactile", "eval", "--seeds", "a,b", "--demos", str(tmp_path)])
    assert result.exit_code != 0 and "comma-separated integers" in result.output


@pytest.mark.slow
def test_a_recorded_cap_demonstration_is_scored_against_its_pad_loads(tmp_path):
    """Records a simulated cap demonstration (about 1 min) and scores the analytic classifier on it."""
    from lemmo.eval.tactile import evaluate_tactile

    report = evaluate_tactile(["cap"], ["analytic"], [104], tmp_path)
    (cap,) = report.results
    assert read_ground_truth(tmp_path / "cap_seed104.h5").tactile_loads
    assert cap.events.true_events >= 12  # grasp, torque, release and contact end for each of several strokes
    assert cap.events.f1 >= 0.9
