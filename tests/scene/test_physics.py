"""Per-scene physics: drawn from the documented ranges, fixed by the seed, overridable by name."""

from __future__ import annotations

import pytest

from lemmo.scene.physics import PHYSICS_RANGES, draw_physics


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
