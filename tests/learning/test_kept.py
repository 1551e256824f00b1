"""What the learner keeps with an unchanged action's model gives what a fresh computation gives."""

from __future__ import annotations

import contextlib

import numpy as np
import pytest

from altl.core.options import Options
from altl.errors import ContradictionError
from altl.learning.learner import Evidence, Learner
from altl.learning.location import LocationModel


def _rebuilt(task, learner: Learner) -> Learner:
    """The same learner from its evidence alone: new spaces, nothing kept from earlier questions."""
    fresh = Learner.start(task, learner.options)
    for i, evidence in enumerate(learner.evidence):
        for e in evidence:
            fresh, _ = fresh.observe(i, e)
    return fresh


@pytest.mark.parametrize("name", ["sandwich", "coffee"])
@pytest.mark.parametrize("teacher_error", [0.0, 0.1])
def test_candidates_pairing_and_best_objects_after_many_answers_match_a_rebuilt_learner(name, teacher_error, request):
    task = request.getfixturevalue(name)
    domain, rng = task.domain, np.random.default_rng(7)
    scene = [domain.random_object(rng).with_id(k) for k in range(1, 7)]
    learner = Learner.start(task, Options(teacher_error=teacher_error))
    for i in range(task.n_actions):
        learner, _ = learner.observe(i, Evidence("demonstration", True, obj=domain.random_object(rng)))
    for _ in range(12):  # ask, answer one action, ask again: the other actions' models are kept
        learner.pairing(scene), learner.candidates(scene)
        i = int(rng.integers(task.n_actions))
        obj = scene[int(rng.integers(len(scene)))]
        evidence = (Evidence("execution", True, obj=obj) if rng.random() < 0.3
                    else Evidence("label", bool(rng.random() < 0.5), obj=obj))
        with contextlib.suppress(ContradictionError):
            learner, _ = learner.observe(i, evidence)
        fresh = _rebuilt(task, learner)
        assert learner.candidates(scene) == fresh.candidates(scene)
        assert learner.pairing(scene) == fresh.pairing(scene)
        for a in range(task.n_actions):
            assert learner.best_object(a, scene) == fresh.best_object(a, scene)


def test_a_kept_query_plan_gives_the_points_of_a_new_model():
    model = LocationModel.empty((0.5, 0.3))
    for point in [(0.2, 21.4), (-0.3, 21.1), (0.05, 21.9)]:
        model = model.with_point(point)
        twin = LocationModel(model.points.copy(), model.prior_std, model.trusted_mask.copy())
        for seed in range(6):  # the same model asked again (its plan kept) and a new one: same points
            p, d = model.query_point(np.random.default_rng(seed), 2.0, rule="exact")
            q, e = twin.query_point(np.random.default_rng(seed), 2.0, rule="exact")
            twin = LocationModel(model.points.copy(), model.prior_std, model.trusted_mask.copy())
            assert (p.tolist(), d) == (q.tolist(), e)
