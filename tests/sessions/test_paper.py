"""The paper's Table II, row by row, by driving its own query choices and answers."""

from __future__ import annotations

from fractions import Fraction

import pytest

from altl.core.options import Options
from altl.core.rngs import make_rngs
from altl.learning.learner import Evidence, Learner
from altl.learning.queries import best_candidates
from altl.learning.strategies.base import AskingStrategy, Choice
from altl.sessions.loop import Session
from altl.sessions.runs import SessionConfig
from altl.teachers import OracleTeacher

H13 = 0.918295834054489  # H(1/3), the paper's 0.918295834054489

# (|V| at the start, action label, kind, object id, feature, answer, max gain, n_best or None)
SANDWICH = [
    (12, "meat", "feature", 2, "color", True, H13, 15),
    (11, "meat", "feature", 2, "shape", True, 1.0, 1),
    (10, "bread (top)", "label", 3, None, False, H13, 12),
    (9, "bread (top)", "feature", 1, "size", False, 1.0, None),
    (8, "cheese", "feature", 3, "size", True, H13, None),
    (7, "cheese", "label", 1, None, False, 1.0, None),
    (6, "bread (bottom)", "label", 1, None, True, H13, None),
]
COFFEE = [
    (9, "coffee", "feature", 2, "shape", True, H13, None),
    (8, "coffee", "feature", 2, "color", True, 1.0, None),
    (7, "cup", "label", 1, None, True, H13, None),
    (5, "saucer", "feature", 1, "color", False, H13, None),
]


def _action(task, label):
    return [a.label for a in task.actions].index(label)


def _drive(task, rows, start_sizes, final_size, demo_confidence):
    learner = Learner.start(task, Options())
    scene = task.scenes["paper"]
    sizes = [learner.total_size]
    confidences = []
    for demo in task.demonstrations:
        for i, step in enumerate(demo):
            learner, _ = learner.observe(i, Evidence("demonstration", True, obj=step.obj))
        sizes.append(learner.total_size)
        confidences.append(learner.pairing(scene).confidence)
    assert sizes == start_sizes
    assert confidences[0] == pytest.approx(float(demo_confidence), abs=1e-15)
    by_id = {o.id: o for o in scene}
    for V, label, kind, obj_id, feature, answer, gain, n_best in rows:
        assert learner.total_size == V
        best = best_candidates(learner.candidates(scene))
        assert best[0].gain == pytest.approx(gain, abs=1e-12)
        if n_best is not None:
            assert len(best) == n_best
        i = _action(task, label)
        match = [
            c for c in best
            if c.action == i and c.kind == kind and c.object_id == obj_id
            and (feature is None or task.domain.attributes[c.attribute][0] == feature)
        ]
        assert match, f"the paper's query ({label}, {kind}, {obj_id}, {feature}) is not a best query"
        c = match[0]
        truth = task.actions[i].criteria
        if kind == "label":
            assert truth.accepts(by_id[obj_id]) == answer
            learner, _ = learner.observe(i, Evidence("label", answer, obj=by_id[obj_id]))
        else:
            assert truth.constrains(c.attribute) == answer
            learner, _ = learner.observe(i, Evidence("feature", answer, attribute=c.attribute))
    assert learner.total_size == final_size
    assert learner.candidates(scene) == []
    assert all(learner.learned_criteria(i) == a.criteria for i, a in enumerate(task.actions))


def test_sandwich_table_two(sandwich):
    _drive(sandwich, SANDWICH, [296, 28, 12], 4, Fraction(4, 7))


def test_coffee_table_two(coffee):
    # The paper prints 0.5238 (11/21); its own Table III and demonstrations give 13/21 (docs/paper.md).
    _drive(coffee, COFFEE, [222, 21, 9], 3, Fraction(13, 21))


def test_coffee_confidence_after_two_demos_is_five_ninths(coffee):
    learner = Learner.start(coffee, Options())
    for demo in coffee.demonstrations:
        for i, step in enumerate(demo):
            learner, _ = learner.observe(i, Evidence("demonstration", True, obj=step.obj))
    assert learner.pairing(coffee.scenes["paper"]).confidence == pytest.approx(5 / 9, abs=1e-15)


class ScriptedStrategy(AskingStrategy):
    """Picks the paper's query among the best candidates (a test double of the *choice* only)."""

    name = "paper"
    asks = True

    def __init__(self, task, rows):
        self.task, self.rows = task, list(rows)

    def choose(self, candidates, rng):
        if not candidates:
            return []
        V, label, kind, obj_id, feature, *_ = self.rows.pop(0)
        best = best_candidates(candidates)
        i = _action(self.task, label)
        for c in best:
            if c.action == i and c.kind == kind and c.object_id == obj_id and (
                feature is None or self.task.domain.attributes[c.attribute][0] == feature
            ):
                return [Choice(c, len(best))]
        raise AssertionError("scripted query not among the best")


@pytest.mark.parametrize(
    ("name", "rows", "sizes", "confidence"),
    [("sandwich", SANDWICH, [296, 28, 12, 11, 10, 9, 8, 7, 6, 4], 4 / 7),
     ("coffee", COFFEE, [222, 21, 9, 8, 7, 5, 3], 13 / 21)],
)
def test_session_with_oracle_reproduces_the_paper_rows(name, rows, sizes, confidence, request):
    """The whole loop — demo query, pymunk table, oracle answers — on the paper's path."""
    task = request.getfixturevalue(name)
    options = Options()
    config = SessionConfig(task, "paper", task.scenes["paper"], options)
    rngs = make_rngs(0)
    session = Session(config, OracleTeacher(task, options, rngs.teacher), rngs)
    session.strategy = ScriptedStrategy(task, rows)
    result = session.run()
    assert result.version_space == sizes
    demo, *queries, stop = result.trace
    assert demo.query["kind"] == "demo" and demo.confidence == pytest.approx(confidence)
    assert [(q.label, q.answer) for q in queries] == [(r[1], r[5]) for r in rows]
    assert [q.info_gain for q in queries] == pytest.approx([r[6] for r in rows])
    assert stop.query is None and result.converged and result.correct
    assert result.queries["label"] + result.queries["feature"] == len(rows)
