"""The tactile classifiers, found by name through the entry-point group `lemmo.tactile_classifiers`, as tasks and
robots are.

`--classifier NAME` names one: `analytic` (training-free rules) and `timesformer` (a learned video model) ship with
lemmo. Each registration is a `ClassifierSpec` that says what the classifier needs (trained weights, torch) before
anything is built; its factory returns a `Classifier`, a callable from one sensor's marker field to its pattern
stream (`lemmo.tactile.pipeline`): `factory()`, or `factory(checkpoint)` for one that `needs_weights`. Looking a
classifier up imports only this module: the factory's module (torch for the TimeSformer) is imported when the
classifier is built.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

from lemmo.errors import LemmoError
from lemmo.utils.choice import ChoiceRegistry, ChoiceSpec

ENTRY_POINT_GROUP = "lemmo.tactile_classifiers"
DEFAULT_CLASSIFIER = "analytic"


class ClassifierError(LemmoError):
    """A tactile classifier is not registered or its registration is broken."""


@dataclass(frozen=True, kw_only=True)
class ClassifierSpec(ChoiceSpec):
    """One registered tactile classifier and what it needs."""

    kind: ClassVar[str] = "tactile classifier"

    needs_weights: bool = False
    """It loads trained weights: its factory takes the checkpoint folder (None: the shipped one)."""
    needs_torch: bool = False
    """It runs on torch and transformers (the `ml` extra: `pip install lemmo[ml]`)."""
    clip_rules: bool = False
    """On a real clip (`lemmo tactile classify`) the real-clip rules stand in for it: rules of the same kind with
    thresholds at a real GelSight Mini's scale (`lemmo.tactile.realpatterns`), where its own are the simulator's."""

    def build(self, checkpoint: str | Path | None = None) -> Callable[[Any], Any]:
        """The classifier, its factory's module imported now; `checkpoint` is read by one that `needs_weights`."""
        factory = self.load()
        return factory(checkpoint) if self.needs_weights else factory()


_REGISTRY = ChoiceRegistry(
    ENTRY_POINT_GROUP, "tactile classifier", ClassifierSpec, ClassifierError, check=ClassifierSpec.problem
)

ANALYTIC = ClassifierSpec(
    name="analytic",
    description="Training-free: marker-field statistics, then thresholds",
    factory="lemmo.tactile.pipeline:analytic_classifier",
    clip_rules=True,
)
TIMESFORMER = ClassifierSpec(
    name="timesformer",
    description="A TimeSformer video model on the marker-displacement field (the paper's classifier)",
    factory="lemmo.tactile.timesformer:timesformer_classifier",
    needs_weights=True,
    needs_torch=True,
)


refresh = _REGISTRY.refresh
"""Forget what was found, so that tactile classifiers installed since (`pip install -e`) are found."""
classifier_names = _REGISTRY.names
"""Every registered tactile classifier's name, sorted."""
loadable_classifier_names = _REGISTRY.loadable
"""Every registered tactile classifier whose factory imports, sorted; each that does not is skipped with a
`PluginWarning` naming it and why."""
get_classifier = _REGISTRY.get
"""`get_classifier(name)`: the tactile classifier registered as `name`; ClassifierError listing the registered ones
otherwise."""
