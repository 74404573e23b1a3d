import pytest

from eval import stubs
from lemmo.errors import LemmoError
from lemmo.eval.trial import TrialSpec, run_trial
from lemmo.tasks.cable.scene import random_cable_scene


def spec(groups=("ours", "A", "C"), index=0):
    return TrialSpec(
        task="cable", index=index, seed=5, groups=groups, scene=random_cable_scene(2, 2).model_dump(mode="json")
    )


def test_groups_share_the_scene_and_each_is_judged_on_its_own(monkeypatch):
    stubs.install(monkeypatch)
    result = run_trial(spec())
    ours, a, c = (result.groups[g] for g in ("ours", "A", "C"))
    assert ours.reasonable and ours.executable and ours.success and ours.done == {"clip1": True, "clip2": True}
    assert ours.plan[:5] == [
        "(move_object cable clip1)",
        "(grasp cable)",
        "(stretch cable)",
        "(insert cable clip1)",
        "(release cable)",
    ]
    # initial conditions (group C): the insert's "force below" holds at once, so nothing is seated
    assert c.reasonable and not c.success and c.done == {"clip1": False, "clip2": False}


def test_a_group_whose_reasoner_fails_is_recorded_not_fatal(monkeypatch):
    stubs.install(monkeypatch)
    a = run_trial(spec()).groups["A"]
    assert (a.reasonable, a.executable, a.success) == (False, False, False)
    assert a.error == "analyze: RuntimeError: the reasoner's endpoint is down"


def test_a_failed_recording_fails_every_group_with_the_reason(monkeypatch):
    stubs.install(monkeypatch)

    def broken(*args):
        raise OSError("disk full")

    monkeypatch.setattr("lemmo.pipeline.record_demonstration", broken)
    result = run_trial(spec(("ours", "C")))
    assert result.error == "record: OSError: disk full"
    assert all(g.error == result.error and not g.success for g in result.groups.values())


def test_an_identical_plan_shares_its_execution(monkeypatch):
    stubs.install(monkeypatch)
    result = run_trial(spec(("ours", "B")))  # the stand-in analyzer gives B the same plan as ours
    assert result.groups["B"].shared_execution_with == "ours"
    assert result.groups["B"].executed == result.groups["ours"].executed


def test_per_trial_seeds_depend_on_the_run_seed_and_index_only():
    a, b = spec(index=0).seeds(), spec(index=1).seeds()
    assert a == spec(index=0).seeds() and a != b and len(set(a.values())) == 3


def test_unknown_groups_are_refused():
    with pytest.raises(LemmoError, match="--groups: E"):
        run_trial(spec(("ours", "E")))
