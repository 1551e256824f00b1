"""Random scenes: objects drawn from the domain, each action guaranteed a usable object."""

from __future__ import annotations

import numpy as np

from altl.core.domain import SceneObject, Task
from altl.errors import InputError


def random_scene(task: Task, rng: np.random.Generator, n_objects: int) -> tuple[SceneObject, ...]:
    """A scene of ``n_objects`` objects, and at least one per action (the ``scene_objects`` option: the
    caller passes the options in force, command line included, so that the value used is the one recorded).

    For each action one object meeting its ground-truth criteria is drawn (the other attributes
    uniformly); the rest are uniform over the domain; the order is shuffled and ids run from 1.
    """
    n_objects = max(n_objects, task.n_actions)
    domain = task.domain
    objects = [domain.random_object(rng, fixed=a.criteria.as_mapping(domain)) for a in task.actions]
    objects += [domain.random_object(rng) for _ in range(n_objects - len(objects))]
    order = rng.permutation(len(objects))
    return tuple(objects[int(k)].with_id(n + 1) for n, k in enumerate(order))


def check_scene(task: Task, scene: str) -> None:
    """``InputError`` unless ``scene`` is one of the task's scenes or ``random``."""
    if scene != "random" and scene not in task.scenes:
        known = ", ".join([*task.scenes, "random"])
        raise InputError(f"task {task.name!r} has no scene {scene!r} (known: {known})", field="scene")


def scene_objects(task: Task, scene: str, rng: np.random.Generator,
                  n_random: int) -> tuple[str, tuple[SceneObject, ...]]:
    """The named scene, or a fresh random one (``random``) of ``n_random`` objects drawn with ``rng``."""
    check_scene(task, scene)
    if scene == "random":
        return "random", random_scene(task, rng, n_random)
    return scene, tuple(task.scenes[scene])


def default_scene(task: Task) -> str:
    """The task file's first scene, or ``random`` when it has none."""
    return next(iter(task.scenes), "random")
