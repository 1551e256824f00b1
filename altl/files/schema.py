"""The domain and task formats as pydantic models, and the core ``Domain`` and ``Task`` built from them.

Every problem, of shape or of how the parts relate, is a pydantic error at the keys and list positions
leading to it, so that a reader can point at its line.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Annotated, Any

from pydantic import AfterValidator, BaseModel, BeforeValidator, Field, Strict, model_validator

from altl.core.domain import Action, Criteria, DemoStep, Domain, Expectation, SceneObject, Task, Tile
from altl.core.limits import MAX_ATTRIBUTES, MAX_SCENE_ID
from altl.core.options import parse_options
from altl.core.validation import Loc, Number, brief, fail, known, shown, within
from altl.errors import InputError
from altl.files.yamlnodes import WrittenFloat, WrittenInt


def _rule(test: Callable[[Any], object], message: str) -> AfterValidator:
    """A check that passes a value when ``test(value)`` holds, else says ``message`` (``{}``: the value)."""
    def check(value: Any) -> Any:
        if test(value):
            return value
        raise ValueError(message.format(shown(value)))
    return AfterValidator(check)


def _check(ok: object, loc: Loc, message: str, key: bool = False) -> None:
    if not ok:
        raise fail(loc, message, key)


def _among(value: str, allowed: Iterable[str], loc: Loc, what: str, key: bool = False) -> None:
    _check(value in allowed, loc, f"{brief(repr(value))} is not {what} ({', '.join(allowed)})", key)


_RESERVED = ("id", "object", "at")  # keys an object or a step has besides its attributes
# A number where text is meant is text, as it was written: an attribute value may be ``2``, ``1.50`` or ``1e3``.
Text = Annotated[str, BeforeValidator(lambda v: v.text if isinstance(v, WrittenInt | WrittenFloat) else
                                      str(v) if type(v) in (int, float) else v), Strict(),
                 _rule(str.strip, "must not be empty"),  # a control character would reach the terminal raw
                 _rule(lambda s: not re.search(r"[\x00-\x1f\x7f-\x9f]", s), "must not hold a control character "
                       "(a newline, a tab, an escape), got {}")]
Word = Annotated[Text, _rule(lambda s: not re.search(r"\s", s), "must be one word, got {}")]


def _colour(value: str | None) -> str | None:
    if isinstance(value, str) and re.fullmatch(r"#[0-9a-fA-F]{6}", value):
        return value
    unquoted = " in quotes (an unquoted # starts a YAML comment)" if value is None else ""
    raise ValueError(f'expected a colour like "#d62728"{unquoted}, got {shown(value)}')


Colour = Annotated[str | None, AfterValidator(_colour)]
Cm = Annotated[Number, within(-1000, 1000)]  # sizes past these would make the physics meaningless or abort it
Size = Annotated[Number, within(0.1, 100)]
Pair = tuple[Cm, Cm]


class Doc(BaseModel):
    """A mapping of exactly the keys its fields name."""

    @model_validator(mode="before")
    @classmethod
    def _known(cls, data: Any) -> Any:
        return known(cls.model_fields, data)


class TileDoc(Doc):
    width: Size
    thickness: Size


class TilesDoc(BaseModel, extra="allow"):
    """``by`` names the attribute whose value picks the geometry; every other key is one of its values."""

    by: Text
    __pydantic_extra__: dict[str, TileDoc] = Field(init=False)


class TableDoc(Doc):
    surface: Cm


class DomainDoc(Doc):
    name: Text
    attributes: Annotated[dict[Annotated[Word, _rule(lambda a: a not in _RESERVED, "'id', 'object' and 'at' are "
                                                     "reserved keys of objects, not attribute names")],
                               Annotated[list[Word], _rule(len, "an attribute needs at least one value")]],
                          _rule(len, "a domain needs at least one attribute"),
                          _rule(lambda a: len(a) <= MAX_ATTRIBUTES, f"at most {MAX_ATTRIBUTES} attributes are "
                                "supported (the learner holds a hypothesis as one bit per attribute)")]
    tiles: TilesDoc
    table: TableDoc
    colors: dict[str, Colour] = {}
    phrase: list[Text] = []


class ExpectationDoc(Doc):
    mean: Pair
    std: tuple[Annotated[Number, within(0.01, 100, above=True)], Annotated[Number, within(0.01, 100, above=True)]]


class ActionDoc(Doc):
    label: Text
    criteria: dict[str, Text]
    expectations: ExpectationDoc


def _no_point(value: object) -> None:
    raise ValueError("only a demonstration step has 'at': a scene's objects are parked by altl")


class ObjectDoc(BaseModel, extra="allow"):
    """An object: every attribute as a key, or ``object`` with the string form ("small red circle")."""

    object: Text | None = None
    __pydantic_extra__: dict[str, Text] = Field(init=False)


class StepDoc(ObjectDoc):
    at: Pair | None = None


class SceneObjectDoc(ObjectDoc):
    id: Annotated[int, Strict(), Field(gt=0), _rule(lambda i: i <= MAX_SCENE_ID, "must be at most 2^53 - 1 "
                  f"({MAX_SCENE_ID}, the largest whole number JSON readers hold exactly), got {{}}")]
    at: Annotated[None, BeforeValidator(_no_point)] = None


def _step(value: object) -> object:
    """A step written as the string form alone is ``{object: "small red circle"}``."""
    if not isinstance(value, str | dict):
        raise ValueError(f"expected an object in words or a mapping of its values, got {shown(value)}")
    return {"object": value} if isinstance(value, str) else value


class TaskBody(Doc):
    """A task but its ``domain``: a task file names the domain file, a session file inlines the domain."""

    name: Text
    domain: Any
    actions: Annotated[list[ActionDoc], _rule(len, "a task needs at least one action")]
    demonstrations: list[list[Annotated[StepDoc, BeforeValidator(_step)]]] = []
    scenes: dict[Annotated[Text, _rule(lambda n: n != "random", "'random' is reserved: --scene random draws a fresh "
                                      "scene")], Annotated[list[SceneObjectDoc], _rule(len, "a scene needs at least "
                                                                                        "one object")]] = {}
    options: Annotated[dict[str, Any], AfterValidator(lambda o: parse_options(o) and o)] = {}  # kept as written


class TaskDoc(TaskBody):
    domain: Text  # the domain file's path, relative to the task file


def build_domain(doc: DomainDoc) -> Domain:
    """The domain ``doc`` describes, after the checks that relate its parts."""
    names, by, tiles = list(doc.attributes), doc.tiles.by, doc.tiles.model_extra or {}
    for attr, values in doc.attributes.items():
        for i, value in enumerate(values):
            _check(value not in values[:i], ("attributes", attr, i), f"{brief(repr(value))} is listed twice")
    _among(by, names, ("tiles", "by"), "an attribute")
    _check("by" not in doc.attributes[by], ("tiles", "by"), f"{by} has the value 'by', which cannot be given a "
           "tile geometry: under tiles, 'by' names the attribute (rename the value)")
    for value in tiles:
        _among(value, doc.attributes[by], ("tiles", value), f"a value of {by}", key=True)
    missing = [v for v in doc.attributes[by] if v not in tiles]
    _check(not missing, ("tiles", *missing[:1]), f"no tile geometry for {by} {', '.join(missing)}")
    for value in doc.colors:
        _check(any(value in vs for vs in doc.attributes.values()), ("colors", value), "not a value of any attribute",
               key=True)
    for i, attr in enumerate(doc.phrase):
        _check(attr not in doc.phrase[:i], ("phrase", i), f"{brief(repr(attr))} is named twice")
        _among(attr, names, ("phrase", i), "an attribute")
    left = [a for a in names if a not in doc.phrase]
    _check(not doc.phrase or not left, ("phrase",), f"must name every attribute once; it lacks {', '.join(left)}")
    return Domain(doc.name, tuple((a, tuple(vs)) for a, vs in doc.attributes.items()), by,
                  {v: Tile(t.width, t.thickness) for v, t in tiles.items()}, doc.table.surface,
                  {v: c for v, c in doc.colors.items() if c},
                  tuple(doc.phrase))


def _values(domain: Domain, values: dict[str, str], loc: Loc, also: str = "") -> dict[str, str]:
    """``values`` (attribute → value), each attribute and value checked against ``domain``."""
    for attr, value in values.items():
        _check(attr in domain.names, (*loc, attr), f"unknown attribute (the domain has {', '.join(domain.names)}"
               f"{also})", key=True)
        _among(value, domain.values(attr), (*loc, attr), f"a value of {attr}")
    return values


def _object(domain: Domain, doc: ObjectDoc, loc: Loc, also: str) -> SceneObject:
    values = doc.model_extra or {}
    if doc.object is not None:
        _check(not values, (*loc, *list(values)[:1]), "give either 'object' or the attributes, not both", key=True)
        try:
            return domain.parse_object(doc.object)
        except InputError as e:
            raise fail((*loc, "object"), brief(e.message)) from None
    missing = [a for a in domain.names if a not in _values(domain, values, loc, f"; an object may also have {also}")]
    _check(not missing, (*loc, *missing[:1]), f"the object lacks {', '.join(missing)}")
    return domain.make_object(values)


def build_task(doc: TaskBody, domain: Domain, source: Path | None = None) -> Task:
    """The task ``doc`` describes over ``domain``, after the checks that need the domain."""
    actions: list[Action] = []
    for i, a in enumerate(doc.actions):
        same = [j for j, b in enumerate(doc.actions[:i]) if b.label == a.label]
        _check(not same, ("actions", i, "label"), f"label {brief(repr(a.label))} is also that of actions{same[:1]}")
        criteria = _values(domain, a.criteria, ("actions", i, "criteria"))
        _check(criteria or parse_options(doc.options).allow_empty, ("actions", i, "criteria"), "empty criteria accept "
               "any object; the learner can only learn that with options: {allow_empty: true}")
        expectation = Expectation(a.expectations.mean, a.expectations.std)
        actions.append(Action(a.label, Criteria.from_mapping(domain, criteria), expectation))
    demos = []
    for d, demo in enumerate(doc.demonstrations):
        _check(len(demo) == len(actions), ("demonstrations", d), f"has {len(demo)} steps, but the task has "
               f"{len(actions)} actions (one step per action, in execution order)")
        steps = [DemoStep(_object(domain, step, ("demonstrations", d, s), "'at' or 'object'"), step.at)
                 for s, step in enumerate(demo)]
        for s, (step, action) in enumerate(zip(steps, actions, strict=True)):
            _check(action.criteria.accepts(step.obj), ("demonstrations", d, s), f"{domain.describe(step.obj)} does "
                   f"not meet the criteria of {brief(repr(action.label))} ({action.criteria.describe(domain)}): the "
                   "simulated teacher would contradict itself")
        demos.append(tuple(steps))
    scenes = {}
    for name, objects in doc.scenes.items():
        ids = [o.id for o in objects]
        for j, oid in enumerate(ids):
            _check(oid not in ids[:j], ("scenes", name, j, "id"), f"id {oid} is used twice in scene {brief(name)!r}")
        scenes[name] = tuple(_object(domain, o, ("scenes", name, j), "'id' or 'object'").with_id(o.id)
                             for j, o in enumerate(objects))
        for action in actions:
            _check(any(action.criteria.accepts(o) for o in scenes[name]), ("scenes", name), f"scene "
                   f"{brief(name)!r} is unsatisfiable: no object in it meets the criteria of "
                   f"{brief(repr(action.label))} ({action.criteria.describe(domain)})", key=True)
    return Task(doc.name, domain, tuple(actions), tuple(demos), scenes, dict(doc.options), source)
