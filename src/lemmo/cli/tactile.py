"""`lemmo segment FILE` and `lemmo tactile ...`: tactile events, key timestamps and object-status timelines."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TYPE_CHECKING

import typer
from rich.console import Console
from rich.table import Table

if TYPE_CHECKING:
    from lemmo.eval.tactile import TactileEvalReport
    from lemmo.tactile.segment import Segmentation

# `lemmo.eval.tactile.HELD_OUT_SEEDS` as the `--seeds` default, written out so that the help needs no evaluation import.
HELD_OUT_SEEDS_TEXT = "201,202,203"

_CLASSIFIER_HELP = "A registered tactile classifier: analytic, timesformer, or one a package registers"
console = Console() if sys.stdout.isatty() else Console(width=140)
app = typer.Typer(
    help="Tactile perception: per-sensor patterns; the classifier's data set and training.", no_args_is_help=True
)


def _registered(classifier: str):
    """The registered tactile classifier `--classifier` names; a usage error listing the registered ones otherwise."""
    from lemmo.tactile.registry import ClassifierError, get_classifier

    try:
        return get_classifier(classifier)
    except ClassifierError as err:
        raise typer.BadParameter(str(err), param_hint="--classifier") from None


def _print_segmentation(seg: Segmentation) -> None:
    console.print(f"classifier [cyan]{seg.classifier}[/cyan]; sensors {', '.join(seg.sensors)}")
    events = Table(title="events", pad_edge=False)
    for col in ("t s", "robot", "status", "fingers", "confidence", "note"):
        events.add_column(col, justify="right" if col in ("t s", "confidence") else "left", no_wrap=True)
    for e in seg.events:
        events.add_row(
            f"{e.t_s:.3f}",
            e.robot,
            e.status.value,
            ", ".join(e.fingers) or "-",
            f"{e.confidence:.2f}",
            "after a gap" if e.after_gap else "",
        )
    console.print(events)
    timeline = Table(title="object status", pad_edge=False)
    for col in ("robot", "from s", "to s", "status"):
        timeline.add_column(col, justify="right" if col.endswith(" s") else "left", no_wrap=True)
    for i in seg.timeline:
        timeline.add_row(i.robot, f"{i.start_s:.3f}", f"{i.end_s:.3f}", i.status.value)
    console.print(timeline)


def segment(
    file: Path = typer.Argument(..., help="A demonstration file (.h5) with tactile streams."),
    classifier: str = typer.Option("analytic", help=_CLASSIFIER_HELP),
    checkpoint: Path | None = typer.Option(None, help="TimeSformer checkpoint directory (default: the shipped one)."),
    as_json: bool = typer.Option(False, "--json", help="Print the segmentation as one JSON object."),
    preview: Path | None = typer.Option(None, help="Write timeline.png and the camera key frames into this folder."),
    first_frame_reference: bool = typer.Option(
        False, "--first-frame-reference", help="Use a stream's first frame where it has no reference image."
    ),
    workers: int = typer.Option(1, min=1, max=8, help="Sensors analysed in parallel."),
) -> None:
    """Events (grasped, released, under linear force, under torque, contact ended), key timestamps, timeline."""
    from lemmo.demonstration import load
    from lemmo.tactile.pipeline import segment_demonstration

    _registered(classifier)
    with load(file) as demo:
        seg = segment_demonstration(demo, classifier, checkpoint, first_frame_reference, workers=workers)
        written = []
        if preview is not None:
            from lemmo.tactile.preview import write_preview

            written = write_preview(demo, seg, preview)
    if as_json:
        typer.echo(seg.model_dump_json())
    else:
        _print_segmentation(seg)
        if written:
            console.print(f"preview: {len(written)} files in {preview}")


@app.command("patterns")
def patterns(
    file: Path = typer.Argument(..., help="A demonstration file (.h5) with tactile streams."),
    classifier: str = typer.Option("analytic", help=_CLASSIFIER_HELP),
    checkpoint: Path | None = typer.Option(None, help="TimeSformer checkpoint directory (default: the shipped one)."),
    as_json: bool = typer.Option(False, "--json", help="Print {sensor: [runs]} as one JSON object."),
    first_frame_reference: bool = typer.Option(
        False, "--first-frame-reference", help="Use a stream's first frame where it has no reference image."
    ),
) -> None:
    """Each sensor's own pattern stream, as runs of equal patterns (before merging fingers and debouncing)."""
    import json

    from lemmo.demonstration import load
    from lemmo.tactile.pipeline import demonstration_patterns

    with load(file) as demo:
        streams = demonstration_patterns(demo, classifier, checkpoint, first_frame_reference)
    runs = {name: stream.runs() for name, stream in streams.items()}
    if as_json:
        typer.echo(json.dumps({name: [r.model_dump(mode="json") for r in rs] for name, rs in runs.items()}))
        return
    for name, rs in runs.items():
        table = Table(title=f"tactile/{name}", pad_edge=False)
        for col in ("from s", "to s", "frames", "pattern", "confidence"):
            table.add_column(col, justify="left" if col == "pattern" else "right", no_wrap=True)
        for r in rs:
            table.add_row(
                f"{r.start_s:.3f}",
                f"{r.end_s:.3f}",
                str(r.frames),
                r.pattern.value if r.pattern else "gap",
                "-" if r.mean_confidence is None else f"{r.mean_confidence:.2f}",
            )
        console.print(table)


_CLIP_HELP = "A video (any OpenCV or PyAV reads) or FILE.h5:tactile/<robot>/<finger>."
_NO_REFERENCE_HELP = (
    "The clip starts in contact: estimate the undeformed marker lattice from its first frame instead of taking "
    "that frame (or the recorded no-contact image) as the reference."
)


@app.command("track")
def track(
    clip: str = typer.Argument(..., help=_CLIP_HELP),
    json_out: Path | None = typer.Option(None, "--json", help="Write every frame's markers (JSON) here."),
    no_reference: bool = typer.Option(False, "--no-reference", help=_NO_REFERENCE_HELP),
) -> None:
    """Marker positions in every frame of a real clip: rest and current position of each marker found."""
    from collections import Counter

    from lemmo.tactile.clip import open_clip, track_clip, tracked_clip
    from lemmo.tactile.realclip import Reference
    from lemmo.utils.atomic import write_text_atomic

    with open_clip(clip) as opened:
        result = track_clip(opened, Reference.LATTICE if no_reference else Reference.AT_REST)
        tracked = tracked_clip(opened, result)
    found = result.field.tracked[:, result.seen_first].sum(1)
    why = Counter(marker[-1] for frame in tracked.frames for marker in frame.dropped)
    console.print(
        f"{clip}: {len(tracked.frames)} frames at {tracked.fps:g} fps, {tracked.width_px}x"
        f"{tracked.height_px} px; grid {result.rows} x {result.cols} (rows x columns); markers found per "
        f"frame {found.min()}-{found.max()} of {int(result.seen_first.sum())}"
        + (f"; not found (marker-frames): {', '.join(f'{n} {w}' for w, n in sorted(why.items()))}" if why else "")
    )
    if json_out is not None:
        write_text_atomic(json_out, tracked.model_dump_json())
        console.print(f"wrote {json_out}")


@app.command("classify")
def classify(
    clip: str = typer.Argument(..., help=_CLIP_HELP),
    json_out: Path | None = typer.Option(None, "--json", help="Write the runs and the dominant pattern (JSON) here."),
    no_reference: bool = typer.Option(False, "--no-reference", help=_NO_REFERENCE_HELP),
    window: bool = typer.Option(False, "--window", help="Classify the whole clip as one window (a short clip)."),
    classifier: str = typer.Option("analytic", help=_CLASSIFIER_HELP + " (analytic: the real-clip rules)"),
    checkpoint: Path | None = typer.Option(None, help="TimeSformer checkpoint directory (default: the shipped one)."),
) -> None:
    """Patterns of a real clip (no_contact, sourcing, sinking, uniform_flow, twisted_flow) over time."""
    from lemmo.tactile.clip import classify_track, open_clip, track_clip
    from lemmo.tactile.realclip import Reference
    from lemmo.utils.atomic import write_text_atomic

    spec = _registered(classifier)
    if not spec.clip_rules and window:
        raise typer.BadParameter("--window classifies with the real-clip rules only", param_hint="--window")
    learned = None if spec.clip_rules else spec.build(checkpoint)
    with open_clip(clip) as opened:
        track = track_clip(opened, Reference.LATTICE if no_reference else Reference.AT_REST)
        result = classify_track(track, window, classifier=learned)
    table = Table(title=f"{clip}: dominant pattern {result.pattern.value}", pad_edge=False)
    for col in ("from s", "to s", "pattern"):
        table.add_column(col, justify="left" if col == "pattern" else "right", no_wrap=True)
    for run in result.runs:
        table.add_row(f"{run.start_s:.3f}", f"{run.end_s:.3f}", run.pattern.value)
    console.print(table)
    if json_out is not None:
        write_text_atomic(json_out, result.model_dump_json())
        console.print(f"wrote {json_out}")


@app.command("dataset")
def dataset(
    out: Path = typer.Argument(..., help="Data set file to write (.npz)."),
    episodes: int = typer.Option(80, min=0, help="Randomised synthetic sensor recordings (random load scripts)."),
    seed: int = typer.Option(0, min=0, help="Seed of the randomisation."),
    demos: list[Path] = typer.Option(
        [],
        help="Simulated recordings (.h5, or folders of them) whose pad loads are rendered again with randomised "
        "physics and sensors (the demonstrator's own episodes).",
    ),
    copies: int = typer.Option(1, min=1, help="Randomised copies of each recording's pads."),
    workers: int = typer.Option(1, min=1, max=8, help="Processes rendering the recordings."),
) -> None:
    """Labelled clips for the TimeSformer: synthesised recordings (random loads and imaging, and the demonstrator's
    own loads with randomised physics) through the marker field."""
    import numpy as np

    from lemmo.sim.tactile import random_episode
    from lemmo.sim.tactile_episodes import demonstration_fields
    from lemmo.tactile.markers import marker_field
    from lemmo.tactile.timesformer import build_dataset

    paths = sorted(p for d in demos for p in (sorted(d.glob("*.h5")) if d.is_dir() else [d]))
    if demos and not paths:
        raise typer.BadParameter(f"no .h5 recording in {', '.join(map(str, demos))}", param_hint="--demos")
    if episodes + len(paths) < 2:
        raise typer.BadParameter(
            "expected at least 2 episodes in all (training holds one out)", param_hint="--episodes"
        )
    rng = np.random.default_rng(seed)
    labelled = []
    for k in range(episodes):
        t_s, frames, reference, labels = random_episode(rng)
        labelled.append((marker_field(t_s, frames, reference, where=f"episode {k}"), labels))
    labelled += demonstration_fields(paths, seed, copies, workers)
    source = f"lemmo tactile dataset {out.name} --episodes {episodes} --seed {seed}"
    if paths:
        source += f" --demos {' --demos '.join(sorted({str(p.parent) for p in paths}))} --copies {copies}"
    build_dataset(labelled, out, source=source)
    typer.echo(f"wrote {out}: {len(labelled)} episodes, {sum(len(lab) for _, lab in labelled)} frames")


@app.command("train")
def train(
    data: Path = typer.Argument(..., help="Data set from `lemmo tactile dataset`."),
    out: Path = typer.Option(..., help="Checkpoint directory to write."),
    init: Path | None = typer.Option(
        None, help="Fine-tune this TimeSformer checkpoint instead of training from scratch."
    ),
    epochs: int = typer.Option(8, min=1),
    batch_size: int = typer.Option(64, min=1),
    learning_rate: float = typer.Option(2e-3),
    threads: int = typer.Option(2, min=1, help="CPU threads for torch."),
    seed: int = typer.Option(0, min=0),
    num_frames: int | None = typer.Option(None, min=2, help="Frames per clip (default: the data set's)."),
    frame_stride: int | None = typer.Option(None, min=1, help="Frames between clip frames (default: the data set's)."),
    by_frame_share: float = typer.Option(
        0.5, min=0.0, max=1.0, help="Share of each pattern's sampling weight spread by frame (the rest by event)."
    ),
    max_minutes: float | None = typer.Option(None, min=0.1, help="Stop training after this long."),
) -> None:
    """Train the TimeSformer pattern classifier (or fine-tune a checkpoint); writes the model and its model card."""
    from lemmo.tactile.timesformer import ClipDataset, ClipSettings
    from lemmo.tactile.timesformer import train as train_model

    clip = None
    if num_frames is not None or frame_stride is not None:
        own = ClipDataset.load(data).settings
        clip = ClipSettings(num_frames or own.num_frames, frame_stride or own.frame_stride, own.image_size)
    report = train_model(
        data,
        out,
        init,
        epochs,
        batch_size,
        learning_rate,
        seed=seed,
        threads=threads,
        clip=clip,
        by_frame_share=by_frame_share,
        max_seconds=max_minutes * 60 if max_minutes else None,
    )
    typer.echo(report.model_dump_json(indent=2))


def _choice(value: str, options: tuple[str, ...], flag: str) -> list[str]:
    """'both' (every one) or one of `options`, as a list."""
    if value == "both":
        return list(options)
    if value not in options:
        raise typer.BadParameter(f"expected {', '.join(options)} or both, got '{value}'", param_hint=flag)
    return [value]


def _seeds(text: str) -> list[int]:
    try:
        seeds = [int(part) for part in text.split(",") if part.strip()]
    except ValueError:
        raise typer.BadParameter(
            f"expected comma-separated integers, e.g. 101,102,103, got '{text}'", param_hint="--seeds"
        ) from None
    if not seeds:
        raise typer.BadParameter("expected at least one seed", param_hint="--seeds")
    negative = [seed for seed in seeds if seed < 0]
    if negative:
        raise typer.BadParameter(f"seeds are >= 0, got {negative[0]}", param_hint="--seeds")
    return seeds


@app.command("eval")
def eval_(
    classifier: str = typer.Option("both", help=_CLASSIFIER_HELP + ", or both: every registered one"),
    task: str = typer.Option("both", help="a task with a simulator (lemmo task list), or both: every one"),
    seeds: str = typer.Option(
        HELD_OUT_SEEDS_TEXT,
        help="Held-out demonstration seeds, comma-separated (never used for "
        "training the shipped TimeSformer or setting the analytic thresholds).",
    ),
    demos: Path | None = typer.Option(
        None, help="Folder caching the recordings by task and seed (default: a temporary folder, removed afterwards)."
    ),
    json_out: Path | None = typer.Option(None, "--json", help="Write the report (JSON) here."),
    tolerance_s: float = typer.Option(0.3, min=0.0, help="Event match window, +- seconds."),
    checkpoint: Path | None = typer.Option(None, help="TimeSformer checkpoint directory (default: the shipped one)."),
) -> None:
    """Measured quality on held-out simulated demonstrations: clip-level confusion and event precision/recall/F1."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from lemmo.eval.tactile import evaluate_tactile
    from lemmo.registry import simulated_task_names
    from lemmo.tactile.registry import loadable_classifier_names
    from lemmo.utils.atomic import write_text_atomic

    classifiers, tasks, seed_list = (  # a plugin that does not load is skipped, with a warning naming it
        _choice(classifier, tuple(loadable_classifier_names()), "--classifier"),
        _choice(task, tuple(simulated_task_names()), "--task"),
        _seeds(seeds),
    )
    steps = len(tasks) * len(seed_list) * (1 + len(classifiers))
    with Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=Console(stderr=True),
    ) as bar:
        job = bar.add_task("tactile eval", total=steps)
        started = []

        def progress(description: str) -> None:
            if started:
                bar.advance(job)
            started.append(description)
            bar.update(job, description=description)

        report = evaluate_tactile(
            tasks, classifiers, seed_list, demos, tolerance_s, progress=progress, checkpoint=checkpoint
        )
        bar.advance(job)
    _print_report(report)
    if json_out is not None:
        write_text_atomic(json_out, report.model_dump_json(indent=2))
        console.print(f"wrote {json_out}")


def _print_report(report: TactileEvalReport) -> None:
    from lemmo.tactile.segment import EventStatus

    table = Table(
        title=f"tactile events (match +-{report.tolerance_s:g} s) and clips, held-out simulated demonstrations",
        pad_edge=False,
    )
    for col in ("task", "classifier", "seeds", "true", "detected", "precision", "recall", "F1", "clip accuracy"):
        table.add_column(col, justify="left" if col in ("task", "classifier", "seeds") else "right", no_wrap=True)
    for r in report.results:
        best = report.best_classifier.get(r.task) == r.classifier
        table.add_row(
            r.task,
            r.classifier + (" *" if best else ""),
            ",".join(map(str, r.seeds)),
            str(r.events.true_events),
            str(r.events.detected),
            f"{r.events.precision:.3f}",
            f"{r.events.recall:.3f}",
            f"{r.events.f1:.3f}",
            f"{r.clip_accuracy:.3f}",
        )
    console.print(table)
    kinds = Table(title="events by kind: true / detected / F1", pad_edge=False)
    for col in ("task", "classifier", *(s.value for s in EventStatus)):
        kinds.add_column(col, justify="left" if col in ("task", "classifier") else "right", no_wrap=True)
    for r in report.results:
        kinds.add_row(
            r.task,
            r.classifier,
            *(f"{e.true_events} / {e.detected} / {e.f1:.2f}" for e in (r.by_status[s.value] for s in EventStatus)),
        )
    console.print(kinds)
    for r in report.results:
        confusion = Table(title=f"{r.task} / {r.classifier}: clips, true (rows) x predicted", pad_edge=False)
        confusion.add_column("true", no_wrap=True)
        for label in r.confusion.labels:
            confusion.add_column(label, justify="right", no_wrap=True)
        for label, row in zip(r.confusion.labels, r.confusion.counts):
            confusion.add_row(label, *map(str, row))
        console.print(confusion)
    console.print("* the better classifier of the task (higher event F1)")


def register(main: typer.Typer) -> None:
    """Add `segment` and the `tactile` group to the main app."""
    main.command("segment")(segment)
    main.add_typer(app, name="tactile")
