"""evolve(): the same value as dataclasses.replace for the loop's plain frozen values, and a refusal otherwise."""

from __future__ import annotations

import dataclasses
from functools import cached_property

import pytest

from altl.core.evolve import evolve
from altl.errors import AltlError
from altl.sessions.state import Given, LoopState
from altl.sessions.trace import Trace


def test_evolve_gives_what_replace_gives_and_leaves_the_original():
    state = LoopState(learner=None, iteration=3, given=(Given("label", True, "can I use it?"),))  # type: ignore[arg-type]
    new = evolve(state, answers=2, trace=Trace(executions=4))
    assert new == dataclasses.replace(state, answers=2, trace=Trace(executions=4))
    assert (new.answers, new.trace.executions, new.iteration) == (2, 4, 3)
    assert (state.answers, state.trace.executions) == (0, 0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        new.answers = 5  # type: ignore[misc]


def test_evolve_refuses_an_unknown_field():
    with pytest.raises(AltlError, match="no field answerz"):
        evolve(LoopState(learner=None), answerz=1)  # type: ignore[arg-type]


@dataclasses.dataclass(frozen=True)
class _Checked:
    n: int

    def __post_init__(self) -> None:
        if self.n < 0:
            raise ValueError("negative")


@dataclasses.dataclass(frozen=True)
class _Cached:
    n: int

    @cached_property
    def double(self) -> int:
        return 2 * self.n


@pytest.mark.parametrize("value", [_Checked(1), _Cached(1)])
def test_evolve_refuses_a_class_whose_init_does_more_than_store_fields(value):
    with pytest.raises(AltlError, match="plain dataclass"):
        evolve(value, n=2)
