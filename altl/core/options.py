"""The learner's and teacher's settings, their defaults, and how they are overridden."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass, fields, replace
from typing import Any

from altl.errors import InputError


@dataclass(frozen=True)
class Options:
    """Every threshold of design §3–§4. A task file's ``options:`` and the command line override them.

    Attributes:
        confidence_threshold: θ_conf; below it the learner asks for a demonstration.
        max_demo_queries: how many demonstration queries the learner may make in a session.
        update_threshold: an executed (not queried) action updates its criteria with the object it
            used only when that object's positive-vote probability reaches this.
        distance_threshold: θ_dist, the largest Mahalanobis radius of a location query point.
        accept_radius: r_accept, the simulated teacher accepts a settled point within this
            Mahalanobis distance of the ground-truth expectation.
        allow_empty: admit the empty conjunction ("anything goes") as a hypothesis.
        location_prior_std: the floor of the location model, in cm (x, z): added as a diagonal
            covariance to the sample covariance, since two demonstrations give a singular one.
        scene_objects: objects in a random scene; 0 means one per action.
        max_iterations: a safety cap on iterations in one session.
        passive_max_demos: demonstrations the ``passive`` strategy asks for at most (positive
            examples alone cannot tell ``{red}`` from ``{red, circle}``, so it rarely converges).
    """

    confidence_threshold: float = 0.7
    max_demo_queries: int = 1
    update_threshold: float = 1.0
    distance_threshold: float = 3.0
    accept_radius: float = 2.0
    allow_empty: bool = False
    location_prior_std: tuple[float, float] = (1.0, 0.5)
    scene_objects: int = 0
    max_iterations: int = 200
    passive_max_demos: int = 10

    # -- the noise-aware, prior-aware criteria posterior ----------------------------------------
    # teacher_error: ε, the probability the learner assumes that the teacher answers a label or
    #     feature query wrongly (0 ≤ ε < 0.5). 0 trusts every answer: the paper's learner, whose
    #     answers delete hypotheses; with ε > 0 an answer multiplies the weight of each hypothesis
    #     it agrees with by 1 − ε and of each it contradicts by ε.
    # stop_confidence: with ε > 0, the learner is done when the probability that every action's
    #     most probable criteria are right (the product over actions) reaches this. With ε = 0 it
    #     is done only when every version space has one hypothesis left, as in the paper.
    # criteria_prior: "uniform" (the paper's: every hypothesis equally likely) or "sparse"
    #     (hypotheses that constrain fewer attributes are more likely).
    # prior_mean_attributes: μ, how many attributes the sparse prior expects a criterion to
    #     constrain; each of m attributes is then constrained with probability min(1/2, μ/m).
    teacher_error: float = 0.0
    stop_confidence: float = 0.97
    criteria_prior: str = "uniform"
    prior_mean_attributes: float = 2.0

    def __post_init__(self) -> None:
        checks = {
            "confidence_threshold": 0.0 <= self.confidence_threshold <= 1.0,
            "max_demo_queries": self.max_demo_queries >= 0,
            "update_threshold": 0.0 <= self.update_threshold <= 1.0,
            "distance_threshold": self.distance_threshold > 0,
            "accept_radius": self.accept_radius > 0,
            "location_prior_std": len(self.location_prior_std) == 2
            and all(s > 0 for s in self.location_prior_std),
            "scene_objects": self.scene_objects >= 0,
            "max_iterations": self.max_iterations >= 1,
            "passive_max_demos": self.passive_max_demos >= 0,
        }
        checks.update(self._posterior_checks())
        for name, ok in checks.items():
            if not ok:
                raise InputError(f"invalid value {getattr(self, name)!r}", field=f"options.{name}")

    def _posterior_checks(self) -> dict[str, bool]:
        return {
            "teacher_error": 0.0 <= self.teacher_error < 0.5,
            "stop_confidence": 0.0 < self.stop_confidence <= 1.0,
            "criteria_prior": self.criteria_prior in ("uniform", "sparse"),
            "prior_mean_attributes": self.prior_mean_attributes > 0,
        }

    def with_overrides(self, overrides: Mapping[str, object]) -> Options:
        """A copy with ``overrides`` applied; unknown names and wrong types are ``InputError``s."""
        known = {f.name: f for f in fields(self)}
        clean: dict[str, object] = {}
        for name, value in overrides.items():
            if name not in known:
                raise InputError(
                    f"unknown option (known: {', '.join(sorted(known))})", field=f"options.{name}"
                )
            clean[name] = _coerce(name, getattr(self, name), value)
        return replace(self, **clean)

    def to_dict(self) -> dict[str, object]:
        d = asdict(self)
        d["location_prior_std"] = list(self.location_prior_std)
        return d


def _coerce(name: str, default: object, value: object) -> object:
    where = f"options.{name}"
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise InputError(f"expected true or false, got {value!r}", field=where)
        return value
    if isinstance(default, int):
        if isinstance(value, bool) or not isinstance(value, int):
            raise InputError(f"expected a whole number, got {value!r}", field=where)
        return value
    if isinstance(default, float):
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise InputError(f"expected a number, got {value!r}", field=where)
        return float(value)
    if isinstance(default, tuple):
        if not isinstance(value, list | tuple) or len(value) != len(default):
            raise InputError(f"expected a list of {len(default)} numbers, got {value!r}", field=where)
        if any(isinstance(v, bool) or not isinstance(v, int | float) for v in value):
            raise InputError(f"expected numbers, got {value!r}", field=where)
        return tuple(float(v) for v in value)
    return value


def task_options(task: Any, overrides: Mapping[str, object] | None = None) -> Options:
    """The defaults, then the task file's ``options:``, then ``overrides`` (the command line)."""
    return Options().with_overrides(task.options).with_overrides(overrides or {})
