"""The learner: pairing objects with actions, the best object, candidate queries, recovery."""

from __future__ import annotations

import contextlib
import itertools
import json
import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from altl.core.options import Options
from altl.errors import ContradictionError
from altl.learning.learner import Evidence, Learner
from altl.learning.queries import binary_entropy

COLOR, SIZE, SHAPE = 0, 1, 2


def demo(learner: Learner, texts, domain) -> Learner:
    for i, text in enumerate(texts):
        learner, _ = learner.observe(i, Evidence("demonstration", True, obj=domain.parse_object(text)))
    return learner


def scene(domain, *texts, ids=None):
    ids = ids or range(1, len(texts) + 1)
    return [domain.parse_object(t, id=k) for t, k in zip(texts, ids, strict=True)]


def H(p: float) -> float:
    return float(binary_entropy(p))


# -- pairing ---------------------------------------------------------------------------------------
def _random_learner(task, rng: np.random.Generator) -> Learner:
    """Each action: one positive, then a few random answers (contradicting ones skipped)."""
    domain = task.domain
    learner = Learner.start(task, Options())
    for i in range(task.n_actions):
        learner, _ = learner.observe(i, Evidence("demonstration", True, obj=domain.random_object(rng)))
        for _ in range(int(rng.integers(0, 4))):
            if rng.random() < 0.5:
                ev = Evidence("label", bool(rng.random() < 0.5), obj=domain.random_object(rng))
            else:
                ev = Evidence("feature", bool(rng.random() < 0.5), attribute=int(rng.integers(3)))
            with contextlib.suppress(ContradictionError):  # a random answer may contradict
                learner, _ = learner.observe(i, ev)
    return learner


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), extra=st.integers(0, 2), name=st.sampled_from(["sandwich", "coffee"]))
def test_pairing_maximises_total_vote_probability_like_brute_force(seed, extra, name, request):
    task = request.getfixturevalue(name)
    rng = np.random.default_rng(seed)
    learner = _random_learner(task, rng)
    objs = [task.domain.random_object(rng, id=k + 1) for k in range(task.n_actions + extra)]
    probs = learner.vote_matrix(objs)
    best = max(
        sum(probs[i, col] for i, col in enumerate(perm))
        for perm in itertools.permutations(range(len(objs)), task.n_actions)
    )
    pairing = learner.pairing(objs)
    by_id = {o.id: k for k, o in enumerate(objs)}
    cols = [by_id[i] for i in pairing.object_ids]
    assert len(set(cols)) == task.n_actions  # one-to-one
    assert sum(pairing.probabilities) == pytest.approx(best, abs=1e-12)
    assert list(pairing.probabilities) == [probs[i, c] for i, c in enumerate(cols)]
    assert pairing.confidence == pytest.approx(best / task.n_actions, abs=1e-12)


def test_pairing_is_one_to_one_even_when_one_object_is_best_for_all(sandwich):
    d = sandwich.domain
    learner = demo(Learner.start(sandwich, Options()), [
        "large blue rectangle", "small yellow triangle", "small red circle", "small green rectangle",
    ], d)
    objs = scene(d, "small green rectangle", "large red square", "small red circle", "large blue rectangle")
    pairing = learner.pairing(objs)
    assert sorted(pairing.object_ids) == [1, 2, 3, 4]


def test_fewer_objects_than_actions_gives_each_action_its_best(sandwich):
    d = sandwich.domain
    learner = demo(Learner.start(sandwich, Options()), [
        "large blue rectangle", "small yellow triangle", "small red circle", "small green rectangle",
    ], d)
    objs = scene(d, "small blue rectangle", "small red circle")
    pairing = learner.pairing(objs)
    # bread (bottom): 1 shares blue+rectangle (3/7), 2 nothing; cheese: 2 shares small (1/7),
    # 1 shares small too (1/7), the first wins; meat: 2 is the demo itself (7/7);
    # bread (top): 1 shares small+rectangle (3/7), 2 small (1/7).
    assert pairing.object_ids == (1, 1, 2, 1)
    assert pairing.probabilities == pytest.approx((3 / 7, 1 / 7, 1.0, 3 / 7))
    assert pairing.confidence == pytest.approx((3 / 7 + 1 / 7 + 1 + 3 / 7) / 4)


def test_empty_scene_pairs_nothing(sandwich):
    pairing = Learner.start(sandwich, Options()).pairing([])
    assert pairing.object_ids == (None,) * 4 and pairing.confidence == 0.0


def test_paper_sandwich_confidence_after_one_demo_is_four_sevenths(sandwich):
    first = [step.obj for step in sandwich.demonstrations[0]]
    learner = Learner.start(sandwich, Options())
    for i, o in enumerate(first):
        learner, _ = learner.observe(i, Evidence("demonstration", True, obj=o))
    assert learner.pairing(sandwich.scenes["paper"]).confidence == pytest.approx(4 / 7, abs=1e-15)


# -- best object -----------------------------------------------------------------------------------
def test_best_object_ties_go_to_the_lowest_id(sandwich):
    d = sandwich.domain
    learner = demo(Learner.start(sandwich, Options()), ["small green rectangle"] * 4, d)
    # ids 7 and 3 are the same object; 5 shares less. Listed out of id order.
    objs = scene(d, "small green rectangle", "small blue rectangle", "small green rectangle", ids=[7, 5, 3])
    obj, prob = learner.best_object(0, objs)
    assert obj.id == 3 and prob == 1.0


def test_best_object_before_any_demo_is_the_lowest_id(sandwich):
    d = sandwich.domain
    objs = scene(d, "large red circle", "small blue rectangle", "small green square", ids=[4, 2, 9])
    obj, prob = Learner.start(sandwich, Options()).best_object(1, objs)
    assert obj.id == 2 and prob == pytest.approx(7 / 74)


def test_best_object_prefers_higher_vote_over_lower_id(sandwich):
    d = sandwich.domain
    learner = demo(Learner.start(sandwich, Options()), ["small green rectangle"] * 4, d)
    objs = scene(d, "large red square", "large green rectangle", ids=[1, 2])
    obj, prob = learner.best_object(0, objs)
    assert obj.id == 2 and prob == pytest.approx(3 / 7)


# -- candidates ------------------------------------------------------------------------------------
@pytest.fixture
def one_demo(sandwich):
    """Sandwich after one demonstration, every action anchored on small green rectangle."""
    return demo(Learner.start(sandwich, Options()), ["small green rectangle"] * 4, sandwich.domain)


def test_label_candidates_only_for_objects_with_positive_gain(one_demo, sandwich):
    d = sandwich.domain
    # 1 is the example (7/7: no gain), 2 shares nothing (0/7: no gain), 3 shares size+shape (3/7).
    objs = scene(d, "small green rectangle", "large red circle", "small blue rectangle")
    labels = [c for c in one_demo.candidates(objs) if c.kind == "label"]
    assert {c.object_id for c in labels} == {3}
    assert sorted(c.action for c in labels) == [0, 1, 2, 3]
    assert all(c.gain == pytest.approx(H(3 / 7), abs=1e-15) for c in labels)


def test_feature_candidates_only_for_attributes_strictly_between_none_and_all(one_demo, sandwich):
    d = sandwich.domain
    learner, _ = one_demo.observe(0, Evidence("feature", True, attribute=COLOR))  # j(color) = |V|
    learner, _ = learner.observe(0, Evidence("feature", False, attribute=SIZE))  # j(size) = 0
    space = learner.spaces[0]
    assert space.feature_counts().tolist() == [2, 0, 1] and space.size == 2
    objs = scene(d, "small green rectangle")
    feats = [(c.action, c.attribute, c.gain) for c in learner.candidates(objs) if c.kind == "feature"]
    assert [(a, f) for a, f, _ in feats if a == 0] == [(0, SHAPE)]
    assert [g for a, _, g in feats if a == 0] == [pytest.approx(1.0)]
    # the other actions, untouched, offer all three attributes at H(4/7)
    assert sorted((a, f) for a, f, _ in feats if a != 0) == [(a, f) for a in (1, 2, 3) for f in range(3)]


def test_actions_with_one_hypothesis_offer_nothing(one_demo, sandwich):
    learner, _ = one_demo.observe(2, Evidence("feature", False, attribute=COLOR))
    learner, _ = learner.observe(2, Evidence("feature", False, attribute=SIZE))
    assert learner.spaces[2].size == 1
    objs = scene(sandwich.domain, "small blue rectangle", "large green circle")
    cands = learner.candidates(objs)
    assert cands and all(c.action != 2 for c in cands)


def test_no_candidates_before_a_demonstration(sandwich):
    objs = scene(sandwich.domain, "small blue rectangle")
    assert Learner.start(sandwich, Options()).candidates(objs) == []


def test_every_candidate_has_positive_gain(sandwich):
    rng = np.random.default_rng(3)
    for _ in range(20):
        learner = _random_learner(sandwich, rng)
        objs = [sandwich.domain.random_object(rng, id=k + 1) for k in range(5)]
        cands = learner.candidates(objs)
        assert all(c.gain > 0 for c in cands)
        for c in cands:
            space = learner.spaces[c.action]
            if c.kind == "feature":
                assert 0 < space.feature_counts()[c.attribute] < space.size


def test_feature_query_is_phrased_about_the_highest_vote_carrier(one_demo, sandwich):
    d = sandwich.domain
    # anchor small green rectangle. v+: 1 small red circle 1/7, 2 small blue rectangle 3/7,
    # 3 large green square 1/7.
    objs = scene(d, "small red circle", "small blue rectangle", "large green square")
    feats = {c.attribute: c for c in one_demo.candidates(objs) if c.kind == "feature" and c.action == 0}
    assert feats[SIZE].object_id == 2  # small carriers: 1 (1/7) and 2 (3/7)
    assert feats[COLOR].object_id == 3  # the only green one
    assert feats[SHAPE].object_id == 2  # the only rectangle
    assert (feats[SIZE].value, feats[COLOR].value, feats[SHAPE].value) == (0, 3, 2)


def test_feature_query_without_a_carrier_names_no_object(one_demo, sandwich):
    objs = scene(sandwich.domain, "small red circle", "small blue rectangle")  # nothing green
    feats = {c.attribute: c for c in one_demo.candidates(objs) if c.kind == "feature" and c.action == 0}
    assert feats[COLOR].object_id is None
    assert feats[COLOR].value == 3  # still asks about green


# -- updates and recovery --------------------------------------------------------------------------
def test_observe_refuses_a_contradiction_and_names_the_action(one_demo, sandwich):
    learner, _ = one_demo.observe(1, Evidence("feature", False, attribute=COLOR))
    learner, _ = learner.observe(1, Evidence("feature", False, attribute=SIZE))
    with pytest.raises(ContradictionError) as info:
        learner.observe(1, Evidence("feature", False, attribute=SHAPE))
    assert info.value.action == 1
    assert str(info.value) == ("action 2: the answer that the shape does not matter conflicts with the earlier "
                               "demonstration and 2 earlier answers: no rule fits them all")
    assert learner.spaces[1].size == 1


def test_a_contradiction_counts_the_answers_apart_from_the_objects_the_executions_used(one_demo, sandwich):
    d = sandwich.domain
    learner, _ = one_demo.observe(0, Evidence("feature", True, attribute=COLOR))  # green, then
    for _ in range(2):  # the robot used the demonstrated object in two executions, and no one objected
        learner, _ = learner.observe(0, Evidence("execution", True, obj=d.parse_object("small green rectangle")))
    with pytest.raises(ContradictionError) as info:
        learner.observe(0, Evidence("demonstration", True, obj=d.parse_object("large red circle")))
    assert str(info.value) == ("action 1: this demonstration's large red circle conflicts with the earlier "
                               "demonstration, an earlier answer and the objects used in 2 earlier executions: "
                               "no rule fits them all")


def test_a_contradiction_in_a_run_gives_the_answers_about_its_action():
    from typer.testing import CliRunner

    from altl.cli.app import app

    result = CliRunner().invoke(app, ["evaluate", "sandwich", "--scene", "random", "--noise", "0.1", "--recovery",
                                      "verify", "--json", "-"])
    run = json.loads(result.stdout)["runs"][0]
    [said] = run["contradictions"]  # at the checking demonstration, for action 4
    action = int(said.split(":")[0].removeprefix("action ")) - 1
    asked = [e for e in run["trace"] if e["action"] == action and e["query"]["kind"] in ("label", "feature")]
    total = run["queries"]["label"] + run["queries"]["feature"]
    assert 0 < len(asked) < total
    assert f" {len(asked)} earlier answers and the objects used in " in said, said  # the action's, not the run's


def test_bound_bits_is_the_sum_of_log_sizes(one_demo):
    assert one_demo.bound_bits() == pytest.approx(4 * math.log2(7))
    assert one_demo.total_size == 28


def test_pairing_scales_to_sixteen_actions_and_thirty_two_objects(sandwich):
    # Enumerating permutations here (32!/16!) would never finish: the assignment solver must.
    task = replace(sandwich, actions=sandwich.actions * 4)
    rng = np.random.default_rng(11)
    learner = _random_learner(task, rng)
    objs = [task.domain.random_object(rng, id=k + 1) for k in range(32)]
    probs = learner.vote_matrix(objs)
    pairing = learner.pairing(objs)
    assert len(set(pairing.object_ids)) == 16
    # never worse than taking, action by action, the best object still free
    free, greedy = set(range(32)), 0.0
    for i in range(16):
        k = max(free, key=lambda c: probs[i, c])
        greedy += probs[i, k]
        free.remove(k)
    assert sum(pairing.probabilities) >= greedy - 1e-12


@pytest.mark.parametrize(("copies", "n_objects"), [(1, 6), (2, 10), (4, 32), (1, 2)])
def test_pairing_confidence_is_numpys_mean_to_the_bit(sandwich, copies, n_objects):
    # Recorded sessions hold the confidence numpy's mean gave: fewer than 8 actions and from 8 on
    # (where numpy adds pairwise), and with fewer objects than actions (objects reused).
    task = replace(sandwich, actions=sandwich.actions * copies)
    for seed in range(20):
        rng = np.random.default_rng(seed)
        learner = _random_learner(task, rng)
        objs = [task.domain.random_object(rng, id=k + 1) for k in range(n_objects)]
        pairing = learner.pairing(objs)
        assert pairing.confidence == float(np.mean(np.array(pairing.probabilities)))
