"""The learner with an assumed teacher error and a criteria prior: confidence, stopping, queries."""

from __future__ import annotations

import numpy as np
import pytest

from altl.core.domain import Criteria, SceneObject
from altl.core.options import Options
from altl.errors import InputError
from altl.learning.learner import Evidence, Learner

COLOR, SIZE, SHAPE = 0, 1, 2


def demonstrated(task, options: Options, seed: int = 0) -> Learner:
    """One demonstration per action with an object its true criteria accept."""
    rng = np.random.default_rng(seed)
    learner = Learner.start(task, options)
    for i, action in enumerate(task.actions):
        obj = task.domain.random_object(rng, fixed=action.criteria.as_mapping(task.domain))
        learner, _ = learner.observe(i, Evidence("demonstration", True, obj=obj))
    return learner


def answer_every_feature_truthfully(learner: Learner, task) -> Learner:
    for i, action in enumerate(task.actions):
        for a in range(len(task.domain.attributes)):
            learner, _ = learner.observe(i, Evidence("feature", action.criteria.constrains(a), attribute=a))
    return learner


def test_trusting_uniform_confidence_is_one_over_each_space(sandwich):
    learner = demonstrated(sandwich, Options())
    assert learner.map_probabilities() == (1 / 7,) * 4
    assert learner.confidence() == pytest.approx((1 / 7) ** 4, rel=1e-15)


def test_noisy_learner_is_done_once_the_task_confidence_reaches_the_stop(sandwich):
    learner = demonstrated(sandwich, Options(teacher_error=0.1, stop_confidence=0.95))
    assert not learner.done
    once = answer_every_feature_truthfully(learner, sandwich)
    # One truthful answer per attribute: a hypothesis d attributes off the truth weighs 9^-d of it.
    # Σ over the seven masks = (1 + 1/9)^3 − 9^-k (the empty mask is not one), so the truth has
    # 729/919 when it constrains k = 1 attribute and 729/991 when k = 2.
    expected = [729 / (1000 - 729 * 9.0 ** -len(a.criteria.terms)) for a in sandwich.actions]
    assert once.map_probabilities() == pytest.approx(expected, rel=1e-12)
    assert once.confidence() == pytest.approx(float(np.prod(expected)), rel=1e-12)
    assert not once.done  # about 0.40
    thrice = answer_every_feature_truthfully(answer_every_feature_truthfully(once, sandwich), sandwich)
    assert thrice.confidence() >= 0.95 and thrice.done
    assert all(thrice.learned_criteria(i) == a.criteria for i, a in enumerate(sandwich.actions))
    assert thrice.total_size == 4 * 7  # soft answers delete nothing


def test_a_sparse_prior_never_lets_a_trusting_learner_stop_early(sandwich, coffee):
    options = Options(criteria_prior="sparse", prior_mean_attributes=1.0)  # ρ = 1/3
    learner = Learner.start(sandwich, options)
    first = sandwich.domain.parse_object("small green rectangle")
    learner, _ = learner.observe(0, Evidence("demonstration", True, obj=first))
    learner, _ = learner.observe(0, Evidence("feature", False, attribute=COLOR))  # {small}, {rectangle}, {small, rect.}
    learner, _ = learner.observe(0, Evidence("feature", True, attribute=SHAPE))  # {rectangle} 2/3, {small, rect.} 1/3
    assert learner.spaces[0].size == 2
    assert learner.map_probabilities()[0] == pytest.approx(2 / 3)
    assert learner.learned_criteria(0) == Criteria.from_mapping(sandwich.domain, {"shape": "rectangle"})
    assert not learner.done  # three actions have no demonstration, and this one still has two hypotheses
    done = demonstrated(coffee, options)
    for i, action in enumerate(coffee.actions):
        while done.spaces[i].size > 1:
            assert not done.done
            space = done.spaces[i]
            a = next(a for a in range(3) if 0 < space.feature_counts()[a] < space.size)
            done, _ = done.observe(i, Evidence("feature", action.criteria.constrains(a), attribute=a))
    assert done.done and done.converged


def test_noisy_answers_never_contradict_and_leave_the_sizes(sandwich):
    learner = demonstrated(sandwich, Options(teacher_error=0.2))
    learner, up = learner.observe(0, Evidence("feature", True, attribute=COLOR))
    learner, up2 = learner.observe(0, Evidence("feature", False, attribute=COLOR))
    assert (up.size_before, up.size_after, up2.size_after) == (7, 7, 7)


def test_noisy_candidates_skip_objects_every_hypothesis_agrees_on(sandwich):
    rng = np.random.default_rng(3)
    learner = Learner.start(sandwich, Options(teacher_error=0.1, criteria_prior="sparse", prior_mean_attributes=1.0))
    first = sandwich.domain.parse_object("small green rectangle", id=1)
    learner, _ = learner.observe(0, Evidence("demonstration", True, obj=first))
    for _ in range(5):
        answer = Evidence("label", bool(rng.random() < 0.5), obj=sandwich.domain.random_object(rng))
        learner, _ = learner.observe(0, answer)
    parse = sandwich.domain.parse_object
    scene = [first, parse("large blue circle", id=2), parse("small red rectangle", id=3)]
    labels = {c.object_id for c in learner.candidates(scene) if c.kind == "label" and c.action == 0}
    # object 1 is the demonstration (every mask accepts it); object 2 shares no value with it (every mask rejects it)
    assert labels == {3}
    assert learner.vote_matrix(scene)[0, 0] == pytest.approx(1.0, abs=1e-12)


def test_execution_stays_hard_evidence_under_noise(sandwich):
    learner = demonstrated(sandwich, Options(teacher_error=0.1))
    anchor = learner.spaces[0].anchor
    other = tuple((v + 1) % len(sandwich.domain.attributes[a][1]) if a == COLOR else v for a, v in enumerate(anchor))
    learner, up = learner.observe(0, Evidence("execution", True, obj=SceneObject(other)))
    assert up.size_after == 3  # the masks that ignore the colour


def test_ranked_hypotheses_are_sorted_and_cut(sandwich):
    learner = demonstrated(sandwich, Options(teacher_error=0.1))
    learner, _ = learner.observe(0, Evidence("feature", True, attribute=SHAPE))
    r = learner.ranked_hypotheses(0, 4)
    probs = [p for _, p in r.items]
    assert probs == sorted(probs, reverse=True) and len(probs) == 4
    assert probs[0] == pytest.approx(9 / 39) and r.cut and r.total == 7


@pytest.mark.parametrize(
    ("name", "value"),
    [("teacher_error", 0.5), ("teacher_error", -0.1), ("stop_confidence", 0.0), ("stop_confidence", 1.5),
     ("criteria_prior", "dense"), ("prior_mean_attributes", 0.0)],
)
def test_invalid_posterior_options_are_refused(name, value):
    with pytest.raises(InputError, match=name):
        Options().with_overrides({name: value})
