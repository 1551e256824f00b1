"""The oracle's demonstrations: every tile settles inside its accepted region, under either demo rule."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from altl.cli.app import app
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


def test_the_stable_rule_demonstrates_a_stack_of_tiles_a_centimetre_wide(tmp_path):
    # validate found nothing wrong with it, yet every run's teacher gave up under the default demo_rule
    (tmp_path / "d.yaml").write_text("name: narrow\nattributes: {size: [s]}\ntiles: {by: size, s: {width: 1, "
                                     "thickness: 1}}\ntable: {surface: 21}\n")
    (tmp_path / "t.yaml").write_text(
        "name: narrow\ndomain: d.yaml\nactions:\n"
        "  - {label: a, criteria: {size: s}, expectations: {mean: [0, 21.5], std: [0.5, 0.5]}}\n"
        "  - {label: b, criteria: {size: s}, expectations: {mean: [0, 22.5], std: [0.5, 0.5]}}\n")
    result = CliRunner().invoke(app, ["evaluate", str(tmp_path / "t.yaml"), "--trials", "5", "--json", "-"])
    assert result.exit_code == 0, result.output
    runs = json.loads(result.stdout)["runs"]
    assert len(runs) == 5 and all(r["stopped_by"] == "converged" and r["correct"] for r in runs)
