"""YAML read strictly into plain data, its node tree kept so that errors name ``file:line:column``.

PyYAML's traps are closed: a duplicate key is an error (PyYAML keeps the last), plain scalars follow
YAML 1.2 (``no``, ``017``, ``1:30`` stay strings), and a file is refused before it is built when it is not
a regular file, is over ``MAX_BYTES``, nests over ``MAX_DEPTH`` or expands (an alias counts each time it is
used) to over ``MAX_VALUES`` values. Nothing but ``InputError`` leaves this module.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import yaml
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from altl.core.validation import Loc, Problem, brief, field_name
from altl.errors import InputError
from altl.files.regular import NotRegular, TooLarge, read_regular

MAX_BYTES, MAX_DEPTH, MAX_VALUES = 1 << 20, 40, 100_000
_T = "tag:yaml.org,2002:"
_TAGS = {_T + t for t in ("str", "int", "float", "bool", "null", "seq", "map")}
_SURROGATE = re.compile("[\ud800-\udfff]")  # a lone surrogate escape ("\\ud800") is no text


class StrictLoader(yaml.SafeLoader):
    """A SafeLoader with YAML 1.2's plain scalars, whose keys are their text (``<<`` too: no merge keys)."""

    yaml_implicit_resolvers: ClassVar[dict] = {}
    depth = 0

    def construct_mapping(self, node: MappingNode, deep: bool = False) -> dict[Any, Any]:
        return {key.value: self.construct_object(value, deep=deep) for key, value in node.value}

    def compose_node(self, parent: Node | None, index: object) -> Node | None:
        self.depth += 1  # PyYAML composes recursively: refuse depth before Python's stack does
        if self.depth > MAX_DEPTH:
            raise yaml.MarkedYAMLError(problem=f"nested more than {MAX_DEPTH} deep",
                                      problem_mark=self.peek_event().start_mark)
        node = super().compose_node(parent, index)
        self.depth -= 1
        return node


class WrittenInt(int):
    """A whole number that keeps how it was written: where text is meant, ``+1`` stays "+1"."""

    text = ""


class WrittenFloat(float):
    """A number that keeps how it was written: where text is meant, ``1e3`` stays "1e3", not "1000.0"."""

    text = ""


def _written(kind: type[WrittenInt] | type[WrittenFloat]) -> Any:
    base = yaml.SafeLoader.construct_yaml_int if kind is WrittenInt else yaml.SafeLoader.construct_yaml_float

    def construct(loader: StrictLoader, node: ScalarNode) -> WrittenInt | WrittenFloat:
        number = kind(base(loader, node))
        number.text = node.value
        return number
    return construct


StrictLoader.add_constructor(_T + "int", _written(WrittenInt))
StrictLoader.add_constructor(_T + "float", _written(WrittenFloat))
# What each scalar tag reads, implicit or written (``!!bool on`` is no YAML 1.2 boolean, ``!!int 0x10`` no number here)
_SCALARS = {_T + tag: (re.compile(f"^(?:{regexp})$"), words) for tag, regexp, words in (
    ("bool", r"true|True|TRUE|false|False|FALSE", "true or false"),
    ("int", r"[-+]?(?:0|[1-9][0-9]{0,3999})", "a whole number in decimal"),
    ("float", r"[-+]?(?:(?:\.[0-9]+|[0-9]+\.[0-9]*)(?:[eE][-+]?[0-9]+)?|[0-9]+[eE][-+]?[0-9]+)"
              r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN)", "a number"), ("null", r"~|null|Null|NULL|", "null"))}
_WHOLE = re.compile(r"[-+]?[0-9]{1,4000}$")  # a number too when tagged !!float (YAML 1.2): untagged, a whole one
for _tag, (_regexp, _) in _SCALARS.items():
    StrictLoader.add_implicit_resolver(_tag, _regexp, None)


def _children(node: Node) -> list[tuple[Any, Node, Node]]:
    """``(key, key node, value node)`` of each entry of a mapping, ``(index, item, item)`` of a sequence."""
    if isinstance(node, SequenceNode):
        return [(i, item, item) for i, item in enumerate(node.value)]
    return [(k.value, k, v) for k, v in node.value] if isinstance(node, MappingNode) else []


@dataclass
class YamlDoc:
    """One file read: its plain ``data``, and its ``root`` node to find the line of any loc in it."""

    path: Path
    data: object = None
    root: Node | None = None

    def fail(self, node: Node, loc: Loc, message: str) -> InputError:
        where = f"{self.path}:{node.start_mark.line + 1}:{node.start_mark.column + 1}"
        return InputError(message if len(message) < 500 else brief(message), where=where, field=field_name(loc) or None)

    def locate(self, found: Problem) -> InputError:
        """``found`` at the deepest node of its loc: a missing key at the mapping that lacks it."""
        key = node = self.root
        at: Loc = ()
        for part in found.loc:
            entry = next((e for e in _children(node) if e[0] == part), None) if node else None
            if entry is None:
                break
            _, key, node = entry
            at = (*at, part)
        assert key is not None and node is not None
        message = found.message
        if (isinstance(node, ScalarNode) and node.tag == _T + "null" and node.value  # written null or ~, not left out
                and message.startswith("expected a string") and message.endswith(", got nothing")):
            # as a key it is the word (every key is its text), as a value YAML's nothing: say how to mean the word
            message = f"{message.removesuffix('nothing')}{node.value} (quote it to mean the word)"
        # Past a scalar the loc is the schema's own (``small red circle`` read as an object): name the scalar.
        return self.fail(key if found.key else node, at if isinstance(node, ScalarNode) else found.loc, message)

    def measure(self, node: Node, loc: Loc, seen: dict[int, tuple[int, int]], inside: dict[int, Loc]
                ) -> tuple[int, int]:
        """How many values and levels ``node`` expands to (an alias counts each time it is used), before anything
        is built from it; refuses a node inside itself, more than the limits, and what PyYAML would let pass."""
        if id(node) in inside:  # named where the node starts
            raise self.fail(node, inside[id(node)], "an alias inside itself")
        if id(node) not in seen:
            inside[id(node)], keys = loc, dict[str, Node]()
            if node.tag not in _TAGS or isinstance(node, ScalarNode) and _SURROGATE.search(node.value):
                raise self.fail(node, loc, f"unsupported YAML tag {brief(node.tag)}" if node.tag not in _TAGS
                                else "not valid text (a lone surrogate escape)")
            if node.tag in _SCALARS and not (_SCALARS[node.tag][0].match(node.value)  # written with its tag
                                             or node.tag == _T + "float" and _WHOLE.match(node.value)):
                raise self.fail(node, loc, f"!!{node.tag.removeprefix(_T)} {brief(repr(node.value))}: not "
                                f"{_SCALARS[node.tag][1]}")
            for k, knode, _ in _children(node) if isinstance(node, MappingNode) else ():
                if not isinstance(knode, ScalarNode) or knode.tag not in _TAGS or _SURROGATE.search(k):
                    raise self.fail(knode, loc, "a key must be a plain word")
                if k in keys:
                    raise self.fail(knode, (*loc, k), f"duplicate key {brief(repr(k))} (first at line "
                                    f"{keys[k].start_mark.line + 1})")
                keys[k] = knode
            sizes = [self.measure(child, (*loc, k), seen, inside) for k, _, child in _children(node)]
            seen[id(node)] = 1 + sum(n for n, _ in sizes), 1 + max((d for _, d in sizes), default=0)
            del inside[id(node)]
        size, depth = seen[id(node)]
        if size > MAX_VALUES or len(loc) + depth > MAX_DEPTH:
            raise self.fail(node, loc, f"more than {MAX_VALUES:,} values once aliases are expanded"
                            if size > MAX_VALUES else f"nested more than {MAX_DEPTH} deep")
        return size, depth

    def load(self, text: str) -> YamlDoc:
        """``text`` read into ``data`` and ``root``; ``InputError`` if it is not YAML or is empty."""
        try:  # the reader checks the first characters already in StrictLoader()
            loader = StrictLoader(text)
            self.root = loader.get_single_node()
            if self.root is None:
                raise InputError("the file is empty", where=f"{self.path}:1:1")
            self.measure(self.root, (), {}, {})
            self.data = loader.construct_document(self.root)
            return self
        except yaml.MarkedYAMLError as e:
            hidden = _comment_in_flow(text)
            if hidden is not None:  # PyYAML's own words point past the line the comment swallowed
                at, value = hidden
                raise InputError(f"invalid YAML: an unquoted # inside {{ }} or [ ] starts a YAML comment, so the "
                                 f"rest of the line is not read; quote it: \"{brief(value, 40)}\"",
                                 where=f"{self.path}:{_line_column(text, at)}") from None
            mark = e.problem_mark or e.context_mark
            where = f"{self.path}:{mark.line + 1}:{mark.column + 1}" if mark else str(self.path)
            problem = ", ".join(p for p in (e.context, e.problem) if p)
            raise InputError(f"invalid YAML: {problem}", where=where) from None
        except yaml.YAMLError as e:  # a ReaderError: a control character; it has a position, not a mark
            character = getattr(e, "character", None)
            shown = f"#x{character:04x}" if isinstance(character, int) else "a character"
            raise InputError(f"invalid YAML: {shown} is not allowed (a control character)",
                             where=f"{self.path}:{_line_column(text, getattr(e, 'position', 0))}") from None


def _comment_in_flow(text: str) -> tuple[int, str] | None:
    """Where a comment inside a flow collection swallowed some of it (``{red: #ff0000, blue: …}``: the
    ``,`` and ``}`` after the ``#`` are comment), and the word it begins with; None when no comment
    does. Between two tokens of PyYAML's scanner there is only space and comments, so a ``#`` there
    starts one."""
    tokens, level = [], 0
    try:
        for token in yaml.scan(text, Loader=StrictLoader):
            tokens.append((token.start_mark.index, token.end_mark.index, level))
            if isinstance(token, yaml.FlowMappingStartToken | yaml.FlowSequenceStartToken):
                level += 1
            elif isinstance(token, yaml.FlowMappingEndToken | yaml.FlowSequenceEndToken):
                level -= 1
    except yaml.YAMLError:
        pass  # the tokens before the scanner's own error are enough
    for (_, end, _), (start, _, inside) in zip(tokens, tokens[1:], strict=False):
        at = text.find("#", end, start)
        if inside <= 0 or at < 0:  # ``inside``: the flow level just before the next token
            continue
        comment = text[at:start].split("\n", 1)[0]
        word = re.split(r"[\s,\]}]", comment, maxsplit=1)[0]
        if re.search(r"[,\]}]", comment) and _parses_past(text[:at] + f'"{word}"' + text[at + len(word):], at):
            return at, word
    return None


def _parses_past(text: str, at: int) -> bool:
    """Whether ``text`` (with the word at ``at`` quoted) parses, or fails only on a later line: then the
    comment was the mistake, not a comment that happens to hold a comma beside another mistake."""
    try:
        yaml.compose(text, Loader=StrictLoader)
    except yaml.MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        return mark is not None and mark.line > text.count("\n", 0, at)
    except yaml.YAMLError:
        return False
    return True


def _line_column(text: str | bytes, position: int) -> str:
    """``line:column`` (from 1) of ``position`` in ``text``."""
    newline: Any = "\n" if isinstance(text, str) else b"\n"
    return f"{text.count(newline, 0, position) + 1}:{position - text.rfind(newline, 0, position)}"


def read_yaml(path: Path) -> YamlDoc:
    """The file at ``path`` read; ``InputError`` if it is no regular file, is too big, not UTF-8 or not YAML."""
    try:
        data = read_regular(path, MAX_BYTES)
    except (OSError, ValueError, NotRegular, TooLarge) as e:
        why = f"larger than {MAX_BYTES >> 20} MiB" if isinstance(e, TooLarge) else getattr(e, "strerror", None) or e
        raise InputError(f"cannot read the file: {why}", where=str(path)) from None
    try:
        return YamlDoc(path).load(data.decode("utf-8-sig"))
    except UnicodeDecodeError as e:
        session = ": a session file (MCAP), which altl replay reads" if data.startswith(b"\x89MCAP") else ""
        raise InputError(f"not UTF-8 text (byte 0x{data[e.start]:02x}){session}",
                         where=f"{path}:{_line_column(data, e.start)}") from None


def plain_value(text: str, field: str) -> object:
    """One value written on the command line (``--set name=VALUE``), read as in a task file."""
    try:
        return YamlDoc(Path(field)).load(text).data
    except InputError as e:
        raise InputError("no value given" if e.message == "the file is empty" else e.message, field=field) from None
