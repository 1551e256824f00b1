"""The oracle's demonstrations: every tile settles inside its accepted region, under either demo rule."""

from __future__ import annotations

import numpy as np
import pytest

from altl.core.options import Options
from altl.files.bundled import bundled_task_paths
from altl.files.taskfile import load_task
from altl.teachers import OracleTeacher
from altl.world.table import Table


@pytest.fixture(scope="module")
def sandwich():
    return load_task(next(p for p in bundled_task_paths() if p.stem == "sandwich"))


def demonstrate(task, rule: str, seed: int):
    options = Options().with_overrides({"demo_rule": rule})
    teacher = OracleTeacher(task, options, np.random.default_rng(seed))
    return teacher.demonstrate(Table(task.domain, ()), len(task.demonstrations))


@pytest.mark.parametrize("rule", ["stable", "any"])
@pytest.mark.parametrize("seed", range(6))
def test_every_demonstrated_tile_settles_inside_its_accepted_region(sandwich, rule, seed):
    demo = demonstrate(sandwich, rule, seed)
    assert len(demo.placements) == sandwich.n_actions
    for action, placement in zip(sandwich.actions, demo.placements, strict=True):
        assert action.expectation.mahalanobis(placement.settled) <= Options().accept_radius
    # the table it hands over is the one it built, tile for tile
    assert demo.snapshots[-1].placed == tuple(demo.table.tiles())


def test_stable_rule_demonstrates_flat_tiles_on_the_stack(sandwich):
    for seed in range(6):
        for placement in demonstrate(sandwich, "stable", seed).placements:
            assert abs(placement.angle_rad) < 0.02  # lying on the stack; a tile that tipped leans > 0.2


def test_a_seed_gives_the_same_demonstration_twice(sandwich):
    assert demonstrate(sandwich, "stable", 3).placements == demonstrate(sandwich, "stable", 3).placements
