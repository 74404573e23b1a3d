"""Demonstrations recorded once per seed (`lemmo.eval.cache`): a second trial with the same seed and code takes the
recording and its segmentation from the cache; another seed, or another code, records again."""

from types import SimpleNamespace

from lemmo.eval import cache
from lemmo.tactile.segment import Segmentation


def _stand_ins(monkeypatch):
    calls = []

    def record(task, out, seed=0, camera=True):
        calls.append(seed)
        out.write_bytes(b"h5")
        return SimpleNamespace(duration_s=12.5, seated={"clip1": True})

    segmentation = Segmentation(
        classifier="analytic", sensors=["leader/left"], events=[], timeline=[], key_timestamps_s=[1.0]
    )
    monkeypatch.setattr("lemmo.pipeline.record_demonstration", record)
    monkeypatch.setattr("lemmo.pipeline.segment", lambda path: segmentation)
    return calls, segmentation


def test_a_seed_recorded_once_is_taken_from_the_cache_with_its_segmentation(monkeypatch, tmp_path):
    calls, segmentation = _stand_ins(monkeypatch)
    times = {}
    first = cache.record_and_segment("cable", 7, tmp_path, times)
    assert not first.cached and set(times) == {"record", "segment"}
    again = cache.record_and_segment("cable", 7, tmp_path)
    assert again.cached and again.path == first.path and calls == [7]
    assert again.segmentation == segmentation and again.report == {"simulated_s": 12.5, "seated": {"clip1": True}}
    cache.record_and_segment("cable", 8, tmp_path)
    assert calls == [7, 8]


def test_the_key_is_the_content_scene_seed_camera_and_code(monkeypatch):
    key = cache.demonstration_key("cable", 7)
    assert key == cache.demonstration_key("cable", 7) != cache.demonstration_key("cable", 8)
    assert key != cache.demonstration_key("cap", 7)
    assert key != cache.demonstration_key("cable", 7, camera=False)
    monkeypatch.setattr(cache, "code_digest", lambda: "other code")
    assert cache.demonstration_key("cable", 7) != key


def test_without_keep_a_folder_is_no_cache(monkeypatch, tmp_path):
    calls, _ = _stand_ins(monkeypatch)
    cache.record_and_segment("cable", 7, tmp_path, keep=False)
    cache.record_and_segment("cable", 7, tmp_path, keep=False)
    assert calls == [7, 7] and not list(tmp_path.glob("*.json"))
