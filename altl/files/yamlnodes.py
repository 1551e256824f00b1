"""Reading YAML into plain data while remembering every value's node, so errors name ``file:line:column``.

PyYAML only *composes* the file into its node tree; the values are read off the nodes here. Two PyYAML
traps are closed on the way: duplicate keys (PyYAML silently keeps the last one) are errors, and plain
scalars follow YAML 1.2's core schema, so ``no``/``yes``/``on``/``off`` stay strings (YAML 1.1 reads a
value named ``no`` as ``False``). Nothing but ``InputError`` leaves this module.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

import yaml
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from altl.core.validation import Loc, Problem, field_name
from altl.errors import InputError

_T = "tag:yaml.org,2002:"
_STR, _INT, _FLOAT, _BOOL, _NULL = (_T + t for t in ("str", "int", "float", "bool", "null"))
_KNOWN_TAGS = {_STR, _INT, _FLOAT, _BOOL, _NULL, _T + "seq", _T + "map"}
_MAX_DEPTH, _MAX_VALUES = 32, 100_000  # aliases can make a node contain itself, or a short file huge


class StrictLoader(yaml.SafeLoader):
    """A SafeLoader whose plain scalars follow YAML 1.2's core schema: yes/no/on/off, 017, 1:30 and
    2024-01-02 stay strings. Merge keys (``<<``) are plain keys too, hence unknown keys."""

    yaml_implicit_resolvers: ClassVar[dict] = {}


for _tag, _regexp, _first in (
    (_BOOL, r"true|True|TRUE|false|False|FALSE", "tTfF"),
    (_INT, r"[-+]?[0-9]+", "-+0123456789"),
    (_FLOAT, r"[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN)",
     "-+0123456789."),
    (_NULL, r"~|null|Null|NULL|", ["~", "n", "N", ""]),
):
    StrictLoader.add_implicit_resolver(_tag, re.compile(f"^(?:{_regexp})$"), list(_first))


class WrittenInt(int):
    """A whole number that remembers how it was written (``017``), for where text is meant."""

    text = ""


class WrittenFloat(float):
    """A number that remembers how it was written (``1.50``), for where text is meant."""

    text = ""


@dataclass
class YamlDoc:
    """One file read: its plain ``data``, and the (key node, value node) at every ``loc`` in it."""

    path: Path
    data: object = None
    nodes: dict[Loc, tuple[Node, Node]] = field(default_factory=dict)

    def where(self, node: Node) -> str:
        return f"{self.path}:{node.start_mark.line + 1}:{node.start_mark.column + 1}"

    def locate(self, found: Problem) -> InputError:
        """``found`` as an ``InputError`` at its node: a missing key at the mapping that lacks it."""
        loc = found.loc[:-1] if found.kind == "missing" else found.loc
        while loc not in self.nodes:  # a value the schema reshaped (``small red circle`` → an object)
            loc = loc[:-1]
        key, value = self.nodes[loc]
        shown = found.loc if found.kind == "missing" else loc
        return InputError(found.message, where=self.where(key if found.kind == "key" else value),
                          field=field_name(shown) or None)

    def fail(self, node: Node, loc: Loc, message: str) -> InputError:
        return InputError(message, where=self.where(node), field=field_name(loc) or None)

    def read(self, node: Node, loc: Loc = (), key: Node | None = None) -> object:
        """The plain value of ``node``: str, int, float, bool, None, list or dict."""
        self.nodes[loc] = (key or node, node)
        if len(loc) > _MAX_DEPTH:
            raise self.fail(node, loc, "nested too deeply (an alias inside itself?)")
        if len(self.nodes) > _MAX_VALUES:
            raise self.fail(node, loc, f"more than {_MAX_VALUES} values (aliases expanding?)")
        if node.tag not in _KNOWN_TAGS:
            raise self.fail(node, loc, f"unsupported YAML tag {node.tag}")
        if isinstance(node, SequenceNode):
            return [self.read(item, (*loc, i)) for i, item in enumerate(node.value)]
        if isinstance(node, MappingNode):
            out: dict[str, object] = {}
            for k, v in node.value:
                if not isinstance(k, ScalarNode) or k.tag not in _KNOWN_TAGS:
                    raise self.fail(k, loc, "a key must be a plain word")
                name = self._text(k, loc)
                if name in out:
                    first = self.nodes[(*loc, name)][0].start_mark.line + 1
                    raise self.fail(k, (*loc, name), f"duplicate key {name!r} (first at line {first})")
                out[name] = self.read(v, (*loc, name), k)
            return out
        text = self._text(node, loc)
        try:
            if node.tag in (_INT, _FLOAT):  # int() fails on an explicit !!int abc, or on 5000 digits
                number = WrittenInt(text) if node.tag == _INT else WrittenFloat(re.sub(r"\.(?=inf|nan)", "",
                                                                                        text.lower()))
                number.text = text
                return number
        except ValueError:
            raise self.fail(node, loc, f"expected a {'whole ' * (node.tag == _INT)}number, got {text!r}") from None
        if node.tag == _BOOL:
            return text.lower() == "true"
        return None if node.tag == _NULL else text

    def _text(self, node: ScalarNode, loc: Loc) -> str:
        try:
            node.value.encode("utf-8")
        except UnicodeEncodeError:
            raise self.fail(node, loc, "not valid text (a lone surrogate escape)") from None
        return node.value


def _line_column(text: Any, position: int) -> str:
    """``line:column`` (from 1) of ``position`` in ``text`` (str or bytes)."""
    newline = "\n" if isinstance(text, str) else b"\n"
    return f"{text.count(newline, 0, position) + 1}:{position - text.rfind(newline, 0, position)}"


def _compose(text: str, label: str) -> Node | None:
    loader = None
    try:  # the reader checks the first characters already in StrictLoader()
        loader = StrictLoader(text)
        return loader.get_single_node()
    except yaml.MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        problem = ", ".join(p for p in (e.context, e.problem) if p)
        where = f"{label}:{mark.line + 1}:{mark.column + 1}" if mark else label
        raise InputError(f"invalid YAML: {problem}", where=where) from None
    except yaml.YAMLError as e:  # a ReaderError: a control character; it has a position, not a mark
        where = f"{label}:{_line_column(text, getattr(e, 'position', 0))}"
        character = getattr(e, "character", None)
        shown = f"#x{character:04x}" if isinstance(character, int) else "a character"
        raise InputError(f"invalid YAML: {shown} is not allowed (a control character)", where=where) from None
    except RecursionError:
        raise InputError("invalid YAML: nested too deeply", where=label) from None
    finally:
        if loader is not None:
            loader.dispose()


def read_yaml(path: Path) -> YamlDoc:
    """The file at ``path`` read; ``InputError`` if it is unreadable, not UTF-8, not YAML or empty."""
    try:
        data = path.read_bytes()
    except (OSError, ValueError) as e:
        raise InputError(f"cannot read the file: {getattr(e, 'strerror', None) or e}", where=str(path)) from None
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise InputError(f"not UTF-8 text (byte 0x{data[e.start]:02x})",
                         where=f"{path}:{_line_column(data, e.start)}") from None
    root = _compose(text, str(path))
    if root is None:
        raise InputError("the file is empty", where=f"{path}:1:1")
    doc = YamlDoc(path)
    doc.data = doc.read(root)
    return doc


def plain_value(text: str, field: str) -> object:
    """One value written on the command line (``--set name=VALUE``), read as in a task file."""
    try:
        root = _compose(text, field)
        if root is None:
            raise InputError("no value given")
        return YamlDoc(Path(field)).read(root)
    except InputError as e:
        raise InputError(e.message, field=field) from None
