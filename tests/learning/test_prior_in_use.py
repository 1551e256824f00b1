"""The sparse prior in use: demonstrations weigh the masks, the posterior steers label and feature
queries and the pairing, and the usable-scene promise removes hypotheses as hard evidence.

The blocks have colour (4 values), size (2) and shape (4). With ``prior_mean_attributes=1`` the
sparse prior has ρ = 1/3, so each constraint halves a mask's prior weight.
"""

from __future__ import annotations

import pytest

from altl.core.options import Options
from altl.errors import ContradictionError
from altl.learning.learner import Evidence, Learner
from altl.learning.posterior import probability
from altl.learning.queries import binary_entropy
from altl.learning.recovery import rebuild

SPARSE = Options(criteria_prior="sparse", prior_mean_attributes=1.0)


def demonstrate(task, options: Options, *objects: str) -> Learner:
    learner = Learner.start(task, options)
    for text in objects:
        learner, _ = learner.observe(0, Evidence("demonstration", True, obj=task.domain.parse_object(text)))
    return learner


def terms(task, **mapping: str):
    from altl.core.domain import Criteria

    return Criteria.from_mapping(task.domain, mapping)


def test_a_second_demonstration_favours_the_attributes_it_agrees_on_by_their_value_counts(coffee):
    # Left: {color}, {size}, {color, size}, prior weights 1/2, 1/2, 1/4. Agreeing by chance has
    # likelihood 1/4 on colour and 1/2 on size, so the weights become 1/2·4, 1/2·2, 1/4·8 = 2, 1, 2.
    learner = demonstrate(coffee, SPARSE, "large blue rectangle", "large blue circle")
    space = learner.spaces[0]
    assert space.size == 3
    assert probability(space, terms(coffee, color="blue")) == pytest.approx(2 / 5, rel=1e-12)
    assert probability(space, terms(coffee, size="large")) == pytest.approx(1 / 5, rel=1e-12)
    assert probability(space, terms(coffee, color="blue", size="large")) == pytest.approx(2 / 5, rel=1e-12)


def test_the_uniform_prior_stays_the_papers_committee_after_demonstrations(coffee):
    space = demonstrate(coffee, Options(), "large blue rectangle", "large blue circle").spaces[0]
    assert space.is_uniform and space.log_weights is None and space.size == 3


def test_the_posterior_steers_both_label_and_feature_queries(coffee):
    # Uniform: every split is 1/3 against 2/3, so all five queries tie. Sparse (weights 2/5, 1/5,
    # 2/5): "does the size matter?" (3/5) and "can I use the small blue square?" (only {color}
    # accepts it: 2/5) carry H(2/5) bits; the colour feature (4/5) and the large red square ({size}:
    # 1/5) carry H(1/5).
    scene = [coffee.domain.parse_object(t, id=n + 1) for n, t in enumerate(["small blue square", "large red square"])]
    for options, expected in ((Options(), {("feature", 0): 1 / 3, ("feature", 1): 1 / 3, ("label", 1): 1 / 3,
                                            ("label", 2): 1 / 3}),
                              (SPARSE, {("feature", 0): 1 / 5, ("feature", 1): 2 / 5, ("label", 1): 2 / 5,
                                        ("label", 2): 1 / 5})):
        learner = demonstrate(coffee, options, "large blue rectangle", "large blue circle")
        candidates = [c for c in learner.candidates(scene) if c.action == 0]
        got = {(c.kind, c.attribute if c.kind == "feature" else c.object_id): c.gain for c in candidates}
        assert got == pytest.approx({k: float(binary_entropy(p)) for k, p in expected.items()}, abs=1e-12)
    best = max(got.values())
    assert sorted(k for k, g in got.items() if g > best - 1e-9) == [("feature", 1), ("label", 1)]


def test_the_pairing_uses_the_posterior_votes(coffee):
    scene = [coffee.domain.parse_object(t, id=n + 1) for n, t in enumerate(["small blue square", "large red square"])]
    learner = demonstrate(coffee, SPARSE, "large blue rectangle", "large blue circle")
    assert learner.vote_matrix(scene)[0] == pytest.approx([2 / 5, 1 / 5], rel=1e-12)
    assert learner.best_object(0, scene)[0].id == 1


def test_the_usable_scene_keeps_the_hypotheses_that_accept_some_object(coffee):
    learner = demonstrate(coffee, Options(solvable_scenes=True), "large blue rectangle")
    scene = [coffee.domain.parse_object("small blue circle", id=1)]  # agrees on the colour only
    promised, updates = learner.with_scene(scene)
    assert [(u.action, u.cause, u.size_before, u.size_after) for u in updates] == [(0, "scene", 7, 1)]
    assert promised.learned_criteria(0) == terms(coffee, color="blue")
    assert promised.knows_scene(0) and not learner.knows_scene(0)
    assert promised.with_scene(scene)[1] == []  # once per action
    # An answer that contradicts the promise is a contradiction like any other: rebuilding keeps
    # the newer evidence, so the promise is what is dropped.
    rebuilt, _, dropped = rebuild(promised, 0, Evidence("label", False, obj=scene[0]))
    assert [e.cause for e in dropped] == ["scene"] and rebuilt.spaces[0].size == 6


def test_a_table_that_breaks_the_promise_is_a_contradiction(coffee):
    learner = demonstrate(coffee, Options(solvable_scenes=True), "large blue rectangle")
    with pytest.raises(ContradictionError, match="promise that some object on the table") as e:
        learner.with_scene([coffee.domain.parse_object("small red circle", id=1)])
    assert e.value.action == 0


def test_a_trusting_sparse_learner_with_a_usable_scene_still_stops_only_at_one_hypothesis(coffee):
    learner = demonstrate(coffee, Options(criteria_prior="sparse", solvable_scenes=True), "large blue rectangle")
    learner, _ = learner.with_scene([coffee.domain.parse_object("large blue circle", id=1)])
    assert learner.spaces[0].size == 3 and not learner.done  # {color}, {size}, {color, size} left
    assert learner.spaces[1].size == 74 and not learner.spaces[1].has_positive
