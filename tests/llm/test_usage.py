"""The usage ledger: per stage, in order of first use, with a total."""

from __future__ import annotations

import json

from lemmo.llm import StageUsage, UsageLedger


def test_stages_add_up_to_the_total_and_serialise():
    ledger = UsageLedger()
    ledger.stage("skills").prompt_tokens += 100
    ledger.stage("skills").images += 4
    ledger.stage("conditions").completion_tokens += 30
    ledger.stage("conditions").latency_s += 0.5
    ledger.stage("skills").cache_hits += 1
    assert list(ledger.stages) == ["skills", "conditions"]
    assert ledger.total() == StageUsage(prompt_tokens=100, completion_tokens=30, images=4, cache_hits=1, latency_s=0.5)
    data = json.loads(json.dumps(ledger.as_dict()))
    assert data["stages"]["skills"]["images"] == 4 and data["total"]["completion_tokens"] == 30


def test_an_empty_ledger_totals_zero():
    assert UsageLedger().total() == StageUsage() and UsageLedger().as_dict()["stages"] == {}
