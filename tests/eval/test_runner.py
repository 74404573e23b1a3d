import importlib.util
import os
import sys
from pathlib import Path
from types import SimpleNamespace

import pytest

from eval import stubs
from lemmo.errors import LemmoError
from lemmo.eval.runner import EvalConfig, Tally, map_tasks, trial_specs
from lemmo.reasoning.registry import ConditionStyle
from lemmo.tasks.cable.scene import random_cable_scene


def config(**kwargs):
    scenes = [random_cable_scene(s, 1 + s % 2).model_dump(mode="json") for s in (1, 2)]
    return EvalConfig(task="cable", trials=2, groups=("ours", "C"), seed=3, scenes=scenes, condition_trials=0, **kwargs)


def _comparable(results):
    """All of each trial's result but wall and CPU times and the demonstration task plan's creation time."""
    out = []
    for r in results:
        d = r.model_dump(exclude={"stage_s", "stage_cpu_s"})
        d["groups"] = {
            g: {k: v for k, v in t.items() if k not in ("stage_s", "stage_cpu_s")} for g, t in d["groups"].items()
        }
        for plan in d["demo_plans"].values():
            plan["provenance"].pop("created_utc")
        out.append(d)
    return out


def test_sequential_and_two_workers_give_identical_results():
    specs = trial_specs(config())
    sequential = map_tasks(stubs.stub_trial, specs)
    seen = []
    parallel = map_tasks(stubs.stub_trial, specs, workers=2, on_result=lambda r: seen.append(r.index), cost=[1, 2])
    assert _comparable(sequential) == _comparable(parallel)  # started costliest first, returned in trial order
    assert sorted(seen) == [0, 1] and [r.index for r in parallel] == [0, 1]


def test_every_trial_analyzes_with_the_runs_kind_of_insert_condition():
    assert all(s.conditions is ConditionStyle.STATEFUL for s in trial_specs(config()))  # the indicator by default
    plain = trial_specs(config(conditions=ConditionStyle.PLAIN))  # --conditions plain: the paper's threshold
    assert all(s.conditions is ConditionStyle.PLAIN for s in plain)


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


@pytest.mark.slow  # a Ray cluster takes tens of seconds to start on the 2-core host (the test: 45-165 s)
@pytest.mark.skipif(importlib.util.find_spec("ray") is None, reason="ray is not installed (the 'scale' extra)")
def test_a_local_ray_cluster_gives_the_same_per_trial_results_as_worker_processes():
    import ray

    tests = str(Path(__file__).resolve().parents[1])  # the stand-ins' package, for Ray's worker processes
    ray.init(
        num_cpus=2,
        include_dashboard=False,
        _node_ip_address="127.0.0.1",
        log_to_driver=False,
        runtime_env={"env_vars": {"PYTHONPATH": os.pathsep.join([tests, os.environ.get("PYTHONPATH", "")])}},
    )
    try:
        specs = trial_specs(config())
        seen = []
        on_ray = map_tasks(stubs.stub_trial, specs, ray_address="local", on_result=lambda r: seen.append(r.index))
        assert ray.is_initialized()  # a cluster the caller started is left running
    finally:
        ray.shutdown()
    assert _comparable(on_ray) == _comparable(map_tasks(stubs.stub_trial, specs, workers=2))
    assert sorted(seen) == [0, 1]


class _Ref:
    """An object reference: hashable by identity, as Ray's are."""

    def __init__(self, value):
        self.value = value


class _InProcessRay:
    """Ray's API as `_ray_map` uses it, run in this process; tasks finish in reverse order of submission."""

    def __init__(self):
        self.started = self.stopped = 0
        self.running = False

    def is_initialized(self):
        return self.running

    def init(self, address=None, **kwargs):
        self.started, self.running = self.started + 1, True

    def shutdown(self):
        self.stopped, self.running = self.stopped + 1, False

    def remote(self, fn):
        return SimpleNamespace(remote=lambda item: _Ref(fn(item)))

    def wait(self, pending, num_returns=1):
        return pending[-num_returns:], pending[:-num_returns]

    def get(self, ref):
        return ref.value


def test_ray_results_come_back_in_trial_order_and_a_cluster_started_here_is_shut_down(monkeypatch):
    fake = _InProcessRay()
    monkeypatch.setitem(sys.modules, "ray", fake)
    seen = []
    assert map_tasks(lambda i: i * 10, [1, 2, 3], ray_address="local", on_result=seen.append) == [10, 20, 30]
    assert seen == [30, 20, 10] and (fake.started, fake.stopped) == (1, 1)
    fake.running = True  # a cluster the caller started is used and left running
    map_tasks(lambda i: i, [1], ray_address="ray://head:10001")
    assert (fake.started, fake.stopped, fake.running) == (1, 1, True)


def test_without_ray_installed_the_error_says_so(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # as if ray were not installed: importing it fails
    with pytest.raises(LemmoError, match="'ray' package is not installed"):
        map_tasks(stubs.stub_trial, [], ray_address="local")


def test_the_results_name_the_commit_the_run_started_from(monkeypatch):
    from lemmo.eval import protocol, runner

    stubs.install(monkeypatch)
    head = {"commit": "started-here"}
    monkeypatch.setattr(protocol, "commit", lambda: head["commit"])
    trial = runner.run_trial

    def trial_then_a_commit(spec):
        out = trial(spec)
        head["commit"] = "changed-since"  # someone commits while the run goes on
        return out

    monkeypatch.setattr(runner, "run_trial", trial_then_a_commit)
    result = runner.evaluate(config())
    assert result.commit == "started-here" and result.fingerprint == protocol.fingerprint("cable")


def test_the_results_name_the_physics_engine_version_they_were_made_with(monkeypatch):
    from importlib import metadata

    from lemmo.eval import runner

    stubs.install(monkeypatch)
    result = runner.evaluate(config())
    assert result.environment["mujoco"] == metadata.version("mujoco")
    assert result.environment["python"].count(".") == 2
