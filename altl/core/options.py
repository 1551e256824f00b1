"""The learner's and teacher's settings, their defaults and ranges, and how they are overridden."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Annotated, Any, Literal

from pydantic import AfterValidator, ConfigDict, Field, Strict, TypeAdapter, ValidationError
from pydantic.dataclasses import dataclass

from altl.core.validation import Number, Positive, field_name, problem
from altl.errors import InputError


def _fraction(value: float) -> float:
    if not 0.0 <= value <= 1.0:
        raise ValueError(f"must be between 0 and 1, got {value:g}")
    return value


def _error_rate(value: float) -> float:
    if not 0.0 <= value < 0.5:
        raise ValueError(f"must be at least 0 and below 0.5, got {value:g}")
    return value


def _positive_fraction(value: float) -> float:
    if not 0.0 < value <= 1.0:
        raise ValueError(f"must be above 0 and at most 1, got {value:g}")
    return value


Fraction = Annotated[Number, AfterValidator(_fraction)]

# What a session file that does not record an option was made with: the behaviour of the altl
# version before the option existed (an option not listed here had its default's behaviour).
LEGACY_VALUES: dict[str, object] = {"location_query": "ray", "rest_rule": "every-step", "demo_rule": "any"}
Count = Annotated[int, Strict(), Field(ge=0)]


@dataclass(frozen=True, config=ConfigDict(extra="forbid"))
class Options:
    """Every threshold of the learner and the simulated teacher. A task file's ``options:`` and the
    command line override them; the types above say each one's range.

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
        teacher_error: ε, the probability the learner assumes that the teacher answers a yes/no
            question wrongly (0 ≤ ε < 0.5). 0 trusts every answer: the paper's learner, whose answers
            delete hypotheses. With ε > 0 an answer multiplies the weight of each hypothesis it
            agrees with by 1 − ε and of each it contradicts by ε, and far accepted locations are
            down-weighted.
        stop_confidence: with ε > 0 the learner is done when the probability that every action's
            most probable criteria are right (the product over actions) reaches this. With ε = 0 it
            is done only when every version space has one hypothesis left, as in the paper.
        criteria_prior: ``uniform`` (the paper's: every hypothesis equally likely) or ``sparse``
            (hypotheses that constrain fewer attributes are more likely).
        prior_mean_attributes: μ, how many attributes the sparse prior expects a criterion to
            constrain; each of m attributes is then constrained with probability min(1/2, μ/m).
        location_query: how the "can it go here?" point is chosen: ``exact``, the maximiser of
            Eq. 2 over the disk of radius θ_dist (closed form), or ``ray``, the best point along a
            random ray (altl 0.1's rule, kept so that its sessions replay).
        rest_rule: when a placement on the table has come to rest: ``windowed``, everything calm on
            average over each window of 10 steps (poses read once a window), or ``every-step``,
            calm in each of 10 steps in a row (altl 0.1's rule, kept so that its sessions replay).
        demo_rule: which points drawn from E_i the simulated teacher releases a tile at: ``stable``,
            only where it is predicted to land flat on the stack inside the accepted region (then
            checked by the physics), or ``any``, every point (altl 0.1's rule: many tiles tip off).
    """

    confidence_threshold: Fraction = 0.7
    max_demo_queries: Count = 1
    update_threshold: Fraction = 1.0
    distance_threshold: Positive = 3.0
    accept_radius: Positive = 2.0
    allow_empty: Annotated[bool, Strict()] = False
    location_prior_std: tuple[Positive, Positive] = (1.0, 0.5)
    scene_objects: Count = 0
    max_iterations: Annotated[int, Strict(), Field(ge=1)] = 200
    passive_max_demos: Count = 10
    teacher_error: Annotated[Number, AfterValidator(_error_rate)] = 0.0
    stop_confidence: Annotated[Number, AfterValidator(_positive_fraction)] = 0.97
    criteria_prior: Literal["uniform", "sparse"] = "uniform"
    prior_mean_attributes: Positive = 2.0
    location_query: Literal["exact", "ray"] = "exact"
    rest_rule: Literal["windowed", "every-step"] = "windowed"
    demo_rule: Literal["stable", "any"] = "stable"

    def with_overrides(self, overrides: Mapping[str, object]) -> Options:
        """A copy with ``overrides`` applied; an unknown name or a bad value is an ``InputError``."""
        try:
            return parse_options({**self.to_dict(), **overrides})
        except ValidationError as e:
            found = problem(e.errors()[0], Options, "option")
            raise InputError(found.message, field=field_name(("options", *found.loc))) from None

    def to_dict(self) -> dict[str, Any]:
        """The options as JSON data (``location_prior_std`` a list)."""
        return _ADAPTER.dump_python(self, mode="json")


_ADAPTER = TypeAdapter(Options)


def parse_options(values: Mapping[str, object]) -> Options:
    """The defaults with ``values`` applied; pydantic's ``ValidationError`` says what is wrong where."""
    return _ADAPTER.validate_python(dict(values))


def recorded_options(values: Mapping[str, object]) -> Options:
    """The options a session file records; those it does not record take their ``LEGACY_VALUES``."""
    missing = {k: v for k, v in LEGACY_VALUES.items() if k not in values}
    return Options().with_overrides({**missing, **values})


def task_options(task: Any, overrides: Mapping[str, object] | None = None) -> Options:
    """The defaults, then the task file's ``options:``, then ``overrides`` (the command line)."""
    return Options().with_overrides(task.options).with_overrides(overrides or {})
