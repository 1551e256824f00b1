"""Scenes: the task file's named ones, and random ones in which every action has an object to use."""

from __future__ import annotations

from dataclasses import replace
from itertools import permutations

import numpy as np
import pytest

from altl.errors import InputError
from altl.world.scenes import check_scene, default_scene, random_scene, scene_objects

# The sandwich's ground truth, as its task file writes it (actions bottom of the stack first).
SANDWICH_CRITERIA = [
    {"shape": "rectangle"},                 # bread (bottom)
    {"color": "yellow", "size": "small"},   # cheese
    {"color": "red", "shape": "circle"},    # meat
    {"shape": "rectangle"},                 # bread (top)
]
COFFEE_CRITERIA = [{"size": "large"}, {"shape": "square"}, {"color": "blue", "shape": "triangle"}]


def _meets(values: dict[str, str], criteria: dict[str, str]) -> bool:
    return all(values[a] == v for a, v in criteria.items())


def _one_object_per_action(task, scene, criteria) -> bool:
    """Whether distinct objects of ``scene`` can be given to the actions, each meeting its criteria."""
    values = [task.domain.object_values(o) for o in scene]
    return any(all(_meets(values[k], c) for k, c in zip(pick, criteria, strict=False))
               for pick in permutations(range(len(scene)), len(criteria)))


def _scene(task, seed: int, n_objects: int = 0):
    return random_scene(task, np.random.default_rng(seed), n_objects)


@pytest.mark.parametrize(("name", "criteria"), [("sandwich", SANDWICH_CRITERIA), ("coffee", COFFEE_CRITERIA)])
def test_every_action_has_its_own_object_meeting_the_ground_truth(request, name, criteria):
    task = request.getfixturevalue(name)
    for seed in range(60):
        scene = _scene(task, seed)
        assert _one_object_per_action(task, scene, criteria), f"seed {seed}: {scene}"


def test_the_matching_also_holds_with_extra_objects(sandwich):
    for seed in range(30):
        assert _one_object_per_action(sandwich, _scene(sandwich, seed, 9), SANDWICH_CRITERIA)


def test_the_default_scene_has_one_object_per_action_and_no_distractor(sandwich):
    for seed in range(30):
        scene = _scene(sandwich, seed)
        assert len(scene) == 4
        for obj in scene:
            values = sandwich.domain.object_values(obj)
            assert any(_meets(values, c) for c in SANDWICH_CRITERIA), values


def test_extra_objects_are_drawn_from_the_whole_domain(sandwich):
    seen = set()
    for seed in range(40):
        seen |= {o.codes for o in _scene(sandwich, seed, 12)}
    assert len(seen) == 4 * 2 * 4  # every colour, size and shape combination turns up


@pytest.mark.parametrize(("n_objects", "expected"), [(4, 4), (7, 7), (2, 4), (0, 4)])
def test_ids_run_from_one_over_the_scene(sandwich, n_objects, expected):
    scene = _scene(sandwich, 3, n_objects)
    assert [o.id for o in scene] == list(range(1, expected + 1))


def test_the_same_seed_gives_the_same_scene(sandwich):
    assert _scene(sandwich, 42) == _scene(sandwich, 42)
    assert _scene(sandwich, 42, 8) == _scene(sandwich, 42, 8)


def test_different_seeds_usually_give_different_scenes(sandwich):
    scenes = {_scene(sandwich, seed, 6) for seed in range(20)}
    assert len(scenes) >= 18


def test_the_order_is_shuffled(sandwich):
    # The object drawn for the bottom bread (a rectangle) does not always come first.
    firsts = {sandwich.domain.object_values(_scene(sandwich, seed)[0])["shape"] for seed in range(30)}
    assert firsts - {"rectangle"}


def test_a_named_scene_is_the_task_files(sandwich):
    name, objects = scene_objects(sandwich, "paper", np.random.default_rng(0), 0)
    assert name == "paper"
    assert [(o.id, sandwich.domain.describe(o)) for o in objects] == [
        (1, "small blue rectangle"), (2, "small red circle"), (3, "small yellow circle"),
        (4, "large green rectangle"),
    ]


def test_random_draws_from_the_given_generator(sandwich):
    name, objects = scene_objects(sandwich, "random", np.random.default_rng(5), 0)
    assert name == "random"
    assert objects == _scene(sandwich, 5)


def test_the_default_scene_is_the_first_in_the_file(sandwich, coffee):
    assert default_scene(sandwich) == "paper"
    assert default_scene(coffee) == "paper"


def test_an_unknown_scene_lists_the_known_ones(sandwich):
    with pytest.raises(InputError) as caught:
        check_scene(sandwich, "kitchen")
    assert caught.value.field == "scene"
    assert caught.value.message == "task 'make-sandwich' has no scene 'kitchen' (known: paper, random)"


def test_scene_objects_rejects_an_unknown_scene_too(sandwich):
    with pytest.raises(InputError, match=r"known: paper, random"):
        scene_objects(sandwich, "Paper", np.random.default_rng(0), 0)


def test_known_scenes_pass_the_check(sandwich):
    check_scene(sandwich, "paper")
    check_scene(sandwich, "random")


def test_a_task_without_scenes_defaults_to_random_and_knows_only_random(sandwich):
    bare = replace(sandwich, scenes={})
    assert default_scene(bare) == "random"
    with pytest.raises(InputError, match=r"\(known: random\)$"):
        check_scene(bare, "paper")
