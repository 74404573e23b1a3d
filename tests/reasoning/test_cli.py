"""`lemmo analyze` as a thin layer: it writes the plan, prints each stage, and names bad options."""

from typer.testing import CliRunner

from lemmo.cli.main import app
from lemmo.reasoning.demo_plan import load_demo_plan


def test_analyze_writes_a_plan_with_progress_per_stage(demo_file, tmp_path):
    out = tmp_path / "plan.json"
    result = CliRunner().invoke(app, ["analyze", str(demo_file), "--ablation", "D", "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert "translate:" in result.output and "skills:" in result.output and f"wrote {out}" in result.output
    plan = load_demo_plan(out)
    assert plan.provenance.ablation == "D" and plan.steps[0].skill == "move_object"


def test_an_unknown_ablation_is_named(demo_file, tmp_path):
    result = CliRunner().invoke(app, ["analyze", str(demo_file), "--ablation", "E", "--out", str(tmp_path / "p.json")])
    assert result.exit_code != 0 and "ablation: 'E' is unknown" in str(result.exception)


def test_analyze_takes_the_segmentation_lemmo_segment_wrote(cable_demo, tmp_path):
    from lemmo.demonstration import save
    from lemmo.reasoning.analyzer import analyze
    from lemmo.reasoning.reasoner import make_reasoner

    demo, segmentation = cable_demo
    demo_file = save(demo, tmp_path / "demo.h5")
    (tmp_path / "seg.json").write_text(segmentation.model_dump_json())
    out = tmp_path / "plan.json"
    result = CliRunner().invoke(
        app, ["analyze", str(demo_file), "--segmentation", str(tmp_path / "seg.json"), "--out", str(out)]
    )
    assert result.exit_code == 0, result.output
    expected = analyze(demo_file, "cable", make_reasoner("symbolic"), segmentation=segmentation)
    assert load_demo_plan(out).steps == expected.steps and len(expected.steps) > 4


def test_a_segmentation_of_another_demonstration_is_refused(cable_demo, tmp_path):
    from lemmo.demonstration import save

    demo, segmentation = cable_demo
    demo_file = save(demo, tmp_path / "demo.h5")
    other = segmentation.model_copy(update={"sensors": ["leader/left", "leader/right"]})
    (tmp_path / "seg.json").write_text(other.model_dump_json())
    result = CliRunner().invoke(
        app,
        ["analyze", str(demo_file), "--segmentation", str(tmp_path / "seg.json"), "--out", str(tmp_path / "p.json")],
    )
    assert result.exit_code != 0 and "it is the segmentation of another demonstration" in str(result.exception)
    late = segmentation.model_copy(update={"key_timestamps_s": [*segmentation.key_timestamps_s, 1e4]})
    (tmp_path / "seg.json").write_text(late.model_dump_json())
    result = CliRunner().invoke(
        app,
        ["analyze", str(demo_file), "--segmentation", str(tmp_path / "seg.json"), "--out", str(tmp_path / "p.json")],
    )
    assert "key timestamps [10000.0] s lie outside" in str(result.exception)
    (tmp_path / "seg.json").write_text('{"classifier": 3}')
    result = CliRunner().invoke(
        app,
        ["analyze", str(demo_file), "--segmentation", str(tmp_path / "seg.json"), "--out", str(tmp_path / "p.json")],
    )
    assert "seg.json: not a segmentation (JSON): classifier: Input should be a valid string" in str(result.exception)
    assert not (tmp_path / "p.json").exists()


LIBRARY_WITH_AN_INSERT_THAT_NEVER_FITS = '''
from lemmo.skills.library import skill
from lemmo.tasks.cable.skills import CableSkillLibrary, InsertParams


class NoInsert(CableSkillLibrary):
    NAME = "no_insert"

    @skill(
        target="cable",
        context="clip",
        pre=("(at ?target ?context)", "(grasped ?target)", "(inserted ?target ?context)"),
        effect=("(inserted ?target ?context)",),
        params=InsertParams,
        success=dict(CableSkillLibrary.spec("insert").success),
    )
    def insert(self, target, context, p):
        """An insert that needs the cable inserted already (declarations only)."""
'''


def test_analyze_lists_unexplained_spans_and_strict_refuses_them(cable_demo, tmp_path):
    from lemmo.demonstration import save

    demo, segmentation = cable_demo
    demo_file = save(demo, tmp_path / "demo.h5")
    (tmp_path / "seg.json").write_text(segmentation.model_dump_json())
    (tmp_path / "no_insert.py").write_text(LIBRARY_WITH_AN_INSERT_THAT_NEVER_FITS)
    common = ["analyze", str(demo_file), "--segmentation", str(tmp_path / "seg.json"), "--library"]
    out = tmp_path / "plan.json"
    result = CliRunner().invoke(app, [*common, str(tmp_path / "no_insert.py"), "--out", str(out)])
    assert result.exit_code == 0, result.output
    spans = load_demo_plan(out).unexplained
    pushes = [s for s in spans if s.kind == "force"]
    assert [(s.robot, s.t_start_s, s.t_end_s) for s in pushes] == [("follower", 3.2, 4.1), ("follower", 8.1, 9.0)]
    assert all("(insert cable clip" in s.reason and "(inserted cable clip" in s.reason for s in pushes)
    assert f"{len(spans)} unexplained span(s)" in result.output
    strict = tmp_path / "strict.json"
    result = CliRunner().invoke(app, [*common, str(tmp_path / "no_insert.py"), "--strict", "--out", str(strict)])
    assert result.exit_code == 1 and not strict.exists()
    lines = [line for line in result.output.splitlines() if line.startswith("unexplained: ")]
    assert len(lines) == len(spans)
    shipped = CliRunner().invoke(app, [*common, "cable", "--strict", "--out", str(strict)])
    assert shipped.exit_code == 0, shipped.output  # the shipped library explains every span
    assert load_demo_plan(strict).unexplained == []
