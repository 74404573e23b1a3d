"""Mutated plan files and the Python scripts plans become.

A plan file whose step parameter is set to any JSON value (a string, a list, NaN, 1e-300, 10**4000, ...) loads and
passes the parameter check, or is refused with a PlanError naming the file; a plan that passes carries only values
of the declared type within the declared range. The script `lemmo plan --format python` writes from a plan with
any strings in it (object names, variants, condition sources, the planner's name, the scene's path) and any number
as a parameter is valid Python whose only statements are the plan's: literals, the skill calls and the call of
`run_script` (a parameter its skill does not allow, NaN among them, is refused before a script is written).
"""

from __future__ import annotations

import ast
import json

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzz.conftest import EXAMPLES
from fuzz.test_scene_fuzz import VALUES
from lemmo.planning import PlanError, SymbolicPlanner, load_plan
from lemmo.planning.script import plan_script
from lemmo.skills.params import param_problem
from lemmo.tasks.cable.scene import random_cable_scene
from lemmo.tasks.cable.skills import CableSkillLibrary
from planning.fixtures import cable_demo_plan

PLAN = SymbolicPlanner(cable_demo_plan()).plan(random_cable_scene(41, 2))
PARAMETERS = sorted(
    {f for step in PLAN.steps for f in CableSkillLibrary.spec(step.skill).params_type.__dataclass_fields__}
)
JSON_VALUES = VALUES  # any YAML value of the scene fuzzing is a JSON value too
NUMBER_TEXTS = st.sampled_from(["1e-300", "1e400", "-1e400", "NaN", "Infinity", "-0", "1" + "0" * 4000, "0.05", "7"])
STRINGS = st.text(max_size=40)


@pytest.mark.parametrize("examples", EXAMPLES)
def test_a_step_parameter_set_to_any_value_is_accepted_in_its_range_or_named(tmp_path_factory, tally, examples):
    @settings(max_examples=examples, deadline=None, suppress_health_check=list(HealthCheck))
    @given(
        st.integers(0, len(PLAN.steps) - 1),
        st.sampled_from(PARAMETERS) | st.text(max_size=8),
        JSON_VALUES.map(json.dumps) | NUMBER_TEXTS | st.floats(0.0, 0.5).map(json.dumps),
    )
    def check(index, name, value_text):
        folder = tmp_path_factory.mktemp("plan")
        data = json.loads(PLAN.model_dump_json())
        data["steps"][index]["params"] = {name: "VALUE"}
        path = folder / "plan.json"
        path.write_text(json.dumps(data).replace('"VALUE"', value_text), encoding="utf-8")

        def load_and_check():
            plan = load_plan(path)
            plan.check_params(CableSkillLibrary, path)
            for step in plan.steps:  # what passed is of its type and in its range
                params_type = CableSkillLibrary.spec(step.skill).params_type
                assert all(param_problem(params_type, k, v) is None for k, v in step.params.items())

        tally.attempt("plan parameter", load_and_check, source=str(path))

    check()


@pytest.mark.parametrize("examples", EXAMPLES)
def test_the_script_of_a_plan_with_any_strings_is_python_whose_only_effect_is_the_plan(tmp_path_factory, examples):
    @settings(max_examples=examples, deadline=None, suppress_health_check=list(HealthCheck))
    @given(st.lists(STRINGS, min_size=7, max_size=7), st.floats(allow_nan=True, allow_infinity=True))
    def check(strings, speed_m_s):
        target, context, variant, source, reasoner, library, folder_name = strings
        data = json.loads(PLAN.model_dump_json())
        data["steps"][0].update(target=target, context=context, variant=variant, params={"speed_m_s": speed_m_s})
        data["steps"][3]["condition"]["source"] = source
        data["provenance"]["reasoner"] = reasoner
        data["library"] = data["demonstration"]["library"] = library
        plan = type(PLAN).model_validate(data)
        folder = tmp_path_factory.mktemp("script")
        scene = folder / (folder_name.replace("/", "_").replace("\0", "_")[:30] or "scene") / "scene.yaml"
        try:
            text = plan_script(plan, scene, CableSkillLibrary)
        except PlanError as err:  # a parameter its skill does not allow: no script is written
            assert "steps.0.params.speed_m_s" in str(err)
            return
        module = ast.parse(text)
        compile(module, "plan.py", "exec")
        _only_the_plan(module, plan, scene)

    check()


def _only_the_plan(module: ast.Module, plan, scene) -> None:
    """The module is the docstring, the import of run_script, literal constants, `def plan(library)` of skill calls
    with literal arguments, and `if __name__ == "__main__": raise SystemExit(run_script(...))`: nothing else runs."""
    docstring, imported, *assignments, function, main = module.body
    assert isinstance(docstring, ast.Expr) and isinstance(docstring.value, ast.Constant)
    assert ast.unparse(imported) == "from lemmo.planning.script import run_script"
    constants = {}
    for statement in assignments:
        assert isinstance(statement, ast.Assign) and len(statement.targets) == 1
        constants[statement.targets[0].id] = ast.literal_eval(statement.value)  # a literal, nothing evaluated
    assert constants["SCENE"] == str(scene.resolve()) and constants["LIBRARY"] == plan.library
    assert constants["PLANNER"] == plan.provenance.reasoner and constants["TASK"] == plan.task
    assert [source for _, _, source in constants["CONDITIONS"]] == list(
        dict.fromkeys(s.condition.source for s in plan.steps if s.condition)
    )
    assert isinstance(function, ast.FunctionDef) and function.name == "plan" and not function.decorator_list
    (library,) = [a.arg for a in function.args.args]
    calls = []
    for statement in function.body:
        call = statement.value
        assert isinstance(statement, ast.Expr) and isinstance(call, ast.Call)
        assert isinstance(call.func, ast.Attribute) and ast.unparse(call.func.value) == library
        args = [ast.literal_eval(a) for a in call.args]
        kwargs = {k.arg: ast.literal_eval(k.value) for k in call.keywords}
        calls.append((call.func.attr, args, kwargs))
    assert calls == [(s.skill, [s.target, *([s.context] if s.context else [])], dict(s.params)) for s in plan.steps]
    assert ast.unparse(main) == (
        "if __name__ == '__main__':\n    raise SystemExit(run_script(plan, SCENE, LIBRARY, CONDITIONS))"
    )
