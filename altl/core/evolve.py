"""A cheaper ``dataclasses.replace`` for the frozen values the session loop rebuilds at every step.

The loop's state, its trace and the learner are replaced a few hundred times per session;
``dataclasses.replace`` goes through ``__init__`` field by field and costs several times more than
copying the instance's attributes. ``evolve`` gives the same value for a frozen dataclass whose
``__init__`` only stores its fields (no ``__post_init__``, no ``init=False`` field, no
``__slots__``, no ``cached_property``), which it checks once per class.
"""

from __future__ import annotations

import dataclasses
from functools import cached_property
from typing import Any, TypeVar

from altl.errors import AltlError

T = TypeVar("T")

_FIELDS: dict[type, frozenset[str]] = {}


def _fields(cls: type) -> frozenset[str]:
    names = _FIELDS.get(cls)
    if names is None:
        fields = dataclasses.fields(cls)
        plain = (
            dataclasses.is_dataclass(cls)
            and not hasattr(cls, "__post_init__")
            and not hasattr(cls, "__slots__")
            and all(f.init for f in fields)
            # A cached value kept in the instance would be copied to a new value it may not fit.
            and not any(isinstance(v, cached_property) for k in cls.__mro__ for v in vars(k).values())
        )
        if not plain:
            raise AltlError(f"evolve() needs a plain dataclass, not {cls.__name__}")
        names = _FIELDS[cls] = frozenset(f.name for f in fields)
    return names


def evolve(obj: T, **changes: Any) -> T:
    """``dataclasses.replace(obj, **changes)`` for a plain frozen dataclass (see the module)."""
    names = _FIELDS.get(type(obj)) or _fields(type(obj))
    if not changes.keys() <= names:  # a subset test builds no set when every name is known
        unknown = changes.keys() - names
        raise AltlError(f"{type(obj).__name__} has no field {', '.join(sorted(unknown))}")
    new = object.__new__(type(obj))
    attrs = new.__dict__
    attrs.update(obj.__dict__)
    attrs.update(changes)
    return new
