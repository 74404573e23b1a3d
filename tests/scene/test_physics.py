"""Per-scene physics: drawn from the documented ranges, fixed by the seed, overridable by name."""

from __future__ import annotations

import pytest

from lemmo.scene.physics import PHYSICS_RANGES, Range, draw_physics


def test_draws_fall_in_their_ranges_and_vary_with_the_seed():
    draws = [draw_physics(seed) for seed in range(50)]
    for name, rng in PHYSICS_RANGES.items():
        values = [d[name] for d in draws]
        assert all(rng.low <= v <= rng.high for v in values), name
        assert max(values) - min(values) > 0.5 * (rng.high - rng.low), name


def test_same_seed_same_world_and_overrides_win():
    assert draw_physics(3) == draw_physics(3)
    name = next(iter(PHYSICS_RANGES))
    assert draw_physics(3, {name: 0.123})[name] == 0.123
    others = {k: v for k, v in draw_physics(3, {name: 0.123}).items() if k != name}
    assert others == {k: v for k, v in draw_physics(3).items() if k != name}


def test_unknown_override_is_named():
    with pytest.raises(KeyError, match="unknown physics parameter"):
        draw_physics(0, {"gravity": 1.0})


def test_a_task_draws_its_own_ranges_the_same_way():
    ranges = {"spring_n_per_m": Range(10.0, 20.0, "N/m", "a task's own spring")}
    drawn = draw_physics(3, ranges=ranges)
    assert set(drawn) == {"spring_n_per_m"} and 10.0 <= drawn["spring_n_per_m"] <= 20.0
    assert draw_physics(3, ranges=ranges) == drawn
    assert draw_physics(3, {"spring_n_per_m": 12.0}, ranges) == {"spring_n_per_m": 12.0}
    with pytest.raises(KeyError, match="cable_friction"):
        draw_physics(3, {"cable_friction": 0.4}, ranges)
