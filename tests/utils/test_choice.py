"""A registered choice: `NAME[:ARGUMENT]` is parsed against its registration, and its factory is a reference that
is imported only when the choice is built."""

from __future__ import annotations

import pytest

from lemmo.errors import LemmoError
from lemmo.utils.choice import ChoiceRegistry, ChoiceSpec


class _Registry(ChoiceRegistry):
    """A registry of two choices, without entry points."""

    specs = {
        "plain": ChoiceSpec(name="plain", description="no argument", factory="builtins:dict"),
        "sized": ChoiceSpec(
            name="sized", description="one", factory="builtins:dict", argument="SIZE", example="sized:3"
        ),
    }

    def __init__(self):
        super().__init__("lemmo.widgets", "widget", ChoiceSpec, LemmoError)

    def get(self, name: str) -> ChoiceSpec:
        if name not in self.specs:
            raise LemmoError(f"widget '{name}' is not registered")
        return self.specs[name]


@pytest.mark.parametrize(
    "text,name,argument",
    [("plain", "plain", ""), ("sized:3", "sized", "3"), (" sized:a:b ", "sized", "a:b"), ("sized: 4 ", "sized", "4")],
)
def test_the_part_before_the_first_colon_is_the_name_the_rest_its_argument(text, name, argument):
    spec, parsed = _Registry().parse(text)
    assert (spec.name, parsed) == (name, argument)


@pytest.mark.parametrize(
    "text,message",
    [
        ("sized", r"bad widget 'sized': expected 'sized:SIZE' \(e.g. sized:3\)"),
        ("sized:", r"bad widget 'sized:': expected 'sized:SIZE'"),
        ("plain:3", "bad widget 'plain:3': 'plain' takes no argument; expected 'plain'"),
        ("other", "widget 'other' is not registered"),
        (None, "widget '' is not registered"),
    ],
)
def test_a_missing_or_unexpected_argument_names_the_form(text, message):
    with pytest.raises(LemmoError, match=message):
        _Registry().parse(text)


def test_the_factory_is_imported_when_loaded_and_a_bad_reference_is_named():
    assert ChoiceSpec(name="d", description="", factory="collections:OrderedDict").load().__name__ == "OrderedDict"
    assert ChoiceSpec(name="d", description="", factory="os.path:join").problem() == ""
    assert "expected 'module:attribute'" in ChoiceSpec(name="d", description="", factory="os.path.join").problem()
    with pytest.raises(ImportError, match="has no 'nothing'"):
        ChoiceSpec(name="d", description="", factory="collections:nothing").load()
