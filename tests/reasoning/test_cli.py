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
