"""A task's declarations are checked when it loads: here, the word its per-goal output uses."""

from __future__ import annotations

import dataclasses

import pytest

from lemmo.registry import get_task


def test_per_goal_output_says_done_unless_the_task_says_otherwise():
    assert get_task("peg").done_word == "done" and get_task("cap").done_word == "done"
    assert get_task("cable").done_word == "seated"


@pytest.mark.parametrize("word", ["", "in\nplace", "x" * 21])
def test_a_done_word_that_is_not_one_short_printable_word_is_a_problem(word):
    task = dataclasses.replace(get_task("peg"), done_word=word)
    assert task.problem() == f"done_word: {word!r}; expected a word of 1-20 printable characters, e.g. 'done'"
