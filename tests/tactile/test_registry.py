"""The tactile-classifier registry: `analytic` and `timesformer` are found by name and say what they need (an
unknown name is refused with the registered ones: test_pipeline)."""

from __future__ import annotations

from lemmo.tactile.registry import DEFAULT_CLASSIFIER, classifier_names, get_classifier


def test_the_shipped_classifiers_say_what_they_need():
    assert {"analytic", "timesformer"} <= set(classifier_names()) and DEFAULT_CLASSIFIER == "analytic"
    analytic, timesformer = get_classifier("analytic"), get_classifier("timesformer")
    assert (analytic.needs_weights, analytic.needs_torch, analytic.clip_rules) == (False, False, True)
    assert (timesformer.needs_weights, timesformer.needs_torch, timesformer.clip_rules) == (True, True, False)


def test_a_classifier_without_weights_is_built_without_its_checkpoint():
    assert callable(get_classifier("analytic").build(checkpoint="ignored/by/the/analytic/rules"))
