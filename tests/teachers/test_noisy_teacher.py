"""NoisyTeacher: flips yes/no answers of any teacher, drawing as the oracle used to."""

from __future__ import annotations

import numpy as np
import pytest

from altl.core.options import Options
from altl.errors import InputError
from altl.teachers import (
    FeatureQuestion,
    LabelQuestion,
    No,
    NoisyTeacher,
    OracleTeacher,
    Quit,
    ReplayTeacher,
    Undo,
    Yes,
)


def _questions(task, n):
    rng = np.random.default_rng(0)
    out = []
    for k in range(n):
        action = k % task.n_actions
        if k % 2:
            out.append(LabelQuestion(action=action, text="label?", obj=task.domain.random_object(rng, id=k)))
        else:
            obj = task.domain.random_object(rng, id=k)
            attribute = k % len(task.domain.attributes)
            out.append(FeatureQuestion(action=action, text="feature?", attribute=attribute, value=0, obj=obj))
    return out


def test_flips_the_oracle_exactly_where_its_draw_falls_below_p(sandwich):
    questions = _questions(sandwich, 200)
    oracle = OracleTeacher(sandwich, Options(), np.random.default_rng(7))
    noisy = NoisyTeacher(oracle, 0.3, oracle.rng)  # the oracle's own generator, as evaluate --noise does
    reference = np.random.default_rng(7)
    flips = 0
    for q in questions:
        truth = oracle.truth(q)
        flip = reference.random() < 0.3
        flips += flip
        assert noisy.answer(q) == (Yes() if truth != flip else No())
    assert 30 < flips < 90  # about 60 of 200
    assert noisy.kind == "oracle"


def test_no_noise_draws_nothing(sandwich):
    rng = np.random.default_rng(3)
    state = rng.bit_generator.state
    oracle = OracleTeacher(sandwich, Options(), np.random.default_rng(1))
    noisy = NoisyTeacher(oracle, 0.0, rng)
    for q in _questions(sandwich, 20):
        assert noisy.answer(q) == (Yes() if oracle.truth(q) else No())
    assert rng.bit_generator.state == state


def test_wraps_the_replay_teacher_and_leaves_undo_and_the_end_alone(sandwich):
    recorded = [("label", True), ("undo", True), ("feature", False)]
    replay = ReplayTeacher(recorded, [], kind="terminal")
    rng = np.random.default_rng(0)
    noisy = NoisyTeacher(replay, 1.0, rng)
    label, feature = _questions(sandwich, 2)[1], _questions(sandwich, 2)[0]
    assert noisy.answer(label) == No()  # p = 1: every yes/no answer is flipped
    state = rng.bit_generator.state
    assert noisy.answer(label) == Undo()
    assert rng.bit_generator.state == state  # no draw for an undo
    assert noisy.answer(feature) == Yes()
    assert isinstance(noisy.answer(feature), Quit)  # the record has ended
    assert noisy.kind == "terminal"


def test_p_must_be_a_probability(sandwich):
    oracle = OracleTeacher(sandwich, Options(), np.random.default_rng(0))
    with pytest.raises(InputError):
        NoisyTeacher(oracle, 1.5, oracle.rng)
