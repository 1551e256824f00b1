"""Per-action models, pairing objects with actions, and the candidate queries (design §3).

The learner is a value: every update returns a new ``Learner``, so undo is keeping the old one and
replay is feeding the same answers to a fresh one.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from altl.core.domain import Criteria, Domain, SceneObject, Task
from altl.core.options import Options
from altl.errors import ContradictionError
from altl.learning.location import LocationModel
from altl.learning.queries import Candidate, feature_gain, label_gain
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
    cause: str  # demonstration | label | feature | location | execution
    size_before: int
    size_after: int


@dataclass(frozen=True)
class Evidence:
    """One thing learned about an action's criteria: what it was and what the teacher said."""

    cause: str  # demonstration | label | feature | execution
    answer: bool
    obj: SceneObject | None = None
    attribute: int | None = None

    def apply(self, space: VersionSpace) -> VersionSpace:
        if self.attribute is not None:
            return space.with_feature(self.attribute, self.answer)
        return space.with_positive(self.obj) if self.answer else space.with_negative(self.obj)


@dataclass(frozen=True, eq=False)
class Learner:
    """The task model being learned: one version space and one location model per action.

    ``evidence`` keeps, per action, everything its version space was built from, so that a
    contradiction can be recovered from by rebuilding (see ``altl.learning.recovery``).
    """

    domain: Domain
    spaces: tuple[VersionSpace, ...]
    locations: tuple[LocationModel, ...]
    options: Options
    evidence: tuple[tuple[Evidence, ...], ...] = ()

    @classmethod
    def start(cls, task: Task, options: Options) -> Learner:
        cards = tuple(len(v) for _, v in task.domain.attributes)
        spaces = tuple(VersionSpace(cards, options.allow_empty) for _ in task.actions)
        locs = tuple(LocationModel.empty(options.location_prior_std) for _ in task.actions)
        return cls(task.domain, spaces, locs, options, tuple(() for _ in task.actions))

    # -- sizes -----------------------------------------------------------------------------------
    @property
    def n_actions(self) -> int:
        return len(self.spaces)

    @property
    def total_size(self) -> int:
        """|V|: the sum of the actions' version-space sizes."""
        return sum(v.size for v in self.spaces)

    @property
    def converged(self) -> bool:
        return all(v.size == 1 for v in self.spaces)

    @property
    def needs_demonstration(self) -> bool:
        """Some action has no positive example yet: without one there is no committee to ask."""
        return not all(v.has_positive for v in self.spaces)

    def bound_bits(self) -> float:
        """Σ log2 |V_i|: the information still missing, in bits."""
        return float(sum(np.log2(v.size) for v in self.spaces))

    # -- votes and pairing -----------------------------------------------------------------------
    def vote_matrix(self, scene: Sequence[SceneObject]) -> np.ndarray:
        """``pos_vote_prob_i(o)`` as an (actions × objects) array."""
        rows = [v.positive_votes(scene) / v.size for v in self.spaces]
        return np.array(rows, dtype=float).reshape(self.n_actions, len(scene))

    def pairing(self, scene: Sequence[SceneObject]) -> Pairing:
        """Maximum-total pairing, one-to-one when there are at least as many objects as actions.

        With fewer objects than actions each action takes its own best object (objects are reused,
        as the paper assumes several copies exist).
        """
        probs = self.vote_matrix(scene)
        if len(scene) == 0:
            return Pairing((None,) * self.n_actions, (0.0,) * self.n_actions, 0.0)
        if len(scene) >= self.n_actions:
            from scipy.optimize import linear_sum_assignment  # scipy.optimize costs ~0.6 s to import

            rows, cols = linear_sum_assignment(probs, maximize=True)
            chosen = dict(zip(rows.tolist(), cols.tolist(), strict=True))
        else:
            chosen = {i: int(np.argmax(probs[i])) for i in range(self.n_actions)}
        ids = tuple(scene[chosen[i]].id for i in range(self.n_actions))
        ps = tuple(float(probs[i, chosen[i]]) for i in range(self.n_actions))
        return Pairing(ids, ps, float(np.mean(ps)))

    def best_object(self, action: int, scene: Sequence[SceneObject]) -> tuple[SceneObject, float]:
        """The object most likely to meet the action's criteria (ties: lowest id)."""
        order = sorted(range(len(scene)), key=lambda k: (scene[k].id is None, scene[k].id))
        probs = self.spaces[action].positive_votes([scene[k] for k in order]) / self.spaces[action].size
        k = int(np.argmax(probs))  # argmax returns the first maximum: the lowest id
        return scene[order[k]], float(probs[k])

    # -- candidate queries ------------------------------------------------------------------------
    def candidates(self, scene: Sequence[SceneObject]) -> list[Candidate]:
        """Every label and feature query with positive gain, over actions with |V_i| > 1.

        Label queries: one per (action, scene object). Feature queries: one per (action, attribute)
        with ``0 < j(f) < |V_i|``, phrased about the object with the highest positive-vote
        probability among those that carry the action's value of that attribute.
        """
        out: list[Candidate] = []
        for i, space in enumerate(self.spaces):
            if space.size <= 1 or not space.has_positive:
                continue
            votes = space.positive_votes(scene)
            for k, g in enumerate(label_gain(votes, space.size)):
                if g > 0:
                    out.append(Candidate("label", i, float(g), object_id=scene[k].id))
            counts = space.feature_counts()
            for a, g in enumerate(feature_gain(counts, space.size)):
                if g > 0:
                    value = space.anchor[a]
                    obj = self._phrase_object(votes, scene, a, value)
                    out.append(Candidate("feature", i, float(g), obj, attribute=a, value=value))
        return out

    @staticmethod
    def _phrase_object(
        votes: np.ndarray, scene: Sequence[SceneObject], attribute: int, value: int
    ) -> int | None:
        carriers = [k for k, o in enumerate(scene) if o.codes[attribute] == value]
        if not carriers:
            return None
        carriers.sort(key=lambda k: (-votes[k], scene[k].id if scene[k].id is not None else 0))
        return scene[carriers[0]].id

    # -- updates ---------------------------------------------------------------------------------
    def observe(self, action: int, evidence: Evidence) -> tuple[Learner, Update]:
        """Apply one piece of criteria evidence; ``ContradictionError`` if it would empty V_i."""
        before = self.spaces[action]
        try:
            space = evidence.apply(before)
        except ContradictionError as e:
            raise ContradictionError(f"action {action + 1}: {e}", action=action) from None
        return self._replaced(action, space, evidence), Update(
            action, evidence.cause, before.size, space.size
        )

    def _replaced(self, action: int, space: VersionSpace, evidence: Evidence) -> Learner:
        spaces = self.spaces[:action] + (space,) + self.spaces[action + 1 :]
        ev = self.evidence[:action] + ((*self.evidence[action], evidence),) + self.evidence[action + 1 :]
        return replace(self, spaces=spaces, evidence=ev)

    def observe_location(self, action: int, point: tuple[float, float], cause: str) -> tuple[Learner, Update]:
        """A settled point the teacher accepted (demonstration, or "yes" to "can it go here?")."""
        locs = list(self.locations)
        # Only an answer can be a teacher's mistake: demonstrations are never down-weighted.
        locs[action] = locs[action].with_point(point, trusted=cause == "demonstration")
        size = self.spaces[action].size
        return replace(self, locations=tuple(locs)), Update(action, cause, size, size)

    # -- reading ---------------------------------------------------------------------------------
    def learned_criteria(self, action: int) -> Criteria | None:
        """The action's criteria when one hypothesis is left, else ``None``."""
        space = self.spaces[action]
        return space.hypotheses()[0] if space.size == 1 else None
