"""TimeSformer path: clips from the marker field, the data set file, training, fine-tuning and the classifier."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("transformers")

from lemmo.sim.tactile import random_episode, status_changes  # noqa: E402
from lemmo.tactile.errors import TactileError  # noqa: E402
from lemmo.tactile.markers import marker_field  # noqa: E402
from lemmo.tactile.patterns import PATTERNS  # noqa: E402
from lemmo.tactile.pipeline import sensor_patterns  # noqa: E402
from lemmo.tactile.segment import score_events, segment  # noqa: E402
from lemmo.tactile.timesformer import (  # noqa: E402
    SHIPPED_CHECKPOINT,
    ClipDataset,
    ClipSettings,
    TimesformerClassifier,
    build_dataset,
    clip_index,
    event_balanced_weights,
    field_video,
    train,
)

TINY = ClipSettings(num_frames=4, frame_stride=2, image_size=8)


@pytest.fixture(scope="module")
def episodes():
    rng = np.random.default_rng(5)
    out = []
    for _ in range(3):
        t_s, frames, reference, labels = random_episode(rng)
        out.append((marker_field(t_s, frames, reference), labels))
    return out


@pytest.fixture(scope="module")
def tiny_dataset(episodes, tmp_path_factory):
    return build_dataset(episodes, tmp_path_factory.mktemp("clips") / "clips.npz", TINY)


def test_clips_are_centred_on_their_frame_and_clamped():
    index = clip_index(10, ClipSettings(num_frames=4, frame_stride=2))
    assert index.shape == (10, 4)
    assert index[5].tolist() == [1, 3, 5, 7]
    assert index[0].tolist() == [0, 0, 0, 2] and index[9].tolist() == [5, 7, 9, 9]


def test_sampling_balances_patterns_and_their_events_not_frames():
    # one episode: a long hold (100 frames of 0), a short event (5 frames of 1), another short one (5 of 1), 20 of 2
    labels = np.array([0] * 100 + [1] * 5 + [0] * 3 + [1] * 5 + [2] * 20)
    episode = np.zeros(len(labels), int)
    w = event_balanced_weights(labels, episode, by_frame_share=0.0)
    assert w.sum() == pytest.approx(1.0)
    for k in range(3):  # every pattern the same total
        assert w[labels == k].sum() == pytest.approx(1 / 3)
    assert w[100:105].sum() == pytest.approx(w[108:113].sum())  # each event of a pattern alike
    assert w[105:108].sum() == pytest.approx(w[:100].sum())  # a 3-frame run of 0 weighs what the 100-frame one does
    by_frame = event_balanced_weights(labels, episode, by_frame_share=1.0)
    assert by_frame[0] == pytest.approx(by_frame[50]) and by_frame[100] == pytest.approx(1 / 3 / 10)
    # the same labels in two episodes are two events
    split = event_balanced_weights(np.array([0, 0, 0, 0]), np.array([0, 0, 0, 1]), by_frame_share=0.0)
    assert split[3] == pytest.approx(0.5)


def test_field_video_holds_u_v_and_magnitude(episodes):
    field, _ = episodes[0]
    video = field_video(field, 8)
    assert video.shape == (len(field.t_s), 3, 8, 8)
    assert np.allclose(video[:, 2], np.hypot(video[:, 0], video[:, 1]), atol=1e-5)


def test_the_data_set_keeps_every_frame_and_its_label(episodes, tiny_dataset):
    data = ClipDataset.load(tiny_dataset)
    assert data.episodes == 3 and data.settings == TINY
    assert len(data.labels) == sum(len(labels) for _, labels in episodes)
    first = [PATTERNS[k].value for k in data.labels[: len(episodes[0][1])]]
    assert first == episodes[0][1]
    index, labels = data.clip_frames(np.array([1]))
    assert index.shape == (len(episodes[1][1]), 4) and index.min() >= data.episode_starts[1]


def test_bad_labels_and_files_are_refused(episodes, tmp_path):
    field, labels = episodes[0]
    with pytest.raises(TactileError, match="expected one per frame"):
        build_dataset([(field, labels[:-1])], tmp_path / "x.npz")
    with pytest.raises(TactileError, match="expected one of"):
        build_dataset([(field, ["wobbling"] * len(labels))], tmp_path / "x.npz")
    (tmp_path / "junk.npz").write_bytes(b"not a data set")
    with pytest.raises(TactileError, match="not a tactile clip data set"):
        ClipDataset.load(tmp_path / "junk.npz")
    with pytest.raises(TactileError, match="no TimeSformer checkpoint"):
        TimesformerClassifier(tmp_path)


def test_training_writes_a_checkpoint_the_classifier_and_a_fine_tuning_run_load(episodes, tiny_dataset, tmp_path):
    report = train(tiny_dataset, tmp_path / "scratch", epochs=1, batch_size=32, threads=1)
    assert report.init == "scratch" and report.train_clips + report.validation_clips == len(
        ClipDataset.load(tiny_dataset).labels
    )
    for name in ("config.json", "model.safetensors", "lemmo_tactile.json", "README.md"):
        assert (tmp_path / "scratch" / name).is_file()
    assert "Held-out episodes" in (tmp_path / "scratch" / "README.md").read_text()

    field, _ = episodes[0]
    field.frame_issue[3] = "blank"
    stream = TimesformerClassifier(tmp_path / "scratch")(field)
    assert stream.probabilities.shape == (len(field.t_s), len(PATTERNS))
    assert np.isnan(stream.probabilities[3]).all()
    valid = stream.valid
    assert valid.sum() == len(field.t_s) - 1 and np.allclose(stream.probabilities[valid].sum(1), 1.0)
    field.frame_issue[3] = ""

    tuned = train(tiny_dataset, tmp_path / "tuned", init=tmp_path / "scratch", epochs=1, batch_size=32, threads=1)
    assert tuned.init == str(tmp_path / "scratch")


@pytest.mark.skipif(not (SHIPPED_CHECKPOINT / "config.json").is_file(), reason="no shipped checkpoint")
def test_the_shipped_model_finds_the_scripted_events(cable_pair, cap_pair):
    classifier = TimesformerClassifier()
    for pair in (cable_pair, cap_pair):
        streams = {name: sensor_patterns(r.t_s, r.frames, r.reference, classifier) for name, r in pair.items()}
        seg = segment(streams, "timesformer")
        truth = status_changes(next(iter(pair.values())).script)
        precision, recall = score_events([(e.t_s, e.status.value) for e in seg.events], truth)
        assert precision >= 0.8 and recall >= 0.8
