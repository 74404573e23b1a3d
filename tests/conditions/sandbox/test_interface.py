"""What a condition may use, in words: every perception method, state helper and function of the allow-list."""

from __future__ import annotations

from lemmo.conditions.sandbox.interface import BARE_FUNCTIONS, PERCEPTION_METHODS, STATE_HELPERS, allowed_interface


def test_the_interface_description_names_everything_a_condition_may_use():
    text = allowed_interface()
    for name in [*PERCEPTION_METHODS, *STATE_HELPERS, *BARE_FUNCTIONS]:
        assert name in text
