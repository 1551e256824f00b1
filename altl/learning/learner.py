"""Per-action models, pairing objects with actions, and the candidate queries.

The learner is a value: every update returns a new ``Learner``, so undo is keeping the old one and
replay is feeding the same answers to a fresh one.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import partial

import numpy as np

from altl.core.domain import Criteria, Domain, SceneObject, Task
from altl.core.evolve import evolve
from altl.core.options import Options
from altl.errors import ContradictionError
from altl.learning.assignment import max_assignment
from altl.learning.evidence import Evidence, Pairing, Update, evidence_words
from altl.learning.location import LocationModel
from altl.learning.posterior import RankedHypotheses, map_hypothesis, map_probability, ranked
from altl.learning.priors import CriteriaPrior
from altl.learning.queries import Candidate, answer_information
from altl.learning.rounding import gain_floor
from altl.learning.version_space import VersionSpace

__all__ = ["Evidence", "Learner", "Pairing", "Update"]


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
        prior = CriteriaPrior.named(options.criteria_prior, options.prior_mean_attributes, len(cards),
                                    likelihood_at_half=options.sparse_at_half == "likelihood")
        spaces = tuple(
            VersionSpace(cards, options.allow_empty, teacher_error=options.teacher_error, prior=prior)
            for _ in task.actions
        )
        # A teacher who may err may also accept a point wrongly: far accepted points then weigh less
        # (beyond θ_dist, the farthest a query point is asked, so that no asked point is judged).
        robust = options.distance_threshold if options.teacher_error > 0 else None
        locs = tuple(LocationModel.empty(options.location_prior_std, outlier_radius=robust) for _ in task.actions)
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
        """Every version space has one hypothesis left."""
        return all(v.size == 1 for v in self.spaces)

    @property
    def done(self) -> bool:
        """Nothing more to learn about the criteria.

        Trusting the teacher (ε = 0): every |V_i| = 1, whatever the prior. Under assumed noise:
        the task confidence has reached ``stop_confidence``.
        """
        if self.options.teacher_error == 0:
            return self.converged
        return not self.needs_demonstration and self.confidence() >= self.options.stop_confidence

    @property
    def needs_demonstration(self) -> bool:
        """Some action has no positive example yet: without one there is no committee to ask."""
        return not all(v.has_positive for v in self.spaces)

    def bound_bits(self) -> float:
        """Σ log2 |V_i|: the information still missing, in bits."""
        return float(sum(np.log2(v.size) for v in self.spaces))

    # -- votes and pairing -----------------------------------------------------------------------
    def vote_matrix(self, scene: Sequence[SceneObject]) -> np.ndarray:
        """``pos_vote_prob_i(o)``, the posterior probability that ``o`` meets action i's criteria,
        as an (actions × objects) array."""
        return np.array(self._vote_rows(scene), dtype=float).reshape(self.n_actions, len(scene))

    def _vote_rows(self, scene: Sequence[SceneObject]) -> list[tuple[float, ...]]:
        """``vote_matrix``'s rows as tuples, each kept with its space (one space changes per answer)."""
        key = ("vote rows", *(o.codes for o in scene))
        return [v.memo(key, partial(_row_list, v, scene)) for v in self.spaces]

    def pairing(self, scene: Sequence[SceneObject]) -> Pairing:
        """Maximum-total pairing, one-to-one when there are at least as many objects as actions.

        With fewer objects than actions each action takes its own best object (objects are reused,
        as the paper assumes several copies exist).
        """
        if len(scene) == 0:
            return Pairing((None,) * self.n_actions, (0.0,) * self.n_actions, 0.0)
        # The cached rows, not a fresh (actions × objects) array every iteration: the pairing only
        # reads single entries, and the assignment works on lists anyway.
        rows = self._vote_rows(scene)
        # scipy's assignment without its import; with too few objects, each action's first maximum.
        chosen = (max_assignment(rows) if len(scene) >= self.n_actions
                  else [row.index(max(row)) for row in rows])
        ids = tuple(scene[k].id for k in chosen)
        ps = tuple(row[k] for row, k in zip(rows, chosen, strict=True))
        # numpy's mean adds fewer than 8 numbers one after another (pairwise from 8 on): the same bits.
        mean = sum(ps) / len(ps) if len(ps) < 8 else float(np.mean(ps))
        return Pairing(ids, ps, mean)

    def best_object(self, action: int, scene: Sequence[SceneObject]) -> tuple[SceneObject, float]:
        """The object most likely to meet the action's criteria (ties: lowest id)."""
        space = self.spaces[action]
        key = ("best", *((o.id, o.codes) for o in scene))  # asked for every action of every execution
        k, p = space.memo(key, partial(self._best_index, space, scene))
        return scene[k], p

    @staticmethod
    def _best_index(space: VersionSpace, scene: Sequence[SceneObject]) -> tuple[int, float]:
        order = sorted(range(len(scene)), key=lambda k: (scene[k].id is None, scene[k].id))
        probs = space.vote_probabilities([scene[k] for k in order])
        k = int(np.argmax(probs))  # argmax returns the first maximum: the lowest id
        return order[k], float(probs[k])

    # -- candidate queries ------------------------------------------------------------------------
    def candidates(self, scene: Sequence[SceneObject]) -> list[Candidate]:
        """Every label and feature query whose answer is uncertain, over actions with |V_i| > 1.

        Label queries: one per (action, scene object) with ``0 < v+(o) < |V_i|``. Feature queries:
        one per (action, attribute) with ``0 < j(f) < |V_i|``, phrased about the object with the
        highest positive-vote probability among those that carry the action's value of that
        attribute. Whether an answer is uncertain is decided on the masks (every weight is
        positive), so rounding in the weighted sums cannot invent a query; the gain is the
        expected information of the answer under the posterior and the assumed teacher error.
        """
        out: list[Candidate] = []
        # An action's candidates depend on its space, the scene and ε only: between two iterations
        # usually one action's space changed, so the others' are kept with their spaces.
        key = ("candidates", self.options.teacher_error, gain_floor(self.options), *((o.id, o.codes) for o in scene))
        for i, space in enumerate(self.spaces):
            if space.size <= 1 or not space.has_positive or space.anchor is None:
                continue
            out += space.memo((i, key), partial(self._action_candidates, i, space, scene))
        return out

    def _action_candidates(self, i: int, space: VersionSpace, scene: Sequence[SceneObject]) -> tuple[Candidate, ...]:
        out: list[Candidate] = []
        eps, floor = self.options.teacher_error, gain_floor(self.options)
        size = space.size
        votes, probs = space.votes(scene)
        gains = answer_information(probs, eps)
        for k in np.flatnonzero((votes > 0) & (votes < size) & (gains > floor)).tolist():
            out.append(Candidate("label", i, float(gains[k]), object_id=scene[k].id))
        counts = space.feature_counts()
        gains = answer_information(space.feature_shares(), eps)
        anchor = space.anchor
        assert anchor is not None  # candidates() asks only actions with a positive example
        for a in np.flatnonzero((counts > 0) & (counts < size) & (gains > floor)).tolist():
            value = anchor[a]
            obj = self._phrase_object(probs, scene, a, value)
            out.append(Candidate("feature", i, float(gains[a]), obj, attribute=a, value=value))
        return tuple(out)

    @staticmethod
    def _phrase_object(
        probs: np.ndarray, scene: Sequence[SceneObject], attribute: int, value: int
    ) -> int | None:
        carriers = [k for k, o in enumerate(scene) if o.codes[attribute] == value]
        if not carriers:
            return None
        carriers.sort(key=lambda k: (-probs[k], scene[k].id if scene[k].id is not None else 0))
        return scene[carriers[0]].id

    # -- updates ---------------------------------------------------------------------------------
    def knows_scene(self, action: int) -> bool:
        """Whether the usable-scene promise is already part of the action's evidence."""
        return any(e.cause == "scene" for e in self.evidence[action])

    def with_scene(self, scene: Sequence[SceneObject]) -> tuple[Learner, list[Update]]:
        """Hard evidence that every action can use some object of ``scene`` (``solvable_scenes``).

        Applied to each action that has a positive example and not yet the promise; returns the
        learner and one update per action it was applied to. ``ContradictionError`` (with the action)
        when no hypothesis of an action left accepts any object of ``scene``.
        """
        learner, updates = self, []
        for i, space in enumerate(self.spaces):
            if space.has_positive and not self.knows_scene(i):
                learner, update = learner.observe(i, Evidence.usable_scene(scene))
                updates.append(update)
        return learner, updates

    def observe(self, action: int, evidence: Evidence) -> tuple[Learner, Update]:
        """Apply one piece of criteria evidence; ``ContradictionError`` if it would empty V_i."""
        before = self.spaces[action]
        try:
            space = evidence.apply(before)
        except ContradictionError:
            raise ContradictionError(f"action {action + 1}: {self._conflict(action, evidence)}",
                                     action=action) from None
        return self._replaced(action, space, evidence), Update(
            action, evidence.cause, before.size, space.size
        )

    def _conflict(self, action: int, evidence: Evidence) -> str:
        """What conflicts with what, in words: ``evidence`` against the action's earlier evidence."""
        d = self.domain
        thing = ""
        if evidence.obj is not None:
            thing = d.describe(evidence.obj) + (f" (object {evidence.obj.id})" if evidence.obj.id is not None else "")
        if evidence.attribute is not None:
            name = d.attributes[evidence.attribute][0]
            new = f"the answer that the {name} {'matters' if evidence.answer else 'does not matter'}"
        elif evidence.cause == "scene":
            new = "the promise that some object on the table can be used"
        elif evidence.cause == "demonstration":
            new = f"this demonstration's {thing}"
        elif evidence.cause == "label":
            new = f"the answer that the {thing} {'can' if evidence.answer else 'cannot'} be used"
        else:
            new = f"the {thing} {'used' if evidence.answer else 'refused'} in the execution"
        earlier = self.evidence[action] if self.evidence else ()
        fits = "them all" if len(earlier) > 1 else "both"  # the new piece and one earlier, or several
        return f"{new} conflicts with {evidence_words(earlier)}: no rule fits {fits}"

    def _replaced(self, action: int, space: VersionSpace, evidence: Evidence) -> Learner:
        spaces = self.spaces[:action] + (space,) + self.spaces[action + 1 :]
        ev = self.evidence[:action] + ((*self.evidence[action], evidence),) + self.evidence[action + 1 :]
        return evolve(self, spaces=spaces, evidence=ev)

    def observe_location(self, action: int, point: tuple[float, float], cause: str) -> tuple[Learner, Update]:
        """A settled point the teacher accepted (demonstration, or "yes" to "can it go here?")."""
        locs = list(self.locations)
        # Only an answer can be a teacher's mistake: demonstrations are never down-weighted.
        locs[action] = locs[action].with_point(point, trusted=cause == "demonstration")
        size = self.spaces[action].size
        return evolve(self, locations=tuple(locs)), Update(action, cause, size, size)

    # -- reading ---------------------------------------------------------------------------------
    def learned_criteria(self, action: int) -> Criteria | None:
        """The action's most probable criteria when they are the unique maximum, else ``None``.

        With the uniform prior and ε = 0 that is when one hypothesis is left.
        """
        return map_hypothesis(self.spaces[action])

    def map_probabilities(self) -> tuple[float, ...]:
        """Per action, the posterior probability of its most probable criteria (1/|V_i| when uniform)."""
        return tuple(map_probability(v) for v in self.spaces)

    def confidence(self) -> float:
        """The probability that every action's most probable criteria are right.

        The actions' criteria are independent, so this is the product of ``map_probabilities``.
        """
        return float(np.prod(self.map_probabilities()))

    def ranked_hypotheses(self, action: int, limit: int) -> RankedHypotheses:
        """The action's ``limit`` most probable hypotheses with their probabilities (update messages)."""
        return ranked(self.spaces[action], limit)


def _row_list(space: VersionSpace, scene: Sequence[SceneObject]) -> tuple[float, ...]:
    """``space``'s vote probabilities of ``scene`` as a tuple of floats (the same values)."""
    return tuple(space.vote_probabilities(scene).tolist())
