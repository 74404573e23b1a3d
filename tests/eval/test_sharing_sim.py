"""On the simulator: an execution shared with an earlier group, or the skills recalled from one, give what the group
gets executing on its own."""

from __future__ import annotations

import pytest

from lemmo.eval import trial as trial_module
from lemmo.eval.trial import TrialSpec, run_trial
from lemmo.planning import run_step

pytestmark = pytest.mark.slow


def test_groups_sharing_an_execution_get_what_executing_on_their_own_gives(monkeypatch, tmp_path):
    # The cap: ours, ours_plain, A and B plan alike there (in the cable no two groups' plans are alike any more).
    spec = TrialSpec(task="cap", index=0, seed=0, groups=("ours", "ours_plain", "A", "B"), cache_dir=str(tmp_path))
    shared = run_trial(spec)
    assert {g.shared_execution_with for g in shared.groups.values()} - {None}, "no group shared: nothing compared"
    monkeypatch.setattr(trial_module, "decides_alike", lambda *args: False)
    monkeypatch.setattr(trial_module.TrialSkills, "runner_for", lambda self, robot: run_step)  # nor recalls a skill
    alone = run_trial(spec)
    assert all(g.shared_execution_with is None for g in alone.groups.values())
    for group in spec.groups:
        a, b = shared.groups[group], alone.groups[group]
        assert (a.plan, a.executed, a.done, a.execution_status, a.skill_errors) == (
            b.plan,
            b.executed,
            b.done,
            b.execution_status,
            b.skill_errors,
        ), group


def _result(g):
    return g.plan, g.executed, g.done, g.execution_status, g.skill_errors, g.success


def test_a_group_recalling_the_skills_an_earlier_group_ran_gets_what_it_gets_alone(tmp_path):
    together = run_trial(
        TrialSpec(task="cable", index=0, seed=0, groups=("ours", "C"), goals=(2, 2), cache_dir=str(tmp_path))
    )
    alone = run_trial(TrialSpec(task="cable", index=0, seed=0, groups=("C",), goals=(2, 2), cache_dir=str(tmp_path)))
    c = together.groups["C"]
    assert c.shared_execution_with is None and c.recalled_skills >= 2 and c.recalled_s > 1.0
    assert alone.groups["C"].recalled_skills == 0
    assert _result(c) == _result(alone.groups["C"])
