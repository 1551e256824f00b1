"""The loop's side of answers: asking the teacher (or giving an answer again after an undo), the
prompt when evidence contradicts, and undo itself. ``Session`` takes these from ``Answering``."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np

from altl.core.options import Options
from altl.core.plugins import shown
from altl.errors import ContradictionError, PluginError
from altl.learning.learner import Evidence, Update
from altl.learning.recovery import RecoveryPolicy
from altl.sessions import events as ev
from altl.sessions.state import Given, LoopState, taken_back, undo_target
from altl.teachers import Question, Quit, Teacher, Undo, Yes
from altl.teachers.protocol import reply_problem


class Answering:
    """Answers, contradictions and undo over the loop's ``state`` (see ``Session``)."""

    state: LoopState
    teacher: Teacher
    options: Options
    policy: RecoveryPolicy
    rng: np.random.Generator
    _saved: list[LoopState]
    _again: list[Given]  # answers to give again after an undo, before asking the teacher
    _take_back: int  # how many of the iteration's last answers the next undo takes back
    undos: int  # undos taken in the session so far (an undo does not take this back)
    _set: Callable[..., None]
    _emit: Callable[[Any], None]

    # -- answers, updates, contradictions ------------------------------------------------------------
    def _checked(self, call: str, reply: Any) -> Any:
        """``reply``, which the teacher returned from ``call``, if it is one: any teacher's, as the
        session file must hold only what it reads back (a ``seconds`` of -3 made it unreadable)."""
        what = reply_problem(reply)
        if what is not None:
            raise PluginError(f"teacher {self.teacher.kind!r} returned {shown(reply)} from {call}{what}")
        return reply

    def _answer(self, question: Question, settled: tuple[float, float] | None = None) -> bool | Undo | Quit:
        repeated, seconds = bool(self._again), None
        if repeated:
            value = self._again.pop(0).answer  # given before the answer an undo took back: given again
        else:
            answer = self._checked("answer()", self.teacher.answer(question))
            while isinstance(answer, Undo) and self._nothing_to_take_back():
                answer = self._checked("answer()", self.teacher.answer(question))
            if isinstance(answer, (Undo, Quit)):
                return answer
            value, seconds = answer.value, answer.seconds
        self._given(question.kind, value, question.text)
        self._emit(ev.AnswerGiven(self.state.iteration, question.kind, question.action, value,
                                  self.teacher.kind, settled, repeated, seconds))
        return value

    def _given(self, kind: str, value: bool, question: str) -> None:
        self._set(answers=self.state.answers + 1, given=(*self.state.given, Given(kind, value, question)))

    def _observe(self, action: int, evidence: Evidence) -> Update | Undo | Quit:
        try:
            learner, update = self.state.learner.observe(action, evidence)
            self._set(learner=learner)
            return update
        except ContradictionError as e:
            message = str(e)
        self._emit(ev.ContradictionFound(self.state.iteration, action, message))
        repeated, seconds = bool(self._again), None
        if repeated:
            kept = self._again.pop(0).answer
        else:
            keep = self._checked("confirm_contradiction()", self.teacher.confirm_contradiction(message))
            while isinstance(keep, Undo) and self._nothing_to_take_back():
                keep = self._checked("confirm_contradiction()", self.teacher.confirm_contradiction(message))
            if isinstance(keep, (Undo, Quit)):
                return keep
            kept, seconds = isinstance(keep, Yes), keep.seconds
        self._given("contradiction", kept, message)  # so that taking it back undoes this iteration only
        self._emit(ev.AnswerGiven(self.state.iteration, "contradiction", action, kept, self.teacher.kind,
                                  None, repeated, seconds))
        if not kept:
            # Taking the new evidence back: the answer that caused it goes too (a demonstration is
            # simply shown again).
            self._take_back = 2 if evidence.cause in ("label", "feature") else 1
            return Undo()
        resolved = self.policy.resolve(self.state.learner, action, evidence, message)
        self._set(learner=resolved.learner)
        self._emit_update(resolved.update, contradiction=resolved.note)
        size = resolved.update.size_after
        return Update(action, evidence.cause, size, size)

    def _emit_update(self, update: Update, contradiction: str | None = None) -> None:
        self._emit(ev.model_updated(self.state.iteration, update, self.state.learner, contradiction))

    # -- undo ------------------------------------------------------------------------------------
    def _undo(self) -> None:
        """Take back the last answer: go back to the start of its iteration and give that iteration's
        earlier answers again (option ``undo: iteration``, altl 0.1's rule: take back the whole
        iteration)."""
        drop, self._take_back = self._take_back, 1
        saved, given = undo_target(self._saved, self.state)
        if saved.rng is not None:
            self.rng.bit_generator.state = saved.rng
        took_back = taken_back(given, drop)
        if self.options.undo == "last-answer":
            self._again = list(given[:-drop]) if len(given) > drop else []
        # The state keeps its iteration's answers: the next undo in a row takes the one before back.
        self.state = replace(saved, rng=None)
        self._emit(ev.Undone(self.state.iteration + 1, self.teacher.kind, took_back))

    def _take_undo(self) -> bool:
        """Take the last answer back, unless ``max_undos`` is used up (by undos that took nothing back:
        then nothing is); whether the session stops there."""
        if self.undos >= self.options.max_undos:
            return True
        self._undo()
        return self._undos_used_up()

    def _nothing_to_take_back(self) -> bool:
        """Whether an undo the teacher asks for now would take nothing back, and so is to be ignored
        (option ``empty_undo: ignored``: the question is asked again, and the record says ``empty-undo``;
        ``recorded``, altl's earlier rule, records an undo and starts the iteration again). It counts towards
        ``max_undos`` all the same, so that a teacher that only undoes still comes to an end."""
        if self.options.empty_undo != "ignored" or self._take_back != 1:
            return False
        if taken_back(undo_target(list(self._saved), self.state)[1], 1) is not None:
            return False
        self._emit(ev.NothingTakenBack(self.state.iteration, self.teacher.kind))
        return not self._undos_used_up()

    def _undos_used_up(self) -> bool:
        """Count an undo just taken; whether it was the last that ``max_undos`` allows. An undo goes back
        to an earlier iteration, so a teacher that undoes without end never reaches ``max_iterations``."""
        self.undos += 1
        return self.undos >= self.options.max_undos
