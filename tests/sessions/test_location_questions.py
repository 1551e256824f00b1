"""Which "can it go here?" questions are asked: none about a rejected object, none about a known point."""

from __future__ import annotations

import pytest

from altl.core.options import task_options
from altl.core.rngs import make_rngs
from altl.sessions.loop import Session
from altl.sessions.runs import SessionConfig
from altl.teachers import OracleTeacher
from altl.world.scenes import scene_objects


def _run(task, seed: int, **options):
    opts = task_options(task, options)
    rngs = make_rngs(seed)
    name, objects = scene_objects(task, "random", rngs.scene, opts.scene_objects)
    config = SessionConfig(task, name, objects, opts, seed=seed)
    return Session(config, OracleTeacher(task, opts, rngs.teacher), rngs).run()


@pytest.mark.parametrize("seed", range(12))
def test_a_rejected_object_is_never_asked_about_nor_learned_from(coffee, seed):
    result = _run(coffee, seed)
    for row in result.trace:
        if row.query and row.query["kind"] == "label" and row.answer is False:
            assert row.location is None
    n_located = sum(1 for row in result.trace if row.location and row.location["answer"])
    demos = 1 + result.queries["demo"]
    assert sum(loc.n for loc in result.learner.locations) == demos * len(coffee.actions) + n_located


@pytest.mark.parametrize("seed", range(12))
def test_no_settled_point_is_asked_about_twice_for_an_action(sandwich, seed):
    result = _run(sandwich, seed)
    seen = set()
    for row in result.trace:
        if row.location:
            key = (row.action, round(row.location["settled"][0], 2), round(row.location["settled"][1], 2))
            assert key not in seen
            seen.add(key)


def test_altl_0_1_asked_after_every_criteria_answer(coffee):
    # location_questions: always is what a session file without the option was made with.
    result = _run(coffee, 3, location_questions="always")
    asked = [row for row in result.trace if row.query and row.query["kind"] in ("label", "feature")]
    assert asked and all(row.location is not None for row in asked)
