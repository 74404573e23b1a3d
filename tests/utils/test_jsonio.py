"""Reading JSON artifacts: missing file, bad JSON and bad fields each named with the file."""

from __future__ import annotations

import pytest
from pydantic import BaseModel

from lemmo.errors import LemmoError
from lemmo.utils.jsonio import read_json_model


class Thing(BaseModel):
    name: str
    mass_kg: float


def test_a_valid_file_is_read(tmp_path):
    (tmp_path / "t.json").write_text('{"name": "cap", "mass_kg": 0.01}')
    assert read_json_model(tmp_path / "t.json", Thing, LemmoError, "a thing") == Thing(name="cap", mass_kg=0.01)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (None, r"t.json: no such file \(expected a thing\)"),
        ("{", r"t.json: not valid JSON \(a thing\)"),
        ('{"name": "cap", "mass_kg": "heavy"}', r"t.json: not a thing: mass_kg: Input should be a valid number"),
        ("[1]", r"t.json: not a thing: \(top level\): Input should be a valid dictionary"),
    ],
)
def test_bad_files_are_named(tmp_path, text, message):
    if text is not None:
        (tmp_path / "t.json").write_text(text)
    with pytest.raises(LemmoError, match=message):
        read_json_model(tmp_path / "t.json", Thing, LemmoError, "a thing")


@pytest.mark.parametrize(
    ("raw", "message"),
    [
        (b'{"name": "cap", "mass_kg": 1' + b"0" * 5000 + b"}", r"not valid JSON \(a thing\): Exceeds the limit"),
        (b"[" * 100_000 + b"]" * 100_000, r"not valid JSON \(a thing\): nested too deep"),
        ('{"name": "caf\xe9"}'.encode("latin-1"), r"not valid JSON \(a thing\): 'utf-8' codec"),
    ],
)
def test_hostile_json_is_named_not_a_traceback(tmp_path, raw, message):
    (tmp_path / "t.json").write_bytes(raw)
    with pytest.raises(LemmoError, match=message):
        read_json_model(tmp_path / "t.json", Thing, LemmoError, "a thing")
