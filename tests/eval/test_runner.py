import importlib.util

import pytest

from eval import stubs
from lemmo.errors import LemmoError
from lemmo.eval.runner import EvalConfig, Tally, map_tasks, trial_specs
from lemmo.tasks.cable.scene import random_cable_scene


def config(**kwargs):
    scenes = [random_cable_scene(s, 1 + s % 2).model_dump(mode="json") for s in (1, 2)]
    return EvalConfig(task="cable", trials=2, groups=("ours", "C"), seed=3, scenes=scenes, condition_trials=0, **kwargs)


def test_sequential_and_two_workers_give_identical_results():
    specs = trial_specs(config())
    sequential = map_tasks(stubs.stub_trial, specs)
    seen = []
    parallel = map_tasks(stubs.stub_trial, specs, workers=2, on_result=lambda r: seen.append(r.index))

    def comparable(results):  # all but wall times and the demonstration task plan's creation time
        out = []
        for r in results:
            d = r.model_dump(exclude={"stage_s"})
            d["groups"] = {g: {k: v for k, v in t.items() if k != "stage_s"} for g, t in d["groups"].items()}
            for plan in d["demo_plans"].values():
                plan["provenance"].pop("created_utc")
            out.append(d)
        return out

    assert comparable(sequential) == comparable(parallel)
    assert sorted(seen) == [0, 1] and [r.index for r in parallel] == [0, 1]


def test_every_trial_analyzes_with_the_runs_kind_of_insert_condition():
    assert all(s.stateful for s in trial_specs(config()))  # the stateful indicator by default
    assert not any(s.stateful for s in trial_specs(config(stateful=False)))  # --plain: the paper's threshold


def test_tallies_count_successes_per_group():
    specs = trial_specs(config())
    tally = Tally(("ours", "C"))
    map_tasks(stubs.stub_trial, specs, on_result=tally.add)
    assert tally.line() == "success: ours 2/2, C 0/2"


def test_bad_configurations_name_the_option(monkeypatch):
    with pytest.raises(LemmoError, match="--task"):
        EvalConfig(task="sock").check()
    with pytest.raises(LemmoError, match="--goals 3-2: expected 1 <= min <= max <= 6"):
        EvalConfig(task="cable", goals=(3, 2)).check()
    with pytest.raises(LemmoError, match="--goals 1-3: expected 1 <= min <= max <= 2"):
        EvalConfig(task="cap", goals=(1, 3)).check()
    with pytest.raises(LemmoError, match="--workers and --ray"):
        EvalConfig(task="cable", workers=2, ray_address="local").check()


@pytest.mark.slow
@pytest.mark.skipif(importlib.util.find_spec("ray") is None, reason="ray is not installed")
def test_ray_tasks_give_the_same_results_as_the_sequential_run():
    import ray

    ray.init(num_cpus=1, include_dashboard=False)
    try:
        specs = trial_specs(config())
        assert [r.groups["ours"].executed for r in map_tasks(stubs.stub_trial, specs, ray_address="local")] == [
            r.groups["ours"].executed for r in map_tasks(stubs.stub_trial, specs)
        ]
    finally:
        ray.shutdown()


def test_without_ray_installed_the_error_says_so():
    if importlib.util.find_spec("ray") is not None:
        pytest.skip("ray is installed")
    with pytest.raises(LemmoError, match="'ray' package is not installed"):
        map_tasks(stubs.stub_trial, [], ray_address="local")
