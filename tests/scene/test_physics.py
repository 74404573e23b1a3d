"""Per-scene physics: drawn from the documented ranges, fixed by the seed, overridable by name."""

from __future__ import annotations

import pytest

from lemmo.registry import get_task
from lemmo.scene.physics import WRENCH_RANGES, Range, draw_physics

RANGES = {"spring_n_per_m": Range(10.0, 20.0, "N/m", "a spring"), **WRENCH_RANGES}


def test_draws_fall_in_their_ranges_and_vary_with_the_seed():
    draws = [draw_physics(seed, None, RANGES) for seed in range(50)]
    for name, rng in RANGES.items():
        values = [d[name] for d in draws]
        assert all(rng.low <= v <= rng.high for v in values), name
        assert max(values) - min(values) > 0.5 * (rng.high - rng.low), name


def test_same_seed_same_world_and_overrides_win():
    assert draw_physics(3, None, RANGES) == draw_physics(3, None, RANGES)
    name = next(iter(RANGES))
    assert draw_physics(3, {name: 0.123}, RANGES)[name] == 0.123
    others = {k: v for k, v in draw_physics(3, {name: 0.123}, RANGES).items() if k != name}
    assert others == {k: v for k, v in draw_physics(3, None, RANGES).items() if k != name}


def test_unknown_override_is_named():
    with pytest.raises(KeyError, match="unknown physics parameter"):
        draw_physics(0, {"gravity": 1.0}, RANGES)


def test_a_parameters_draw_depends_on_its_name_and_the_seed_only():
    """Adding, removing or moving a parameter between tables never shifts the draws of the others."""
    alone = draw_physics(3, None, {"spring_n_per_m": RANGES["spring_n_per_m"]})
    assert alone["spring_n_per_m"] == draw_physics(3, None, RANGES)["spring_n_per_m"]
    reordered = dict(reversed(list(RANGES.items())))
    assert draw_physics(3, None, reordered) == draw_physics(3, None, RANGES)


@pytest.mark.parametrize("task", ["cable", "cap", "peg"])
def test_every_task_draws_the_wrist_sensors_parameters(task):
    ranges = get_task(task).physics_ranges
    assert {name: ranges[name] for name in WRENCH_RANGES} == WRENCH_RANGES
