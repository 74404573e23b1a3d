"""Plans and demonstration task plans are data to share: a library they name is looked up by name only, a `.py`
file or module is the command line's choice (`--library PATH`), and a plan never chooses an LLM endpoint."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from lemmo.cli.main import app
from lemmo.planning import SymbolicPlanner, load_plan
from lemmo.scene import save_scene
from lemmo.skills import SkillError
from lemmo.tasks.cable.scene import random_cable_scene
from planning.fixtures import cable_demo_plan

runner = CliRunner()

LIBRARY_WRITING_A_MARKER = """
import pathlib
pathlib.Path({marker!r}).write_text("ran")
from lemmo.tasks.cable.skills import CableSkillLibrary


class Library(CableSkillLibrary):
    pass
"""


@pytest.fixture
def scene(tmp_path):
    return save_scene(random_cable_scene(41, 1), tmp_path / "scene.yaml")


def _libraries(tmp_path, monkeypatch) -> list[str]:
    """A library file and a module in the current folder (on the import path), each writing the marker when run."""
    source = LIBRARY_WRITING_A_MARKER.format(marker=str(tmp_path / "marker"))
    (tmp_path / "skills_file.py").write_text(source)
    (tmp_path / "skills_module.py").write_text(source)
    monkeypatch.chdir(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    return [str(tmp_path / "skills_file.py"), "skills_file.py", "skills_module", "skills_module:Library"]


def _refused(result, file, name) -> None:
    assert result.exit_code != 0
    assert isinstance(result.exception, SkillError), result.output
    message = str(result.exception)
    assert str(file) in message and "library" in message and repr(name) in message
    assert "registered task name" in message and "--library PATH" in message


def test_a_demonstration_task_plan_naming_a_file_or_module_is_refused_without_running_it(tmp_path, scene, monkeypatch):
    for library in _libraries(tmp_path, monkeypatch):
        demo = cable_demo_plan().model_copy(update={"library": library}).save(tmp_path / "demo_plan.json")
        result = runner.invoke(app, ["plan", str(demo), "--scene", str(scene), "--out", str(tmp_path / "p.json")])
        _refused(result, demo, library)
        assert not (tmp_path / "marker").exists(), library


def test_a_plan_naming_a_file_or_module_is_refused_without_running_it(tmp_path, scene, monkeypatch):
    plan = SymbolicPlanner(cable_demo_plan()).plan(random_cable_scene(41, 1))
    for library in _libraries(tmp_path, monkeypatch):
        demonstration = plan.demonstration.model_copy(update={"library": library})
        bad = plan.model_copy(update={"library": library, "demonstration": demonstration})
        file = bad.save(tmp_path / "plan.json")
        result = runner.invoke(app, ["execute", str(file), "--scene", str(scene)])
        _refused(result, file, library)
        assert not (tmp_path / "marker").exists(), library


def test_a_library_file_on_the_command_line_is_the_users_choice(tmp_path, scene, monkeypatch):
    library = _libraries(tmp_path, monkeypatch)[0]
    demo = cable_demo_plan().model_copy(update={"library": library}).save(tmp_path / "demo_plan.json")
    out = tmp_path / "plan.json"
    result = runner.invoke(app, ["plan", str(demo), "--scene", str(scene), "--out", str(out), "--library", library])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "marker").exists() and len(load_plan(out).steps) == 4


def test_a_plan_naming_a_library_file_runs_with_that_file_given_on_the_command_line(tmp_path, scene, monkeypatch):
    library = _libraries(tmp_path, monkeypatch)[0]
    plan = SymbolicPlanner(cable_demo_plan()).plan(random_cable_scene(41, 1))
    demonstration = plan.demonstration.model_copy(update={"library": library})
    file = plan.model_copy(update={"library": library, "demonstration": demonstration}).save(tmp_path / "plan.json")
    result = runner.invoke(app, ["execute", str(file), "--scene", str(scene), "--json", "--library", library])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "marker").exists() and '"status": "completed"' in result.stdout


@pytest.mark.parametrize("given", [[], ["--reasoner", "llm:some-model"]], ids=["the plan's", "no endpoint set"])
def test_a_plan_naming_an_llm_planner_is_monitored_symbolically_and_says_so(tmp_path, scene, monkeypatch, given):
    plan = SymbolicPlanner(cable_demo_plan()).plan(random_cable_scene(41, 1))
    provenance = plan.provenance.model_copy(update={"reasoner": "llm:some-model"})
    file = plan.model_copy(update={"provenance": provenance}).save(tmp_path / "plan.json")
    monkeypatch.delenv("LEMMO_LLM_BASE_URL", raising=False)

    def no_client(*args, **kwargs):
        pytest.fail("a plan file made lemmo build an LLM client")

    monkeypatch.setattr("lemmo.planning.planner.LLMClient", no_client)
    result = runner.invoke(app, ["execute", str(file), "--scene", str(scene), "--json", *given])
    assert result.exit_code == 0, result.output
    assert "monitoring with the symbolic planner, not 'llm:some-model'" in result.stderr
    assert '"planner": "symbolic"' in result.stdout


def test_an_llm_monitor_is_the_command_lines_choice_with_an_endpoint_set(tmp_path, scene, monkeypatch):
    plan = SymbolicPlanner(cable_demo_plan()).plan(random_cable_scene(41, 1))
    file = plan.save(tmp_path / "plan.json")
    monkeypatch.setenv("LEMMO_LLM_BASE_URL", "http://127.0.0.1:9/v1")

    class Built(Exception):
        pass

    def client(config):
        raise Built(config.base_url, config.model)

    monkeypatch.setattr("lemmo.planning.planner.LLMClient", client)
    result = runner.invoke(app, ["execute", str(file), "--scene", str(scene), "--reasoner", "llm:some-model"])
    assert isinstance(result.exception, Built)
    assert result.exception.args == ("http://127.0.0.1:9/v1", "some-model")
