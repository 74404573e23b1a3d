"""The guarded YAML reader: hostile text becomes a YamlProblem naming what is wrong, in bounded time and memory."""

from __future__ import annotations

import pytest

from lemmo.utils.yamlio import MAX_DEPTH, MAX_FILE_BYTES, MAX_INT_DIGITS, MAX_NODES, YamlProblem, load_yaml, parse_yaml


def _alias_bomb(levels: int = 9) -> str:
    """Each anchor lists the previous one nine times: 9**levels values once expanded, a few hundred bytes of text."""
    lines = ["l0: &l0 [x, x, x, x, x, x, x, x, x]"]
    for i in range(1, levels):
        lines.append(f"l{i}: &l{i} [" + ", ".join([f"*l{i - 1}"] * 9) + "]")
    return "\n".join(lines) + "\n"


def test_an_ordinary_document_is_read_as_safe_load_reads_it():
    text = "a: [1, 2.5, x]\nb: {c: true, d: null}\nref: &r [1]\nagain: *r\n"
    assert parse_yaml(text) == {"a": [1, 2.5, "x"], "b": {"c": True, "d": None}, "ref": [1], "again": [1]}


def test_an_empty_document_is_none():
    assert parse_yaml("") is None


@pytest.mark.parametrize("text", ["[" * 100_000, "{a: " * 3000 + "1" + "}" * 3000, "- " * 5000 + "x"])
def test_deep_nesting_is_refused_not_a_recursion_error(text):
    with pytest.raises(YamlProblem, match=f"nested deeper than {MAX_DEPTH} levels"):
        parse_yaml(text)


def test_nesting_at_the_limit_is_read():
    depth = MAX_DEPTH - 1
    assert parse_yaml("[" * depth + "]" * depth) is not None


def test_an_alias_bomb_is_refused_before_it_is_expanded():
    with pytest.raises(YamlProblem, match=f"more than {MAX_NODES} values") as err:
        parse_yaml(_alias_bomb())
    assert len(str(err.value)) < 200


def test_a_5000_digit_integer_is_refused_with_its_line():
    with pytest.raises(YamlProblem, match=f"line 2: an integer of 5000 digits; at most {MAX_INT_DIGITS}"):
        parse_yaml("a: 1\nb: 1" + "0" * 4999 + "\n")


def test_a_bad_date_is_a_yaml_problem():
    with pytest.raises(YamlProblem, match="not valid YAML"):
        parse_yaml("when: 2024-13-45\n")


def test_utf16_and_latin1_files_are_refused_as_not_utf8(tmp_path):
    utf16 = tmp_path / "utf16.yaml"
    utf16.write_bytes("a: 1\n".encode("utf-16"))
    with pytest.raises(YamlProblem, match=r"not UTF-8 text \(it looks like UTF-16\)"):
        load_yaml(utf16)
    latin1 = tmp_path / "latin1.yaml"
    latin1.write_bytes("a: caf\xe9\n".encode("latin-1"))
    with pytest.raises(YamlProblem, match="byte 0xe9 at offset 6"):
        load_yaml(latin1)


def test_a_utf8_byte_order_mark_is_accepted(tmp_path):
    path = tmp_path / "bom.yaml"
    path.write_bytes(b"\xef\xbb\xbfa: 1\n")
    assert load_yaml(path) == {"a": 1}


def test_a_file_larger_than_the_limit_is_refused_unread(tmp_path):
    path = tmp_path / "big.yaml"
    with open(path, "wb") as fh:
        fh.truncate(MAX_FILE_BYTES + 1)
    with pytest.raises(YamlProblem, match=f"at most {MAX_FILE_BYTES}"):
        load_yaml(path)


def test_control_characters_are_a_yaml_problem():
    with pytest.raises(YamlProblem, match="not valid YAML"):
        parse_yaml("a: \x00\x01\n")
