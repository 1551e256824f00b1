"""Reading YAML as a node tree, so that every value and every error knows its ``file:line:column``.

A file is only *composed* into PyYAML's node tree, never constructed by PyYAML: every value is read off
its node, so an error can point at the node it is about. Two PyYAML traps are closed on the way:
duplicate keys (PyYAML silently keeps the last one) are caught on the tree, and plain scalars are
resolved by YAML 1.2's core schema, so ``no``/``yes``/``on``/``off`` stay strings (YAML 1.1 reads a
value named ``no`` as ``False``). Nothing but ``InputError`` leaves this module.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import ClassVar, NoReturn

import yaml
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from altl.errors import InputError

_T = "tag:yaml.org,2002:"
_STR, _INT, _FLOAT, _BOOL, _NULL = (_T + t for t in ("str", "int", "float", "bool", "null"))
NULL = _NULL  # the tag of an empty value, for callers that tell "nothing" from a value
_KNOWN_TAGS = {_STR, _INT, _FLOAT, _BOOL, _NULL, _T + "seq", _T + "map"}

_MAX_DEPTH = 32  # for options values; aliases can make a node contain itself


class StrictLoader(yaml.SafeLoader):
    """A SafeLoader whose plain scalars follow YAML 1.2's core schema.

    YAML 1.1, PyYAML's default, reads yes/no/on/off as booleans, 017 as octal, 1:30 as 90 and
    2024-01-02 as a date; here they all stay strings. Merge keys (``<<``) are plain keys too, hence
    unknown keys.
    """

    yaml_implicit_resolvers: ClassVar[dict] = {}


for _tag, _regexp, _first in (
    (_BOOL, r"true|True|TRUE|false|False|FALSE", "tTfF"),
    (_INT, r"[-+]?[0-9]+", "-+0123456789"),
    (
        _FLOAT,
        r"[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN)",
        "-+0123456789.",
    ),
    (_NULL, r"~|null|Null|NULL|", ["~", "n", "N", ""]),
):
    StrictLoader.add_implicit_resolver(_tag, re.compile(f"^(?:{_regexp})$"), list(_first))
del _tag, _regexp, _first




def is_path(path: Path, kind: str) -> bool:
    # Path.is_file raises on some OS errors (a name too long); to a user that is "not there".
    try:
        return path.is_file() if kind == "file" else path.is_dir()
    except (OSError, ValueError):
        return False


def read_yaml(path: Path) -> YamlDoc:
    label = str(path)
    try:
        data = path.read_bytes()
    except (OSError, ValueError) as e:
        raise InputError(f"cannot read the file: {getattr(e, 'strerror', None) or e}", where=label) from None
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        column = e.start - (data.rfind(b"\n", 0, e.start) + 1) + 1
        raise InputError(f"not UTF-8 text (byte 0x{data[e.start]:02x})",
                         where=f"{label}:{line}:{column}") from None
    loader = None
    try:
        loader = StrictLoader(text)
        return YamlDoc(path, loader.get_single_node())
    except yaml.MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        where = f"{label}:{mark.line + 1}:{mark.column + 1}" if mark else label
        problem = ", ".join(p for p in (e.context, e.problem) if p)
        raise InputError(f"invalid YAML: {problem}", where=where) from None
    except yaml.YAMLError as e:  # a ReaderError: a control character; it has a position, not a mark
        position = getattr(e, "position", 0)
        line = text.count("\n", 0, position) + 1
        column = position - (text.rfind("\n", 0, position) + 1) + 1
        character = getattr(e, "character", None)
        shown = f"#x{character:04x}" if isinstance(character, int) else "a character"
        raise InputError(f"invalid YAML: {shown} is not allowed (a control character)",
                         where=f"{label}:{line}:{column}") from None
    except RecursionError:
        raise InputError("invalid YAML: nested too deeply", where=label) from None
    finally:
        if loader is not None:
            loader.dispose()


def join_field(field: str, key: str | int) -> str:
    if isinstance(key, int):
        return f"{field}[{key}]"
    return f"{field}.{key}" if field else key


def shown(node: Node) -> str:
    if isinstance(node, SequenceNode):
        return "a list"
    if isinstance(node, MappingNode):
        return "a mapping"
    if node.tag == _NULL:
        return "nothing"
    text = node.value if len(node.value) <= 40 else node.value[:37] + "..."
    return text if node.tag in (_INT, _FLOAT, _BOOL) else repr(text)


class YamlDoc:
    """One composed file: reads typed values off its nodes, and fails at the node concerned."""

    def __init__(self, path: Path, root: Node | None) -> None:
        self.path = path
        self.label = str(path)
        self.root = root

    def where(self, node: Node) -> str:
        mark = node.start_mark
        return f"{self.label}:{mark.line + 1}:{mark.column + 1}"

    def fail(self, node: Node | None, field: str, message: str) -> NoReturn:
        where = self.where(node) if node is not None else f"{self.label}:1:1"
        raise InputError(message, where=where, field=field or None)

    @contextmanager
    def located(self, node: Node, field: str) -> Iterator[None]:
        """Give an unlocated ``InputError`` from the model (``domain.py``) this node's place."""
        try:
            yield
        except InputError as e:
            if e.where is not None:
                raise
            raise InputError(e.message, where=self.where(node), field=e.field or field or None) from None

    def top_keys(self) -> set[str]:
        if self.root is None:
            self.fail(None, "", "the file is empty")
        if not isinstance(self.root, MappingNode):
            self.fail(self.root, "", f"expected a mapping at the top level, got {shown(self.root)}")
        return {k.value for k, _ in self.root.value if isinstance(k, ScalarNode)}

    def _tag(self, node: Node, field: str) -> None:
        if node.tag not in _KNOWN_TAGS:
            self.fail(node, field, f"unsupported YAML tag {node.tag}")

    def mapping(self, node: Node, field: str, required: Sequence[str] = (),
                optional: Sequence[str] | None = ()) -> dict[str, tuple[Node, Node]]:
        """``{key: (key node, value node)}`` in file order; ``optional=None`` admits any key."""
        self._tag(node, field)
        if not isinstance(node, MappingNode):
            self.fail(node, field, f"expected a mapping, got {shown(node)}")
        entries: dict[str, tuple[Node, Node]] = {}
        for key, value in node.value:
            if not isinstance(key, ScalarNode) or key.tag not in _KNOWN_TAGS:
                self.fail(key, field, "a key must be a plain word")
            name = self._text(key, field)
            if name in entries:
                first = entries[name][0].start_mark.line + 1
                self.fail(key, join_field(field, name), f"duplicate key {name!r} (first at line {first})")
            entries[name] = (key, value)
        if optional is not None:
            allowed = [*required, *optional]
            for name, (key, _) in entries.items():
                if name not in allowed:
                    self.fail(key, join_field(field, name), f"unknown key (expected {', '.join(allowed)})")
        for name in required:
            if name not in entries:
                self.fail(node, join_field(field, name), "required key is missing")
        return entries

    def sequence(self, node: Node, field: str) -> list[Node]:
        self._tag(node, field)
        if not isinstance(node, SequenceNode):
            self.fail(node, field, f"expected a list, got {shown(node)}")
        return list(node.value)

    def _text(self, node: ScalarNode, field: str) -> str:
        try:
            node.value.encode("utf-8")
        except UnicodeEncodeError:
            self.fail(node, field, "not valid text (a lone surrogate escape)")
        return node.value

    def string(self, node: Node, field: str, *, word: bool = False) -> str:
        """A non-empty string; ``word`` also forbids spaces (values are split on them)."""
        self._tag(node, field)
        if not isinstance(node, ScalarNode) or node.tag in (_NULL, _BOOL):
            hint = " (quote it to mean the word)" if node.tag == _BOOL else ""
            self.fail(node, field, f"expected a string, got {shown(node)}{hint}")
        text = self._text(node, field)
        if not text.strip():
            self.fail(node, field, "must not be empty")
        if word and re.search(r"\s", text):
            self.fail(node, field, f"must be one word, got {text!r}")
        return text

    def number(self, node: Node, field: str, *, positive: bool = False) -> float:
        self._tag(node, field)
        if not isinstance(node, ScalarNode) or node.tag not in (_INT, _FLOAT):
            self.fail(node, field, f"expected a number, got {shown(node)}")
        text = node.value.lower()
        if text.endswith(".inf") or text == ".nan":
            self.fail(node, field, f"must be a finite number, got {node.value}")
        try:
            value = float(text)
        except ValueError:  # an explicit tag: !!float abc
            self.fail(node, field, f"expected a number, got {shown(node)}")
        if not math.isfinite(value):
            self.fail(node, field, f"must be a finite number, got {node.value}")
        if positive and value <= 0:
            self.fail(node, field, f"must be positive, got {node.value}")
        return value

    def integer(self, node: Node, field: str, *, positive: bool = False) -> int:
        self._tag(node, field)
        if not isinstance(node, ScalarNode) or node.tag != _INT:
            self.fail(node, field, f"expected a whole number, got {shown(node)}")
        try:
            value = int(node.value)
        except ValueError:  # an explicit tag (!!int abc), or more digits than Python converts
            self.fail(node, field, f"expected a whole number, got {shown(node)}")
        if positive and value <= 0:
            self.fail(node, field, f"must be positive, got {node.value}")
        return value

    def pair(self, node: Node, field: str, *, positive: bool = False) -> tuple[float, float]:
        items = self.sequence(node, field)
        if len(items) != 2:
            self.fail(node, field, f"expected a list of two numbers [x, z], got {len(items)} items")
        x, z = (self.number(n, join_field(field, i), positive=positive) for i, n in enumerate(items))
        return (x, z)

    def plain(self, node: Node, field: str, depth: int = 0) -> object:
        """Plain Python data (for ``options``): str, int, float, bool, None, list, dict."""
        self._tag(node, field)
        if depth > _MAX_DEPTH:
            self.fail(node, field, "nested too deeply")
        if isinstance(node, SequenceNode):
            return [self.plain(n, join_field(field, i), depth + 1) for i, n in enumerate(node.value)]
        if isinstance(node, MappingNode):
            entries = self.mapping(node, field, optional=None)
            return {k: self.plain(v, join_field(field, k), depth + 1) for k, (_, v) in entries.items()}
        if node.tag == _NULL:
            return None
        if node.tag == _BOOL:
            return node.value.lower() == "true"
        if node.tag == _INT:
            return self.integer(node, field)
        if node.tag == _FLOAT:
            return self.number(node, field)
        return self._text(node, field)



def plain_value(text: str, field: str) -> object:
    """One value written on the command line (``--set name=VALUE``), read as in a task file."""
    loader = StrictLoader(text)
    try:
        node = loader.get_single_node()
    except yaml.YAMLError:
        raise InputError(f"cannot read the value {text!r}", field=field) from None
    finally:
        loader.dispose()
    if node is None:
        raise InputError("no value given", field=field)
    return YamlDoc(Path("<command line>"), node).plain(node, field)
