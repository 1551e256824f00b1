"""The session's event stream: deterministic, folded into the result, and undo restores the state."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from altl.evaluation.runner import TrialSpec, build_config
from altl.sessions.events import (
    AnswerGiven,
    DemonstrationGiven,
    IterationStarted,
    SessionStarted,
    SessionStopped,
    Undone,
)
from altl.sessions.loop import Session
from altl.teachers import OracleTeacher, TableSnapshot, Undo
from altl.world.table import Table

TASKS = Path(__file__).resolve().parents[2] / "tasks"


FILES = {"make-sandwich": "sandwich.yaml", "serve-coffee": "coffee.yaml"}


def _session(task, seed, teacher_of=None, trial=0):
    spec = TrialSpec(str(TASKS / FILES[task.name]), scene="random", seed=seed, trial=trial)
    config, rngs = build_config(spec, task)
    teacher = OracleTeacher(task, config.options, rngs.teacher)
    if teacher_of is not None:
        teacher = teacher_of(teacher)
    events = []
    return Session(config, teacher, rngs, events.append), events


def test_same_seed_gives_the_same_event_stream(sandwich):
    first_session, first = _session(sandwich, seed=5)
    second_session, second = _session(sandwich, seed=5)
    first_session.run()
    second_session.run()
    assert len(first) > 30
    assert first == second
    assert isinstance(first[0], SessionStarted) and first[0].teacher == "oracle"
    assert isinstance(first[-1], SessionStopped) and first[-1].reason == "converged"
    other_session, other = _session(sandwich, seed=5, trial=1)
    other_session.run()
    assert other != first


def test_the_result_is_the_fold_of_the_events(coffee):
    session, events = _session(coffee, seed=3)
    result = session.run()
    iterations = [e for e in events if isinstance(e, IterationStarted)]
    answers = [e for e in events if isinstance(e, AnswerGiven)]
    assert result.version_space[1:] == [e.V for e in iterations]  # the first entry: before the first demo
    assert result.queries["label"] == sum(a.kind == "label" for a in answers)
    assert result.queries["location"] == sum(a.kind == "location" for a in answers)
    assert [row.answer for row in result.trace if row.action is not None] == [
        a.answer for a in answers if a.kind in ("label", "feature")
    ]
    assert iterations[-1].stopping and result.trace[-1].query is None


def test_demonstration_snapshots_are_the_table_after_each_placement(sandwich):
    session, events = _session(sandwich, seed=8)
    session.run()
    demos = [e for e in events if isinstance(e, DemonstrationGiven)]
    assert demos
    for demo in demos:
        assert len(demo.snapshots) == len(demo.placements) == sandwich.n_actions
        again = Table(sandwich.domain, session.config.scene)
        for placement, snapshot in zip(demo.placements, demo.snapshots, strict=True):
            again.place(placement.obj, placement.commanded)
            assert snapshot == TableSnapshot.of(again)
        assert [t.obj for t in demo.snapshots[-1].tiles()] == [p.obj for p in demo.placements]


class UndoOnce:
    """The oracle, but at answer number ``at`` it first takes the last answer back."""

    def __init__(self, oracle: OracleTeacher, at: int) -> None:
        self.oracle, self.at, self.asked = oracle, at, 0
        self.kind = oracle.kind

    def answer(self, question):
        self.asked += 1
        if self.asked == self.at:
            return Undo()
        return self.oracle.answer(question)

    def demonstrate(self, table, index):
        return self.oracle.demonstrate(table, index)

    def confirm_contradiction(self, message):
        return self.oracle.confirm_contradiction(message)


def test_undo_restores_the_state_and_the_session_goes_on_as_if_never_asked(sandwich):
    plain_session, plain = _session(sandwich, seed=2)
    expected = plain_session.run()
    for at in (2, 3, 5):
        session, events = _session(sandwich, seed=2, teacher_of=lambda o, at=at: UndoOnce(o, at))
        result = session.run()
        assert sum(isinstance(e, Undone) for e in events) == 1
        # Everything after the undo is what the plain session did from the restored iteration on:
        # the learner's generator was restored too, so the same query points are drawn again.
        undo = next(k for k, e in enumerate(events) if isinstance(e, Undone))
        restart = next(k for k, e in enumerate(plain) if isinstance(e, IterationStarted)
                       and e.iteration == events[undo].iteration)
        # Answers before the one taken back are given again by the loop itself (marked repeated).
        after = [replace(e, repeated=False) if isinstance(e, AnswerGiven) else e for e in events[undo + 1:]]
        assert after == plain[restart:]
        assert events[undo].took_back is not None
        assert result.trace == expected.trace
        assert result.version_space == expected.version_space
        assert result.queries == expected.queries and result.executions == expected.executions
        assert result.contradictions == expected.contradictions == []
