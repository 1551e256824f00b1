"""On the twelve-attribute lunch task the sparse prior and the usable scene ask fewer questions.

The learner's own loop without the table: two demonstrations per action (the first one and the
demonstration query ``altl evaluate`` makes), a random scene of twelve objects, then truthful
answers to the chosen queries until every |V_i| = 1. The same worlds for every learner.
"""

from __future__ import annotations

import numpy as np
import pytest

from altl.core.options import Options
from altl.learning.learner import Evidence, Learner
from altl.learning.min_answers import min_answers
from altl.learning.strategies import get_strategy
from altl.world.scenes import random_scene
from tests.conftest import TASKS

WORLDS = 16


@pytest.fixture(scope="module")
def lunch():
    from altl.files.taskfile import load_task

    return load_task(TASKS / "lunch.yaml")


def criteria_answers(task, seed: int, strategy: str, **options) -> tuple[int, int, bool]:
    """(answers, min_answers, right) of one world."""
    rng = np.random.default_rng(seed)
    scene = random_scene(task, rng, 12)
    learner = Learner.start(task, Options(**options))
    for _ in range(2):
        for i, action in enumerate(task.actions):
            obj = task.domain.random_object(rng, fixed=action.criteria.as_mapping(task.domain))
            learner, _ = learner.observe(i, Evidence("demonstration", True, obj=obj))
    if learner.options.solvable_scenes:
        learner, _ = learner.with_scene(scene)
    fewest = min_answers(learner, [a.criteria for a in task.actions], scene)
    assert fewest is not None
    by_id, choose, answers = {o.id: o for o in scene}, get_strategy(strategy), 0
    rng = np.random.default_rng(seed + 1000)
    while not learner.converged:
        c = choose.choose(learner.candidates(scene), rng)[0].candidate
        truth = task.actions[c.action].criteria
        if c.kind == "label":
            obj = by_id[c.object_id]
            evidence = Evidence("label", truth.accepts(obj), obj=obj)
        else:
            evidence = Evidence("feature", truth.constrains(c.attribute), attribute=c.attribute)
        learner, _ = learner.observe(c.action, evidence)
        answers += 1
    right = all(learner.learned_criteria(i) == a.criteria for i, a in enumerate(task.actions))
    return answers, fewest, right


def mean_answers(task, strategy: str, **options) -> float:
    runs = [criteria_answers(task, seed, strategy, **options) for seed in range(WORLDS)]
    assert all(right for _, _, right in runs)  # a truthful teacher: always right, whatever the prior
    assert all(fewest <= answers for answers, fewest, _ in runs)
    return float(np.mean([answers for answers, _, _ in runs]))


def test_the_sparse_prior_and_the_usable_scene_ask_fewer_questions(lunch):
    uniform = mean_answers(lunch, "paper")
    randomly = mean_answers(lunch, "random")
    sparse = mean_answers(lunch, "paper", criteria_prior="sparse")
    both = mean_answers(lunch, "paper", criteria_prior="sparse", solvable_scenes=True)
    assert sparse <= 0.92 * uniform
    assert both <= 0.80 * uniform
    assert both <= 0.85 * randomly
