"""A learned pattern classifier: Hugging Face TimeSformer on short clips of the dense marker field.

Input: for each frame, a clip of `num_frames` frames centred on it (every `frame_stride`-th frame), each frame the
dense (u, v) displacement field and its magnitude as three channels, `image_size` square, scaled by
`DISPLACEMENT_SCALE_PX`. Three channels so that a video checkpoint pretrained on RGB (e.g. a Kinetics TimeSformer)
can be fine-tuned unchanged; the shipped model is a small configuration trained from scratch on synthesised clips.

A dataset (`.npz`) holds the per-frame fields of whole episodes and a true pattern per frame; clips are cut from
it at training time, so every frame of every episode is a training example.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pydantic import BaseModel

from lemmo.tactile.errors import TactileError
from lemmo.tactile.field import MIN_MARKERS_FOR_STATS, dense_field
from lemmo.tactile.markers import MarkerField
from lemmo.tactile.patterns import PATTERNS, Pattern, PatternStream
from lemmo.utils.atomic import atomic_path, write_text_atomic

DISPLACEMENT_SCALE_PX = 5.0
SHIPPED_CHECKPOINT = Path(__file__).parent / "models" / "timesformer-tactile"
LEMMO_SETTINGS = "lemmo_tactile.json"  # clip settings stored beside a checkpoint's config.json


@dataclass(frozen=True)
class ClipSettings:
    """How clips are cut from a field: frames per clip, frame stride, side of the square field image."""

    num_frames: int = 8
    frame_stride: int = 2
    image_size: int = 16


def field_video(field: MarkerField, image_size: int) -> np.ndarray:
    """(N, 3, s, s) float32: dense u, v and magnitude of every frame, scaled; zeros for unusable frames."""
    dense = dense_field(field, (image_size, image_size)) / DISPLACEMENT_SCALE_PX
    magnitude = np.linalg.norm(dense, axis=-1, keepdims=True)
    return np.concatenate([dense, magnitude], -1).transpose(0, 3, 1, 2).astype(np.float32)


def clip_index(n_frames: int, settings: ClipSettings) -> np.ndarray:
    """(n_frames, num_frames) frame indices of the clip centred on each frame, clamped to the recording."""
    offsets = (np.arange(settings.num_frames) - settings.num_frames // 2) * settings.frame_stride
    return np.clip(np.arange(n_frames)[:, None] + offsets[None, :], 0, max(n_frames - 1, 0))


def small_config(settings: ClipSettings = ClipSettings()):
    """The shipped model's configuration: two divided space-time layers, 64 wide (about 0.1 M parameters)."""
    from transformers import TimesformerConfig

    return TimesformerConfig(
        image_size=settings.image_size,
        patch_size=4,
        num_channels=3,
        num_frames=settings.num_frames,
        hidden_size=64,
        num_hidden_layers=2,
        num_attention_heads=4,
        intermediate_size=128,
        attention_type="divided_space_time",
        num_labels=len(PATTERNS),
        id2label={k: p.value for k, p in enumerate(PATTERNS)},
        label2id={p.value: k for k, p in enumerate(PATTERNS)},
    )


# --- data set ------------------------------------------------------------------------------------------------------


def build_dataset(
    episodes: list[tuple[MarkerField, list[str]]],
    path: str | Path,
    settings: ClipSettings = ClipSettings(),
    source: str = "",
) -> Path:
    """Write the per-frame field videos and pattern labels of labelled episodes to an .npz data set.

    `source` says how the episodes were made (e.g. the command line); model cards quote it.
    """
    videos, labels, starts = [], [], [0]
    for k, (field, names) in enumerate(episodes):
        if len(names) != len(field.t_s):
            raise TactileError(
                f"episode {k}", f"{len(names)} labels for {len(field.t_s)} frames, expected one per frame"
            )
        try:
            labels.append(np.array([PATTERNS.index(Pattern(n)) for n in names], np.int8))
        except ValueError as err:
            raise TactileError(f"episode {k} labels", f"{err}; expected one of {[p.value for p in PATTERNS]}") from None
        videos.append(field_video(field, settings.image_size).astype(np.float16))
        starts.append(starts[-1] + len(names))
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            np.savez_compressed(
                fh,
                video=np.concatenate(videos),
                labels=np.concatenate(labels),
                episode_starts=np.array(starts),
                settings=np.array(json.dumps(settings.__dict__)),
                source=np.array(source),
            )
    return Path(path)


@dataclass
class ClipDataset:
    """A loaded data set: field video (F, 3, s, s), labels (F,), episode boundaries, clip settings."""

    video: np.ndarray
    labels: np.ndarray
    episode_starts: np.ndarray
    settings: ClipSettings
    source: str = ""

    @classmethod
    def load(cls, path: str | Path) -> ClipDataset:
        try:
            data = np.load(path)
            source = str(data["source"]) if "source" in data else ""
            return cls(
                data["video"],
                data["labels"].astype(np.int64),
                data["episode_starts"],
                ClipSettings(**json.loads(str(data["settings"]))),
                source,
            )
        except (OSError, KeyError, ValueError) as err:
            raise TactileError(
                str(path), f"not a tactile clip data set ({err}); make one with `lemmo tactile dataset`"
            ) from None

    @property
    def episodes(self) -> int:
        return len(self.episode_starts) - 1

    def clip_frames(self, episodes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(C, num_frames) global frame indices of every clip of the given episodes, and their labels (C,)."""
        index, labels = [], []
        for e in episodes:
            a, b = int(self.episode_starts[e]), int(self.episode_starts[e + 1])
            index.append(a + clip_index(b - a, self.settings))
            labels.append(self.labels[a:b])
        return np.concatenate(index), np.concatenate(labels)


# --- training ------------------------------------------------------------------------------------------------------


class TrainReport(BaseModel):
    """What a training run did and how well the model does on the held-out episodes."""

    epochs: int
    train_clips: int
    validation_clips: int
    seconds: float
    final_loss: float
    validation_accuracy: float
    per_pattern_recall: dict[str, float]
    init: str
    seed: int = 0
    batch_size: int = 64
    steps: int = 0  # optimiser steps taken (fewer than planned where the time limit stopped training)
    by_frame_share: float = 0.5


def event_balanced_weights(labels: np.ndarray, episode: np.ndarray, by_frame_share: float = 0.5) -> np.ndarray:
    """Sampling weights (summing to 1) that balance the patterns by event, not by frame.

    An event is a run of equal labels within an episode (a grasp and its hold, a release, one pull). Every pattern
    gets the same total weight; within a pattern, `1 - by_frame_share` of it is shared equally among its runs (a
    0.3 s release counts as much as a minute-long hold) and `by_frame_share` equally among its frames (so that long
    holds, where false events arise, are still seen in proportion).
    """
    labels, episode = np.asarray(labels), np.asarray(episode)
    if not len(labels):
        return np.zeros(0)
    starts = np.r_[True, (np.diff(labels) != 0) | (np.diff(episode) != 0)]
    run_id = np.cumsum(starts) - 1
    run_len = np.bincount(run_id)[run_id].astype(float)
    run_label = labels[starts]
    weights = np.zeros(len(labels))
    present = np.unique(labels)
    for k in present:
        mine = labels == k
        runs_k = np.count_nonzero(run_label == k)
        weights[mine] = (1.0 - by_frame_share) / (runs_k * run_len[mine]) + by_frame_share / np.count_nonzero(mine)
    return weights / weights.sum()


def train(
    dataset: str | Path,
    out_dir: str | Path,
    init: str | Path | None = None,
    epochs: int = 8,
    batch_size: int = 64,
    learning_rate: float = 2e-3,
    validation_fraction: float = 0.2,
    seed: int = 0,
    threads: int = 2,
    clip: ClipSettings | None = None,
    by_frame_share: float = 0.5,
    max_seconds: float | None = None,
) -> TrainReport:
    """Train (from scratch, or fine-tune the checkpoint at `init`) and save the model with a model card in `out_dir`.

    Each epoch's clips are sampled with `event_balanced_weights`. `clip` (frames per clip and stride; the data
    set's own by default) sets the temporal context of a model trained from scratch. `max_seconds` limits the
    training's wall time: the one-cycle learning-rate schedule then runs its course over whichever of the epochs'
    steps and the time comes first.
    """
    import torch
    from transformers import TimesformerForVideoClassification

    torch.manual_seed(seed)
    torch.set_num_threads(threads)
    data = ClipDataset.load(dataset)
    if data.episodes < 2:
        raise TactileError(str(dataset), f"{data.episodes} episode(s); training needs at least 2 (one held out)")
    rng = np.random.default_rng(seed)
    order = rng.permutation(data.episodes)
    n_val = max(1, int(round(validation_fraction * data.episodes)))

    if clip is not None and init is None:
        data.settings = ClipSettings(clip.num_frames, clip.frame_stride, data.settings.image_size)
    train_idx, train_y = data.clip_frames(order[n_val:])
    val_idx, val_y = data.clip_frames(order[:n_val])
    if init is None:
        model = TimesformerForVideoClassification(small_config(data.settings))
    else:
        model = TimesformerForVideoClassification.from_pretrained(
            str(init),
            num_labels=len(PATTERNS),
            ignore_mismatched_sizes=True,
            id2label={k: p.value for k, p in enumerate(PATTERNS)},
            label2id={p.value: k for k, p in enumerate(PATTERNS)},
        )
    cfg = model.config
    settings = ClipSettings(cfg.num_frames, data.settings.frame_stride, cfg.image_size)
    video = torch.from_numpy(_resize_video(data.video, cfg.image_size).astype(np.float32))

    def batch(index: np.ndarray) -> torch.Tensor:
        return video[torch.from_numpy(index)]  # (B, T, 3, s, s)

    episode_of = np.searchsorted(data.episode_starts, train_idx[:, data.settings.num_frames // 2], side="right")
    weights = event_balanced_weights(train_y, episode_of, by_frame_share)
    optimiser = torch.optim.AdamW(model.parameters(), lr=learning_rate, weight_decay=0.01)
    steps_per_epoch = max(1, len(train_idx) // batch_size)
    total_steps = epochs * steps_per_epoch
    start, loss_value = time.perf_counter(), float("nan")
    model.train()
    done, steps = False, 0
    for _ in range(epochs):
        picks = rng.choice(len(train_idx), size=steps_per_epoch * batch_size, p=weights)
        for step in range(steps_per_epoch):
            progress = steps / total_steps
            if max_seconds is not None:  # the schedule runs its course within the time limit, however fast steps are
                progress = max(progress, (time.perf_counter() - start) / max_seconds)
            if progress >= 1.0:
                done = True
                break
            for group in optimiser.param_groups:
                group["lr"] = learning_rate * _one_cycle(progress)
            chosen = picks[step * batch_size : (step + 1) * batch_size]
            out = model(pixel_values=batch(train_idx[chosen]), labels=torch.from_numpy(train_y[chosen]))
            out.loss.backward()
            optimiser.step()
            optimiser.zero_grad()
            steps += 1
            loss_value = out.loss.item()
        if done:
            break
    seconds = time.perf_counter() - start

    predicted = _predict(model, lambda i: batch(val_idx[i]), len(val_idx), batch_size)
    recall = {p.value: float(np.mean(predicted[val_y == k] == k)) for k, p in enumerate(PATTERNS) if np.any(val_y == k)}
    report = TrainReport(
        epochs=epochs,
        train_clips=len(train_idx),
        validation_clips=len(val_idx),
        seconds=seconds,
        final_loss=loss_value,
        validation_accuracy=float(np.mean(predicted == val_y)),
        per_pattern_recall=recall,
        init=str(init) if init else "scratch",
        seed=seed,
        batch_size=batch_size,
        steps=steps,
        by_frame_share=by_frame_share,
    )
    save_checkpoint(model, settings, report, out_dir, data, Path(dataset).name)
    return report


def _one_cycle(progress: float, warm_up: float = 0.3) -> float:
    """The learning rate's share of its peak at `progress` (0..1) through training: cosine warm-up from 4 % to the
    peak over the first `warm_up`, then cosine annealing to nearly nothing (as torch's OneCycleLR)."""
    if progress < warm_up:
        return 0.04 + 0.96 * (1.0 - np.cos(np.pi * progress / warm_up)) / 2.0
    return 1e-4 + (1.0 - 1e-4) * (1.0 + np.cos(np.pi * (progress - warm_up) / (1.0 - warm_up))) / 2.0


def _resize_video(video: np.ndarray, size: int) -> np.ndarray:
    """Video frames (F, 3, s, s) resized to size x size (a pretrained checkpoint's image size)."""
    if video.shape[-1] == size:
        return video
    import cv2

    frames = video.astype(np.float32).transpose(0, 2, 3, 1)
    resized = np.stack([cv2.resize(f, (size, size), interpolation=cv2.INTER_LINEAR) for f in frames])
    return resized.transpose(0, 3, 1, 2)


def _predict(model, get_batch, n: int, batch_size: int, probabilities: bool = False) -> np.ndarray:
    import torch

    model.eval()
    outputs = []
    with torch.no_grad():
        for a in range(0, n, batch_size):
            logits = model(pixel_values=get_batch(np.arange(a, min(a + batch_size, n)))).logits
            outputs.append(torch.softmax(logits, -1).numpy() if probabilities else logits.argmax(-1).numpy())
    if not outputs:
        return np.zeros((0, len(PATTERNS))) if probabilities else np.zeros(0, np.int64)
    return np.concatenate(outputs)


def save_checkpoint(
    model, settings: ClipSettings, report: TrainReport, out_dir: str | Path, data: ClipDataset, data_name: str
) -> Path:
    """config.json + model.safetensors (Hugging Face layout), the clip settings and a model card README.md."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    model.save_pretrained(out_dir, safe_serialization=True)
    write_text_atomic(
        out_dir / LEMMO_SETTINGS,
        json.dumps(
            {**settings.__dict__, "displacement_scale_px": DISPLACEMENT_SCALE_PX, "train_report": report.model_dump()},
            indent=2,
        ),
    )
    params = sum(p.numel() for p in model.parameters())
    recall = ", ".join(f"{k} {v:.2f}" for k, v in report.per_pattern_recall.items())
    source = data.source or f"lemmo tactile dataset {data_name}"
    write_text_atomic(
        out_dir / "README.md",
        f"""# lemmo tactile TimeSformer

Classifies a short clip of a GelSight-style sensor's marker field into one of {", ".join(p.value for p in PATTERNS)}.

- Architecture: Hugging Face `TimesformerForVideoClassification`, divided space-time attention, {model.config.num_hidden_layers}
  layers, hidden size {model.config.hidden_size}, {params} parameters; initialised from {report.init}.
- Input: `pixel_values` (batch, {settings.num_frames}, 3, {settings.image_size}, {settings.image_size}): clips of frames
  {settings.frame_stride} apart, centred on the frame classified; channels are the dense marker displacement u, v and its
  magnitude, in px / {DISPLACEMENT_SCALE_PX} (`lemmo.tactile.timesformer.field_video`).
- Training data: `{data_name}`, {data.episodes} sensor episodes synthesised by `lemmo.sim` (`{source}`): random grasp / pull / twist / release scripts (`lemmo.sim.tactile.random_episode`) and, with
  `--demos`, the pad loads of the scripted demonstrator's recordings rendered again with randomised physics and
  sensors and augmented images (`lemmo.sim.tactile_episodes`), labelled with the tactile evaluation's truth
  (`lemmo.eval.tactile_truth.event_patterns`).
- Training: {report.train_clips} training clips, sampled balanced by event ({report.by_frame_share:g} of each pattern's
  weight by frame), {report.steps} steps of batch {report.batch_size} ({report.epochs} epochs planned), seed {report.seed}, {report.seconds:.0f}
  s on CPU.
- Held-out episodes of the data set: {report.validation_clips} clips, accuracy {report.validation_accuracy:.3f}; recall per
  pattern: {recall}.
- Reproduce: the data set as above, then `lemmo tactile train {data_name} --out DIR --epochs {report.epochs} --seed
  {report.seed} --num-frames {settings.num_frames} --frame-stride {settings.frame_stride} --by-frame-share
  {report.by_frame_share:g}` (`--init CHECKPOINT` fine-tunes instead).
- Limits: trained only on synthesised images. Use with `lemmo segment FILE --classifier timesformer`.
""",
    )
    return out_dir


# --- inference -----------------------------------------------------------------------------------------------------


class TimesformerClassifier:
    """Pattern stream of a marker field from a trained checkpoint (callable like the analytic classifier)."""

    def __init__(self, checkpoint: str | Path | None = None, batch_size: int = 256, threads: int | None = None):
        import torch
        from transformers import TimesformerForVideoClassification

        path = Path(checkpoint) if checkpoint else SHIPPED_CHECKPOINT
        if not (path / "config.json").is_file() or not (path / LEMMO_SETTINGS).is_file():
            raise TactileError(
                str(path),
                f"no TimeSformer checkpoint here (config.json and {LEMMO_SETTINGS}); "
                "train one with `lemmo tactile train`",
            )
        if threads is not None:  # else torch's own default (all cores, or OMP_NUM_THREADS)
            torch.set_num_threads(threads)
        self.model = TimesformerForVideoClassification.from_pretrained(str(path))
        stored = json.loads((path / LEMMO_SETTINGS).read_text())
        self.settings = ClipSettings(stored["num_frames"], stored["frame_stride"], stored["image_size"])
        labels = [self.model.config.id2label[k] for k in range(self.model.config.num_labels)]
        if labels != [p.value for p in PATTERNS]:
            raise TactileError(str(path / "config.json"), f"labels {labels}, expected {[p.value for p in PATTERNS]}")
        self.batch_size = batch_size

    def __call__(self, field: MarkerField) -> PatternStream:
        import torch

        video = torch.from_numpy(field_video(field, self.settings.image_size))
        index = clip_index(len(field.t_s), self.settings)
        probs = _predict(self.model, lambda i: video[torch.from_numpy(index[i])], len(index), self.batch_size, True)
        probs = probs.astype(np.float64).reshape(len(field.t_s), len(PATTERNS))
        probs[~(field.frame_ok & (field.tracked.sum(1) >= MIN_MARKERS_FOR_STATS))] = (
            np.nan
        )  # no pattern where the field is unusable
        return PatternStream(field.t_s, probs)


def timesformer_classifier(checkpoint: str | Path | None = None) -> TimesformerClassifier:
    """The classifier from `checkpoint`, or the shipped one."""
    return TimesformerClassifier(checkpoint)
