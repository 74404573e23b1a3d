"""`lemmo view RUN_DIR --save`: the .rrd file holds each executed skill, the F/T samples its condition saw, the
condition at each stop, the learned thresholds, the execution video and the run's demonstration."""

from __future__ import annotations

import json

import numpy as np
import pytest
from rerun.chunk import RrdReader
from typer.testing import CliRunner

from lemmo.cli.main import app
from lemmo.demonstration import save
from lemmo.planning.log import ActionRecord, ExecutionLog, SkillRecord
from lemmo.planning.plan import Plan, PlanProvenance, PlanStep, StepCondition
from lemmo.report import plots
from lemmo.report.run import create_run
from lemmo.tactile.segment import Segmentation, TactileEvent
from lemmo.viz import RunFolderError, view_run
from planning.fixtures import cable_demo_plan

CONDITION = "def condition(s):\n    return s.resistance_force_n > MOUNTED_N\n"


def _push(start_s: float, n: int, held: bool, robots: list[str]) -> ActionRecord:
    t = np.linspace(start_s, start_s + 0.5, n)
    return ActionRecord(
        kind="push_together" if len(robots) > 1 else "push",
        robots=robots,
        start_s=start_s,
        end_s=start_s + 0.5,
        outcome="success" if held else "force_limit",
        condition=CONDITION,
        learned_condition=True,
        condition_at_stop=held,
        samples_t_s=t.tolist(),
        samples_force_n=np.linspace(0.0, 9.0, n).tolist(),
        samples_torque_nm=np.linspace(0.0, 0.01, n).tolist(),
    )


def _skill(
    index: int,
    step: str,
    target: str,
    context: str | None,
    start_s: float,
    actions: list[ActionRecord],
    outcome: str = "success",
    **fields,
) -> SkillRecord:
    skill = step.strip("()").split()[0]
    return SkillRecord(
        index=index,
        step=step,
        skill=skill,
        target=target,
        context=context,
        start_s=start_s,
        end_s=start_s + 1.0,
        outcome=outcome,
        actions=actions,
        **fields,
    )


@pytest.fixture
def run_dir(tmp_path, make_demonstration):
    """A run folder as `lemmo demo` writes it: execution log, plan, video, demonstration and its segmentation."""
    run = create_run(tmp_path / "runs")
    log = ExecutionLog(
        task="cable",
        planner="symbolic",
        status="aborted",
        reason="step 2 failed 3 times",
        skills=[
            _skill(
                0,
                "(grasp leader cable)",
                "leader",
                "cable",
                0.0,
                [ActionRecord(kind="grasp", robots=["leader"], start_s=0.1, end_s=0.4, outcome="success")],
            ),
            _skill(
                1,
                "(insert cable clip1)",
                "cable",
                "clip1",
                1.0,
                [_push(1.2, 40, True, ["leader", "follower"])],
                variant="U",
                condition=CONDITION,
                condition_thresholds={"mounted_n": 8.0, "window_s": 0.05},
                condition_at_stop=True,
                resistance_force_n=9.0,
            ),
            _skill(
                2,
                "(insert cable clip2)",
                "cable",
                "clip2",
                2.0,
                [_push(2.1, 30, False, ["leader"])],
                outcome="force_limit",
                variant="C",
                condition=CONDITION,
                condition_thresholds={"mounted_n": 6.0},
                condition_at_stop=False,
                diagnosis="force limit reached before the condition held",
                decision="abort",
                decision_reason="no plan reaches the goal",
            ),
        ],
        duration_s=3.0,
    )
    run.write_model("execution_log.json", log)
    steps = [
        PlanStep(skill="grasp", target="leader", context="cable"),
        PlanStep(
            skill="insert",
            target="cable",
            context="clip1",
            variant="U",
            condition=StepCondition(
                skill="insert",
                variant="U",
                signal="resistance_force_n",
                source=CONDITION,
                thresholds={"mounted_n": 8.0},
                version="updated",
            ),
        ),
    ]
    run.write_model(
        "plan.json",
        Plan(
            task="cable",
            library="cable",
            goal=["(inserted cable clip1)"],
            domain_pddl="(define (domain cable))",
            steps=steps,
            demonstration=cable_demo_plan(),
            provenance=PlanProvenance(reasoner="symbolic"),
        ),
    )
    frames = [np.full((48, 64, 3), 40 * k, np.uint8) for k in range(6)]
    plots.write_video(frames, 10.0, run.file("execution.mp4"))
    save(make_demonstration(seconds=1.0), run.file("demonstration.h5"))
    run.write_model(
        "segmentation.json",
        Segmentation(
            classifier="analytic",
            sensors=["leader/left"],
            timeline=[],
            key_timestamps_s=[0.5],
            events=[TactileEvent(t_s=0.5, robot="leader", status="grasped", fingers=["left"], confidence=0.9)],
        ),
    )
    return run.path


def _read(path) -> dict[str, dict[str, list]]:
    """Entity path -> component column -> the values logged: scalars and texts, 'time' in seconds; other columns
    (images, video) only by name."""
    out: dict[str, dict[str, list]] = {}
    for chunk in RrdReader(path).stream():
        batch = chunk.to_record_batch()
        columns = out.setdefault(chunk.entity_path.lstrip("/"), {})
        for name in batch.schema.names:
            values = columns.setdefault(name, []) if ":" in name or name == "time" else None
            if name == "time":
                values.extend(ns / 1e9 for ns in batch.column(name).cast("int64").to_pylist())
            elif values is not None and name.split(":")[1] in ("scalars", "text"):
                values.extend(batch.column(name).to_pylist())
    return out


def _flat(values: list) -> list:
    return [x for v in values if v is not None for x in (v if isinstance(v, list) else [v])]


def test_saved_run_holds_skills_samples_conditions_thresholds_video_and_demonstration(tmp_path, run_dir):
    logged = view_run(run_dir, save=tmp_path / "run.rrd", markers=False)  # the test pads have no markers
    rrd = _read(tmp_path / "run.rrd")

    texts = _flat(rrd["execution/skills"]["TextLog:text"])
    assert "#2 (insert cable clip1) attempt 1: started" in texts
    ended = next(t for t in texts if t.startswith("#3 (insert cable clip2): force_limit"))
    assert "diagnosis: force limit reached before the condition held" in ended and "decision: abort" in ended
    documents = _flat(rrd["execution/skill"]["TextDocument:text"])
    assert any("skill `insert` on cable, clip1" in d and "return: **success**" in d for d in documents)
    assert "execution aborted: step 2 failed 3 times" in _flat(rrd["execution/status"]["TextLog:text"])[0]
    assert "`(insert cable clip1)` (variant U)" in _flat(rrd["execution/plan"]["TextDocument:text"])[0]

    # the push_together's samples under both robots, the single push under the leader only
    assert len(_flat(rrd["execution/leader/force"]["Scalars:scalars"])) == 70
    assert len(_flat(rrd["execution/follower/force"]["Scalars:scalars"])) == 40
    assert max(_flat(rrd["execution/follower/torque"]["Scalars:scalars"])) == pytest.approx(0.01)
    stops = rrd["execution/leader/condition"]
    assert sorted(zip(stops["time"], _flat(stops["Scalars:scalars"]))) == [(1.7, 1.0), (2.6, 0.0)]

    threshold = rrd["execution/leader/force/skill_002/mounted_n"]
    assert _flat(threshold["Scalars:scalars"]) == [8.0, 8.0] and threshold["time"] == [1.2, 1.7]
    assert _flat(rrd["execution/leader/force/skill_003/mounted_n"]["Scalars:scalars"]) == [6.0, 6.0]
    assert not any("window_s" in e for e in rrd), "a threshold in seconds has no force or torque axis"

    video = rrd["execution/camera"]
    assert "AssetVideo:blob" in video and logged.rows["execution/camera"] == 6
    assert video["time"] == pytest.approx([0.5 * k for k in range(6)])  # 6 frames over the 3 s execution

    assert "Image:buffer" in rrd["demonstration/camera/top"]
    assert "Scalars:scalars" in rrd["demonstration/wrench/leader/force"]
    assert "grasped" in _flat(rrd["demonstration/events/leader"]["TextLog:text"])[0]
    assert "camera/top" not in rrd and logged.left_out == []


def test_a_run_without_video_or_demonstration_says_what_it_left_out(tmp_path, run_dir):
    (run_dir / "execution.mp4").unlink()
    logged = view_run(run_dir, save=tmp_path / "run.rrd", demonstration=False)
    rrd = _read(tmp_path / "run.rrd")
    assert "execution/camera" not in rrd and not any(e.startswith("demonstration") for e in rrd)
    assert logged.left_out == ["execution.mp4: not in the folder", "demonstration.h5: left out on request"]


def test_a_folder_that_is_not_a_run_names_the_missing_file(tmp_path):
    (tmp_path / "notes").mkdir()
    with pytest.raises(RunFolderError, match="has no execution_log.json"):
        view_run(tmp_path / "notes", save=tmp_path / "x.rrd")
    assert not (tmp_path / "x.rrd").exists()
    result = CliRunner().invoke(app, ["view", str(tmp_path / "notes")])
    assert isinstance(result.exception, RunFolderError) and "execution_log.json" in str(result.exception)


def test_view_command_takes_a_run_folder_or_a_demonstration_file(tmp_path, run_dir):
    result = CliRunner().invoke(app, ["view", str(run_dir), "--no-demonstration", "--save", str(tmp_path / "r.rrd")])
    assert result.exit_code == 0, result.output
    assert "left out: demonstration.h5: left out on request" in result.output
    assert "execution/skills" in _read(tmp_path / "r.rrd")
    result = CliRunner().invoke(
        app, ["view", str(run_dir / "demonstration.h5"), "--no-markers", "--save", str(tmp_path / "d.rrd")]
    )
    assert result.exit_code == 0, result.output
    assert "camera/top" in _read(tmp_path / "d.rrd")
    result = CliRunner().invoke(app, ["view", str(run_dir / "plan.json")])
    assert "expected a demonstration file (.h5) or a run folder" in str(result.exception)


def test_a_log_time_beyond_what_the_viewer_holds_is_named_before_anything_is_written(tmp_path, run_dir):
    log_path = run_dir / "execution_log.json"
    log = json.loads(log_path.read_text())
    log["skills"][1]["end_s"] = 1e300
    log_path.write_text(json.dumps(log))
    with pytest.raises(RunFolderError, match=r"skills\[1\]\.end_s: 1e\+300 s; times lie within"):
        view_run(run_dir, save=tmp_path / "run.rrd")
    assert not (tmp_path / "run.rrd").exists()
