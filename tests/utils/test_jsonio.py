"""Reading JSON artifacts: missing file, a file over the size limit, bad JSON and bad fields each named with the file;
thousands of bad fields make a message of a line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from pydantic import BaseModel

from lemmo.errors import MAX_PROBLEMS, LemmoError
from lemmo.utils.jsonio import MAX_FILE_BYTES, read_json_model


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


def test_a_file_over_the_size_limit_is_refused_before_it_is_read(tmp_path, monkeypatch):
    path = tmp_path / "t.json"
    with path.open("wb") as f:  # sparse: no disk is written
        f.truncate(MAX_FILE_BYTES + 1)
    monkeypatch.setattr(Path, "read_text", lambda *a, **k: pytest.fail("a file over the limit was read"))
    with pytest.raises(LemmoError, match=rf"t.json: {MAX_FILE_BYTES + 1} bytes; a thing lemmo reads has at most"):
        read_json_model(path, Thing, LemmoError, "a thing")


def test_a_file_with_thousands_of_bad_fields_names_the_first_and_counts_the_rest(tmp_path):
    class Things(BaseModel):
        things: list[Thing]

    (tmp_path / "t.json").write_text(json.dumps({"things": [{"name": 1, "mass_kg": "x"}] * 20_000}))
    with pytest.raises(LemmoError) as err:
        read_json_model(tmp_path / "t.json", Things, LemmoError, "things")
    message = str(err.value)
    assert message.count("Input should be") == MAX_PROBLEMS and message.endswith(
        f"... and {40_000 - MAX_PROBLEMS} more"
    )
    assert len(message) < 2000 and "\n" not in message
