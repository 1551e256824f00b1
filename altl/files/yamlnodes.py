"""Reading YAML strictly into plain data, remembering each value's node so errors name ``file:line:column``.

Two PyYAML traps are closed: duplicate keys (PyYAML silently keeps the last one) are errors, and plain
scalars follow YAML 1.2's core schema, so ``no``/``yes``/``on``/``off``, ``017``, ``1:30`` and
``2024-01-02`` stay strings (YAML 1.1 reads a value named ``no`` as ``False``). Nothing but
``InputError`` leaves this module.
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
_KNOWN_TAGS = {_T + t for t in ("str", "int", "float", "bool", "null", "seq", "map")}
_MAX_DEPTH, _MAX_VALUES = 32, 100_000  # aliases can make a node contain itself, or a short file huge
_SURROGATE = re.compile("[\ud800-\udfff]")  # a lone surrogate escape ("\\ud800") is no text


class StrictLoader(yaml.SafeLoader):
    """A SafeLoader with YAML 1.2's plain scalars, whose keys are their text (``<<`` too: no merge keys)."""

    yaml_implicit_resolvers: ClassVar[dict] = {}

    def construct_mapping(self, node: MappingNode, deep: bool = False) -> dict[Any, Any]:
        return {key.value: self.construct_object(value, deep=deep) for key, value in node.value}


for _tag, _regexp in (("bool", r"true|True|TRUE|false|False|FALSE"), ("int", r"[-+]?(?:0|[1-9][0-9]*)"),
                      ("float", r"[-+]?(?:(?:\.[0-9]+|[0-9]+\.[0-9]*)(?:[eE][-+]?[0-9]+)?|[0-9]+[eE][-+]?[0-9]+)"
                                r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN)"), ("null", r"~|null|Null|NULL|")):
    StrictLoader.add_implicit_resolver(_T + _tag, re.compile(f"^(?:{_regexp})$"), None)


@dataclass
class YamlDoc:
    """One file read: its plain ``data``, and the (key node, value node) at every ``loc`` in it."""

    path: Path
    data: object = None
    nodes: dict[Loc, tuple[Node, Node]] = field(default_factory=dict)

    def fail(self, node: Node, loc: Loc, message: str) -> InputError:
        where = f"{self.path}:{node.start_mark.line + 1}:{node.start_mark.column + 1}"
        return InputError(message, where=where, field=field_name(loc) or None)

    def locate(self, found: Problem) -> InputError:
        """``found`` as an ``InputError`` at its node: a missing key at the mapping that lacks it."""
        loc = found.loc[:-1] if found.kind == "missing" else found.loc
        while loc not in self.nodes:  # a value the schema reshaped (``small red circle`` → an object)
            loc = loc[:-1]
        key, value = self.nodes[loc]
        return self.fail(key if found.kind == "key" else value, found.loc if found.kind == "missing" else loc,
                         found.message)

    def index(self, node: Node, loc: Loc = (), key: Node | None = None) -> None:
        """Record the (key, value) nodes at ``loc`` and below, refusing what PyYAML would let pass."""
        self.nodes[loc] = (key or node, node)
        if len(loc) > _MAX_DEPTH:  # named where the node first appears on the way: an alias inside itself
            first = next((loc[:i] for i in range(len(loc)) if self.nodes[loc[:i]][1] is node), loc)
            raise self.fail(node, first, "nested too deeply (an alias inside itself?)")
        if len(self.nodes) > _MAX_VALUES:
            raise self.fail(node, loc, f"more than {_MAX_VALUES} values (aliases expanding?)")
        if node.tag not in _KNOWN_TAGS:
            raise self.fail(node, loc, f"unsupported YAML tag {node.tag}")
        if isinstance(node, ScalarNode) and _SURROGATE.search(node.value):
            raise self.fail(node, loc, "not valid text (a lone surrogate escape)")
        for i, item in enumerate(node.value if isinstance(node, SequenceNode) else ()):
            self.index(item, (*loc, i))
        for k, v in node.value if isinstance(node, MappingNode) else ():
            if not isinstance(k, ScalarNode) or k.tag not in _KNOWN_TAGS or _SURROGATE.search(k.value):
                raise self.fail(k, loc, "a key must be a plain word")
            elif (*loc, k.value) in self.nodes:
                first = self.nodes[(*loc, k.value)][0].start_mark.line + 1
                raise self.fail(k, (*loc, k.value), f"duplicate key {k.value!r} (first at line {first})")
            else:
                self.index(v, (*loc, k.value), k)

    def load(self, text: str) -> YamlDoc:
        """Read ``text`` into ``data`` and ``nodes``; ``InputError`` if it is not YAML or is empty."""
        loader = None
        try:  # the reader checks the first characters already in StrictLoader()
            loader = StrictLoader(text)
            root = loader.get_single_node()
            if root is None:
                raise InputError("the file is empty", where=f"{self.path}:1:1")
            self.index(root)
            self.data = loader.construct_document(root)
            return self
        except yaml.MarkedYAMLError as e:
            mark = e.problem_mark or e.context_mark
            where = f"{self.path}:{mark.line + 1}:{mark.column + 1}" if mark else str(self.path)
            problem = ", ".join(p for p in (e.context, e.problem) if p)
            raise InputError(f"invalid YAML: {problem}", where=where) from None
        except yaml.YAMLError as e:  # a ReaderError: a control character; it has a position, not a mark
            character = getattr(e, "character", None)
            shown = f"#x{character:04x}" if isinstance(character, int) else "a character"
            raise InputError(f"invalid YAML: {shown} is not allowed (a control character)",
                             where=f"{self.path}:{_line_column(text, getattr(e, 'position', 0))}") from None
        except (ValueError, KeyError) as e:  # an explicit tag PyYAML cannot read: !!int abc, !!bool maybe
            raise InputError(f"invalid YAML: a tagged value cannot be read ({e})", where=str(self.path)) from None
        except RecursionError:
            raise InputError("invalid YAML: nested too deeply", where=str(self.path)) from None
        finally:
            if loader is not None:
                loader.dispose()


def _line_column(text: Any, position: int) -> str:
    """``line:column`` (from 1) of ``position`` in ``text`` (str or bytes)."""
    newline = "\n" if isinstance(text, str) else b"\n"
    return f"{text.count(newline, 0, position) + 1}:{position - text.rfind(newline, 0, position)}"


def read_yaml(path: Path) -> YamlDoc:
    """The file at ``path`` read; ``InputError`` if it is unreadable, not UTF-8, not YAML or empty."""
    try:
        data = path.read_bytes()
    except (OSError, ValueError) as e:
        raise InputError(f"cannot read the file: {getattr(e, 'strerror', None) or e}", where=str(path)) from None
    try:
        return YamlDoc(path).load(data.decode("utf-8-sig"))
    except UnicodeDecodeError as e:
        raise InputError(f"not UTF-8 text (byte 0x{data[e.start]:02x})",
                         where=f"{path}:{_line_column(data, e.start)}") from None


def plain_value(text: str, field: str) -> object:
    """One value written on the command line (``--set name=VALUE``), read as in a task file."""
    try:
        return YamlDoc(Path(field)).load(text).data
    except InputError as e:
        raise InputError("no value given" if e.message == "the file is empty" else e.message, field=field) from None
