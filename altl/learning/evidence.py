"""What the learner is told, one piece at a time, and what each piece changed.

Demonstrations, executed objects and the usable-scene promise are hard evidence (they keep only the
hypotheses that fit them); label and feature answers are soft under an assumed teacher error.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from altl.core.domain import SceneObject
from altl.errors import AltlError
from altl.learning.version_space import VersionSpace


@dataclass(frozen=True)
class Pairing:
    """Objects paired with actions by maximum total positive-vote probability.

    Attributes:
        object_ids: the object paired with each action (execution order).
        probabilities: ``pos_vote_prob_i`` of each pair.
        confidence: their mean over actions.
    """

    object_ids: tuple[int | None, ...]
    probabilities: tuple[float, ...]
    confidence: float


@dataclass(frozen=True)
class Update:
    """One change to an action's models, as recorded in ``/altl/update``."""

    action: int
    cause: str  # demonstration | label | feature | location | execution | scene
    size_before: int
    size_after: int


@dataclass(frozen=True)
class Evidence:
    """One thing learned about an action's criteria: what it was and what the teacher said."""

    cause: str  # demonstration | label | feature | execution | scene
    answer: bool
    obj: SceneObject | None = None
    attribute: int | None = None
    scene: tuple[SceneObject, ...] = ()

    @classmethod
    def usable_scene(cls, scene: Sequence[SceneObject]) -> Evidence:
        """The promise that some object of ``scene`` meets the action's criteria (``solvable_scenes``)."""
        return cls("scene", True, scene=tuple(scene))

    def apply(self, space: VersionSpace) -> VersionSpace:
        """The space after this evidence: answers to queries are soft under assumed teacher error,
        demonstrations and executions are hard (they keep only the hypotheses that fit)."""
        if self.attribute is not None:
            return space.with_feature(self.attribute, self.answer)
        if self.cause == "scene":
            return space.with_scene(self.scene)
        if self.obj is None:
            raise AltlError(f"{self.cause} evidence names no object")
        if self.cause == "label":
            return space.with_label(self.obj, self.answer)
        if self.cause == "demonstration":
            return space.with_demonstration(self.obj)
        return space.with_positive(self.obj) if self.answer else space.with_negative(self.obj)


def evidence_words(pieces: Sequence[Evidence]) -> str:
    """Pieces of one action's evidence, counted by kind in words: ``the earlier demonstration, 3 earlier
    answers and the objects used in 9 earlier executions``. An answer is a label or feature answer
    about the action; an execution that used an object for it (``update_threshold``) is counted apart,
    and so is the usable-scene promise. ``the earlier evidence`` when there is none."""
    demos = sum(e.cause == "demonstration" for e in pieces)
    answers = sum(e.cause in ("label", "feature") for e in pieces)
    executions = sum(e.cause == "execution" for e in pieces)
    parts = []
    if demos:
        parts.append("the earlier demonstration" if demos == 1 else f"the {demos} earlier demonstrations")
    if answers:
        parts.append("an earlier answer" if answers == 1 else f"{answers} earlier answers")
    if executions:
        parts.append("the object used in an earlier execution" if executions == 1
                     else f"the objects used in {executions} earlier executions")
    if any(e.cause == "scene" for e in pieces):
        parts.append("the promise that some object on the table can be used")
    if not parts:
        return "the earlier evidence"
    return parts[0] if len(parts) == 1 else f"{', '.join(parts[:-1])} and {parts[-1]}"
