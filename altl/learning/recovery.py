"""What the learner does when an answer contradicts the earlier ones: one policy object per rule.

The rules, chosen by name (``--recovery``):

* ``none``: keep the version space as it was and go on (the contradicting answer is ignored).
* ``rebuild``: rebuild the action's version space from its evidence. Demonstrations are trusted
  most; between answers that conflict, the newer one wins (the teacher corrected themself).
* ``verify``: ``rebuild``, and before stopping ask for a demonstration to check what was learned,
  again while the last check found a contradiction (at most ``MAX_VERIFY_DEMOS``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Protocol

from altl.errors import ContradictionError, InputError
from altl.learning.learner import Evidence, Learner, Update
from altl.learning.version_space import VersionSpace

MAX_VERIFY_DEMOS = 3  # verification demonstrations a ``verify`` session may ask for


@dataclass(frozen=True)
class Resolution:
    """What a policy made of a contradiction.

    Attributes:
        learner: the learner to go on with.
        update: the change to the action's version space (sizes before and after).
        note: the contradiction as the record states it (the error, and what was done about it).
    """

    learner: Learner
    update: Update
    note: str


class RecoveryPolicy(Protocol):
    """One recovery rule."""

    name: str

    def resolve(self, learner: Learner, action: int, evidence: Evidence, message: str) -> Resolution:
        """Deal with ``evidence`` for ``action``, which contradicts ``learner`` (``message`` says how)."""
        ...

    def wants_check(self, checks_done: int, last_check_found: bool) -> bool:
        """Whether to ask for a checking demonstration instead of stopping, after ``checks_done``
        of them (``last_check_found``: the latest one raised a contradiction)."""
        ...


def rebuild(learner: Learner, action: int, evidence: Evidence, newer_demo_wins: bool = True
            ) -> tuple[Learner, Update, list[Evidence]]:
    """Rebuild V_action from its evidence plus ``evidence``; return the learner, the update and
    what was dropped (oldest first).

    The demonstrations are applied first, in order; then the answers from the newest (``evidence``)
    back to the oldest, each skipped when it would empty the space. So demonstrations are trusted
    most, and of two answers that conflict the newer one stays. When ``evidence`` is a demonstration
    that conflicts with an earlier one, it is applied first when ``newer_demo_wins`` (the teacher who
    keeps it means it), else it is the one skipped (the rule before the ``demo_conflict`` option).
    """
    before = learner.spaces[action]
    history = (*learner.evidence[action], evidence)
    demos = [e for e in history if e.cause == "demonstration"]
    answers = [e for e in history if e.cause != "demonstration"]
    space, dropped = _applied(before.restarted(), [*demos, *reversed(answers)])
    if newer_demo_wins and any(e is evidence for e in dropped) and evidence.cause == "demonstration":
        space, dropped = _applied(before.restarted(), [evidence, *demos[:-1], *reversed(answers)])
    kept = tuple(e for e in history if not any(e is d for d in dropped))
    dropped_in_order = [e for e in history if any(e is d for d in dropped)]
    spaces = learner.spaces[:action] + (space,) + learner.spaces[action + 1 :]
    evidence_by_action = learner.evidence[:action] + (kept,) + learner.evidence[action + 1 :]
    rebuilt = replace(learner, spaces=spaces, evidence=evidence_by_action)
    return rebuilt, Update(action, evidence.cause, before.size, space.size), dropped_in_order


def _applied(space: VersionSpace, evidence: list[Evidence]) -> tuple[VersionSpace, list[Evidence]]:
    """``space`` after each of ``evidence`` in turn, skipping each that would empty it; and those skipped."""
    dropped: list[Evidence] = []
    for e in evidence:
        try:
            space = e.apply(space)
        except ContradictionError:  # any other error is a bug to report, not evidence to drop
            dropped.append(e)
    return space, dropped


def _counted(n: int, what: str) -> str:
    return f"{n} {what}{'s' if n > 1 else ''}"


def dropped_note(dropped: list[Evidence], evidence: Evidence) -> str:
    """What a rebuild dropped, in words: the new evidence, earlier demonstrations, earlier label and
    feature answers, the objects of earlier executions, the usable-scene promise."""
    earlier = [e for e in dropped if e is not evidence]
    demos = sum(e.cause == "demonstration" for e in earlier)
    answers = sum(e.cause in ("label", "feature") for e in earlier)
    executions = sum(e.cause == "execution" for e in earlier)
    parts = [_counted(n, what) for n, what in ((demos, "earlier demonstration"), (answers, "earlier answer")) if n]
    if executions:
        parts.append(f"the object{'s' if executions > 1 else ''} of {_counted(executions, 'earlier execution')}")
    if any(e.cause == "scene" for e in earlier):
        parts.append("the promise that some object on the table can be used")
    if any(e is evidence for e in dropped):
        parts.insert(0, "the new answer, which conflicts with the demonstrations")
    return f"rebuilt, dropping {' and '.join(parts)}" if parts else "rebuilt, dropping nothing"


@dataclass(frozen=True)
class NoRecovery:
    """``none``: the contradicting answer changes nothing."""

    demo_conflict: str = "newer"  # unused: nothing is rebuilt
    name = "none"

    def resolve(self, learner: Learner, action: int, evidence: Evidence, message: str) -> Resolution:
        size = learner.spaces[action].size
        return Resolution(learner, Update(action, evidence.cause, size, size), message)

    def wants_check(self, checks_done: int, last_check_found: bool) -> bool:
        return False


@dataclass(frozen=True)
class Rebuild:
    """``rebuild``: see ``rebuild``. ``demo_conflict`` is the option of that name: ``newer`` (a new
    demonstration wins over an earlier one it conflicts with, and the note says what was dropped) or
    ``older`` (the rule and note of sessions recorded before the option)."""

    demo_conflict: str = "newer"
    name = "rebuild"

    def resolve(self, learner: Learner, action: int, evidence: Evidence, message: str) -> Resolution:
        newer = self.demo_conflict == "newer"
        rebuilt, update, dropped = rebuild(learner, action, evidence, newer_demo_wins=newer)
        note = dropped_note(dropped, evidence) if newer else f"rebuilt, dropping {len(dropped)} earlier answer(s)"
        return Resolution(rebuilt, update, f"{message}; {note}")

    def wants_check(self, checks_done: int, last_check_found: bool) -> bool:
        return False


class Verify(Rebuild):
    """``verify``: ``rebuild``, then checking demonstrations before the learner stops."""

    name = "verify"

    def wants_check(self, checks_done: int, last_check_found: bool) -> bool:
        if checks_done >= MAX_VERIFY_DEMOS:
            return False
        return checks_done == 0 or last_check_found


POLICIES: dict[str, Callable[[str], RecoveryPolicy]] = {p.name: p for p in (Rebuild, Verify, NoRecovery)}
RECOVERY_RULES = tuple(POLICIES)


def get_policy(name: str, demo_conflict: str = "newer") -> RecoveryPolicy:
    """The recovery policy called ``name`` (``demo_conflict``: that option); an ``InputError`` listing the
    known ones otherwise."""
    try:
        return POLICIES[name](demo_conflict)
    except KeyError:
        raise InputError(f"unknown rule {name!r} ({', '.join(RECOVERY_RULES)})", field="recovery") from None
