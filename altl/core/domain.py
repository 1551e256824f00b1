"""The world as data: attributes and their values, objects, tiles, actions, tasks and scenes.

Nothing here knows a colour or a shape by name: a domain file lists the attributes and values, and
every other module works with indices into those lists.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from altl.errors import InputError


@dataclass(frozen=True)
class Tile:
    """Side-view geometry of an object: a box ``width_cm`` wide and ``thickness_cm`` high."""

    width_cm: float
    thickness_cm: float

    def __post_init__(self) -> None:
        if not (self.width_cm > 0 and self.thickness_cm > 0):
            raise InputError(f"tile sizes must be positive, got {self.width_cm} x {self.thickness_cm}")


@dataclass(frozen=True)
class Domain:
    """The attributes objects have, and how big their tiles are.

    Attributes:
        name: the domain's name.
        attributes: ``(attribute, (value, ...))`` pairs in display order.
        tile_by: the attribute whose value picks the tile geometry.
        tiles: tile geometry by value of ``tile_by``.
        surface_cm: z of the table top.
        colors: optional drawing colours (``#rrggbb``) by value of any attribute.
        phrase: the order in which attributes are spoken ("small blue rectangle").
    """

    name: str
    attributes: tuple[tuple[str, tuple[str, ...]], ...]
    tile_by: str
    tiles: Mapping[str, Tile]
    surface_cm: float = 0.0
    colors: Mapping[str, str] = field(default_factory=dict)
    phrase: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not self.attributes:
            raise InputError("a domain needs at least one attribute")
        names = [a for a, _ in self.attributes]
        if len(set(names)) != len(names):
            raise InputError("attribute names must be unique")
        for a, values in self.attributes:
            if not values:
                raise InputError(f"attribute {a!r} has no values")
            if len(set(values)) != len(values):
                raise InputError(f"attribute {a!r} lists a value twice")
        if self.tile_by not in names:
            raise InputError(f"tiles.by names {self.tile_by!r}, which is not an attribute")
        missing = [v for v in self.values(self.tile_by) if v not in self.tiles]
        if missing:
            raise InputError(f"no tile geometry for {self.tile_by} {', '.join(missing)}")
        if not self.phrase:
            object.__setattr__(self, "phrase", tuple(names))

    # -- lookups ---------------------------------------------------------------------------------
    @property
    def names(self) -> tuple[str, ...]:
        return tuple(a for a, _ in self.attributes)

    @property
    def n_attributes(self) -> int:
        return len(self.attributes)

    def values(self, attribute: str) -> tuple[str, ...]:
        for a, values in self.attributes:
            if a == attribute:
                return values
        raise InputError(f"unknown attribute {attribute!r} (the domain has {', '.join(self.names)})")

    def attribute_index(self, attribute: str) -> int:
        try:
            return self.names.index(attribute)
        except ValueError:
            raise InputError(
                f"unknown attribute {attribute!r} (the domain has {', '.join(self.names)})"
            ) from None

    def value_index(self, attribute: str, value: str) -> int:
        values = self.values(attribute)
        if value not in values:
            raise InputError(f"{value!r} is not a value of {attribute} ({', '.join(values)})")
        return values.index(value)

    def hypothesis_count(self, allow_empty: bool = False) -> int:
        """Size of the full conjunctive space: Π(k_a + 1), less the all-"any" hypothesis."""
        n = 1
        for _, values in self.attributes:
            n *= len(values) + 1
        return n if allow_empty else n - 1

    # -- objects ---------------------------------------------------------------------------------
    def make_object(self, values: Mapping[str, str], id: int | None = None) -> SceneObject:
        """Build an object from ``{attribute: value}``; every attribute must be given."""
        for a in values:
            self.attribute_index(a)
        missing = [a for a in self.names if a not in values]
        if missing:
            raise InputError(f"object lacks {', '.join(missing)}")
        codes = tuple(self.value_index(a, values[a]) for a in self.names)
        return SceneObject(codes=codes, id=id)

    def parse_object(self, text: str, id: int | None = None) -> SceneObject:
        """Read ``"small blue rectangle"``: every attribute's value once, in any order (``read_values``)."""
        return self.make_object(self.read_values(text), id=id)

    def read_values(self, text: str) -> dict[str, str]:
        """``{attribute: value}`` of the words of ``text``, each a value of one attribute, at most one
        per attribute (not necessarily every one). A value that several attributes share is read as
        the one the other words leave it (``red dark``: ``dark`` is only a shade, so ``red`` is the
        colour); it is ambiguous only when no reading is forced."""
        words = text.split()
        owners = [[a for a, values in self.attributes if word in values] for word in words]
        for word, its in zip(words, owners, strict=True):
            if not its:
                raise InputError(f"{word!r} is not a value of any attribute")
        found: dict[str, str] = {}
        pending = list(range(len(words)))
        while pending:
            for k in pending:
                free = [a for a in owners[k] if a not in found]
                same = [j for j in pending if words[j] == words[k]]
                if not free or len(same) > len(free) == len(owners[k]) == 1:
                    a = owners[k][-1]
                    raise InputError(f"{a} given twice ({found.get(a, words[k])}, {words[k]})")
                if len(same) > len(free):
                    raise InputError(f"{words[k]!r} given {len(same)} times, but only {' and '.join(free)} can take it")
                if len(free) == len(same):  # these words fill exactly the attributes left to them
                    found.update(zip(free, [words[k]] * len(same), strict=True))
                    pending = [j for j in pending if j not in same]
                    break
            else:
                word = words[pending[0]]
                left = [a for a in owners[pending[0]] if a not in found]
                raise InputError(f"{word!r} is ambiguous: a value of {' and '.join(left)}")
        return found

    def object_values(self, obj: SceneObject) -> dict[str, str]:
        return {a: values[c] for (a, values), c in zip(self.attributes, obj.codes, strict=True)}

    def describe(self, obj: SceneObject) -> str:
        """The object in words, in the domain's phrase order: ``small blue rectangle``."""
        values = self.object_values(obj)
        return " ".join(values[a] for a in self.phrase)

    def tile(self, obj: SceneObject) -> Tile:
        return self.tiles[self.object_values(obj)[self.tile_by]]

    def color(self, obj: SceneObject) -> str | None:
        for value in self.object_values(obj).values():
            if value in self.colors:
                return self.colors[value]
        return None

    def random_object(
        self, rng: np.random.Generator, fixed: Mapping[str, str] | None = None, id: int | None = None
    ) -> SceneObject:
        """An object whose attributes in ``fixed`` are given and the others drawn uniformly."""
        fixed = fixed or {}
        codes = []
        for a, values in self.attributes:
            if a in fixed:
                codes.append(values.index(fixed[a]))
            else:
                codes.append(int(rng.integers(len(values))))
        return SceneObject(codes=tuple(codes), id=id)


@dataclass(frozen=True)
class SceneObject:
    """An object on the table: one value index per domain attribute, and its id in the scene."""

    codes: tuple[int, ...]
    id: int | None = None

    def with_id(self, id: int | None) -> SceneObject:
        return SceneObject(codes=self.codes, id=id)


@dataclass(frozen=True)
class Criteria:
    """A conjunction of attribute values: ``{attribute index: value index}``."""

    terms: tuple[tuple[int, int], ...] = ()

    @classmethod
    def from_mapping(cls, domain: Domain, mapping: Mapping[str, str]) -> Criteria:
        terms = sorted((domain.attribute_index(a), domain.value_index(a, v)) for a, v in mapping.items())
        return cls(terms=tuple(terms))

    def accepts(self, obj: SceneObject) -> bool:
        return all(obj.codes[a] == v for a, v in self.terms)

    def constrains(self, attribute: int) -> bool:
        return any(a == attribute for a, _ in self.terms)

    def as_mapping(self, domain: Domain) -> dict[str, str]:
        return {domain.attributes[a][0]: domain.attributes[a][1][v] for a, v in self.terms}

    def describe(self, domain: Domain) -> str:
        if not self.terms:
            return "anything"
        return ", ".join(f"{a}: {v}" for a, v in self.as_mapping(domain).items())


@dataclass(frozen=True)
class Expectation:
    """Ground-truth placement: an axis-aligned 2-D Gaussian over the settled (x, z), in cm."""

    mean: tuple[float, float]
    std: tuple[float, float]

    def __post_init__(self) -> None:
        if not (self.std[0] > 0 and self.std[1] > 0):
            raise InputError(f"expectation std must be positive, got {list(self.std)}")

    def mahalanobis(self, point: Sequence[float]) -> float:
        dx = (point[0] - self.mean[0]) / self.std[0]
        dz = (point[1] - self.mean[1]) / self.std[1]
        return float(np.hypot(dx, dz))

    def accepts(self, point: Sequence[float], radius: float) -> bool:
        """Whether ``point`` lies in the accepted region: within ``radius`` stds (``accept_radius``) of the mean."""
        return self.mahalanobis(point) <= radius


@dataclass(frozen=True)
class Action:
    """One ``pick-and-place(object, location)`` step with its ground truth."""

    label: str
    criteria: Criteria
    expectation: Expectation


@dataclass(frozen=True)
class DemoStep:
    """One action of a demonstration: the object used and, optionally, where it was released."""

    obj: SceneObject
    at: tuple[float, float] | None = None


@dataclass(frozen=True)
class Task:
    """A task: its actions in execution order (bottom of the stack first), demos, scenes, options."""

    name: str
    domain: Domain
    actions: tuple[Action, ...]
    demonstrations: tuple[tuple[DemoStep, ...], ...] = ()
    scenes: Mapping[str, tuple[SceneObject, ...]] = field(default_factory=dict)
    options: Mapping[str, object] = field(default_factory=dict)
    source: Path | None = None

    def __post_init__(self) -> None:
        if not self.actions:
            raise InputError("a task needs at least one action")

    @property
    def n_actions(self) -> int:
        return len(self.actions)
