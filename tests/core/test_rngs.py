"""The session's generators: named streams of one seed, and seeds a session file can hold."""

from __future__ import annotations

import pytest

from altl.core.limits import MAX_SEED
from altl.core.rngs import make_rngs
from altl.errors import InputError


def test_the_same_seed_and_trial_give_the_same_streams_and_another_trial_others():
    a, b, c = make_rngs(7, 3), make_rngs(7, 3), make_rngs(7, 4)
    assert a.learner.integers(1 << 30, size=4).tolist() == b.learner.integers(1 << 30, size=4).tolist()
    assert make_rngs(7, 3).teacher.random() != c.teacher.random()
    streams = make_rngs(7, 3)
    assert len({streams.learner.random(), streams.teacher.random(), streams.scene.random()}) == 3


@pytest.mark.parametrize(("seed", "trial"), [(-1, 0), (MAX_SEED + 1, 0), (0, -1), (0, MAX_SEED + 1)])
def test_a_seed_or_trial_outside_what_a_session_file_holds_is_an_input_error(seed, trial):
    with pytest.raises(InputError, match="is not from 0 to 9223372036854775807"):
        make_rngs(seed, trial)
    make_rngs(MAX_SEED, MAX_SEED)  # the bounds themselves are seeds


@pytest.mark.parametrize(("seed", "trial"), [(1.5, 0), (1.0, 0), (True, 0), ("1", 0), (0, 2.0)])
def test_a_seed_or_trial_that_is_not_a_whole_number_is_an_input_error(seed, trial):
    with pytest.raises(InputError, match="is not a whole number"):  # 1.5 seeded as 1 would pass unnoticed
        make_rngs(seed, trial)


def test_a_numpy_integer_is_a_seed_as_the_same_int_is():
    import numpy as np

    assert make_rngs(np.int64(7), np.uint8(3)).learner.random() == make_rngs(7, 3).learner.random()
