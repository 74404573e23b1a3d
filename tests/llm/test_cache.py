"""The answer cache: keys on the canonical request, entries written atomically, a bad entry is a miss."""

from __future__ import annotations

from lemmo.llm import CacheEntry, ResponseCache, request_key


def entry(key: str, content: str = '{"ok": true}') -> CacheEntry:
    return CacheEntry(key=key, stage="skills", model="m", content=content, prompt_tokens=3, completion_tokens=2)


def test_the_key_is_independent_of_dict_order_and_changes_with_any_detail():
    request = {"model": "m", "messages": [{"role": "user", "content": "hi"}], "temperature": 0.0}
    reordered = {"temperature": 0.0, "messages": [{"content": "hi", "role": "user"}], "model": "m"}
    assert request_key(request) == request_key(reordered)
    assert len(request_key(request)) == 64
    assert request_key(request) != request_key({**request, "temperature": 0.5})
    assert request_key(request) != request_key({**request, "messages": [{"role": "user", "content": "hi!"}]})


def test_an_entry_round_trips(tmp_path):
    cache = ResponseCache(tmp_path)
    key = request_key({"q": 1})
    path = cache.put(entry(key))
    assert path == tmp_path / key[:2] / f"{key}.json"
    assert cache.get(key) == entry(key)
    assert cache.get(request_key({"q": 2})) is None


def test_a_corrupt_or_mismatched_entry_is_a_miss(tmp_path):
    cache = ResponseCache(tmp_path)
    key, other = request_key({"q": 1}), request_key({"q": 2})
    cache.put(entry(key))
    cache.path(key).write_text("{ half written")
    assert cache.get(key) is None
    cache.path(other).parent.mkdir(parents=True, exist_ok=True)
    cache.path(other).write_text(entry(key).model_dump_json())  # an entry filed under the wrong key
    assert cache.get(other) is None


def test_an_entry_that_is_not_utf8_is_a_miss(tmp_path):
    cache = ResponseCache(tmp_path)
    key = request_key({"q": 3})
    cache.put(entry(key))
    cache.path(key).write_bytes(b"\xff\xfe{\x00" + bytes(range(128, 256)))
    assert cache.get(key) is None
