"""The learner's and teacher's settings, their defaults and ranges, and how they are overridden."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Annotated, Any, Literal

from pydantic import Field, Strict, TypeAdapter, ValidationError
from pydantic.dataclasses import dataclass

from altl.core.validation import Count, Number, Positive, field_name, known, problem, within
from altl.errors import InputError

if TYPE_CHECKING:
    from altl.core.domain import Task

Fraction = Annotated[Number, within(0, 1)]
# cm, or (the radii) standard deviations: past 100 the maths overflows or the table is left
Std = Annotated[Number, within(0, 100, above=True)]
# The location floor, cm: added to a sample covariance that two demonstrations leave singular, so a
# floor far below a millimetre is lost in rounding next to points metres apart (Cholesky then fails).
# From 0.01 cm it stays at least 10^5 times what rounding loses on the 1,000 cm table.
PriorStd = Annotated[Number, within(0.01, 100)]
# What a session file that does not record an option was made with: the behaviour of the altl
# version before the option existed (an option not listed here had its default's behaviour).
LEGACY_VALUES: dict[str, object] = {"location_query": "ray", "rest_rule": "every-step", "demo_rule": "any",
                                    "location_questions": "always", "undo": "iteration", "demo_conflict": "older",
                                    "sparse_at_half": "uniform", "soft_rounding": "unguarded",
                                    "empty_undo": "recorded"}


@dataclass(frozen=True)
class Options:
    """Every threshold of the learner and the simulated teacher (lengths in cm); a task file's ``options:``
    and then the command line override them, within the ranges their types state. What each one means is
    the table of docs/options.md."""

    confidence_threshold: Fraction = 0.7
    max_demo_queries: Count = 1
    update_threshold: Fraction = 1.0
    distance_threshold: Std = 3.0
    accept_radius: Std = 2.0
    allow_empty: Annotated[bool, Strict()] = False
    location_prior_std: tuple[PriorStd, PriorStd] = (1.0, 0.5)
    scene_objects: Count = 0
    max_iterations: Annotated[Count, Field(ge=1)] = 200
    max_undos: Annotated[Count, Field(ge=1)] = 1000
    passive_max_demos: Count = 10
    teacher_error: Annotated[Number, within(0, 0.5, below=True)] = 0.0
    stop_confidence: Annotated[Number, within(0, 1, above=True)] = 0.965
    soft_rounding: Literal["guarded", "unguarded"] = "guarded"
    criteria_prior: Literal["uniform", "sparse"] = "uniform"
    prior_mean_attributes: Positive = 2.0
    sparse_at_half: Literal["likelihood", "uniform"] = "likelihood"
    solvable_scenes: Annotated[bool, Strict()] = False
    location_query: Literal["exact", "ray"] = "exact"
    location_questions: Literal["informative", "always"] = "informative"
    undo: Literal["last-answer", "iteration"] = "last-answer"
    empty_undo: Literal["ignored", "recorded"] = "ignored"
    rest_rule: Literal["windowed", "every-step"] = "windowed"
    demo_rule: Literal["stable", "any"] = "stable"
    demo_objects: Literal["keep", "redraw"] = "keep"
    demo_conflict: Literal["newer", "older"] = "newer"

    def with_overrides(self, overrides: Mapping[str, object]) -> Options:
        """A copy with ``overrides`` applied; an unknown name or a bad value is an ``InputError``."""
        try:
            return parse_options({**self.to_dict(), **overrides})
        except ValidationError as e:
            found = problem(e.errors()[0])
            raise InputError(found.message, field=field_name(("options", *found.loc))) from None

    def to_dict(self) -> dict[str, Any]:
        """The options as JSON data (``location_prior_std`` a list)."""
        return _ADAPTER.dump_python(self, mode="json")


_ADAPTER = TypeAdapter(Options)


def parse_options(values: Mapping[str, object]) -> Options:
    """The defaults with ``values`` applied; pydantic's ``ValidationError`` says what is wrong where."""
    return _ADAPTER.validate_python(known(Options.__dataclass_fields__, dict(values), "option"))


def recorded_options(values: Mapping[str, object]) -> Options:
    """The options a session file records; those it does not record take their ``LEGACY_VALUES``."""
    return Options().with_overrides({**{k: v for k, v in LEGACY_VALUES.items() if k not in values}, **values})


def task_options(task: Task, overrides: Mapping[str, object] | None = None) -> Options:
    """The defaults, then the task file's ``options:``, then ``overrides`` (the command line)."""
    return Options().with_overrides(task.options).with_overrides(overrides or {})


def require_learnable(task: Task, options: Options) -> None:
    """``InputError`` when an action's criteria are empty and ``options`` do not admit the empty
    conjunction: the learner could never learn that action (a task file is checked as it loads, so
    this is an override turning ``allow_empty`` off). ``SessionConfig`` checks it of every session."""
    if not options.allow_empty:
        for i, action in enumerate(task.actions):
            if not action.criteria.as_mapping(task.domain):
                raise InputError("empty criteria accept any object, which the learner can learn only with "
                                 "allow_empty true; the options given turn it off", field=f"actions[{i}].criteria",
                                 where=str(task.source) if task.source else None)
