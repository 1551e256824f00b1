"""YAML → validated ``Domain`` and ``Task`` (design §2), every error located as ``file:line:column``.

A file is only *composed* into PyYAML's node tree, never constructed by PyYAML: every value is read off
its node, so an error can point at the node it is about. Two PyYAML traps are closed on the way:
duplicate keys (PyYAML silently keeps the last one) are caught on the tree, and plain scalars are
resolved by YAML 1.2's core schema, so ``no``/``yes``/``on``/``off`` stay strings (YAML 1.1 reads a
value named ``no`` as ``False``). Nothing but ``InputError`` leaves ``load_*``.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import fields
from pathlib import Path
from typing import ClassVar, NoReturn

import yaml
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from altl.domain import Action, Criteria, DemoStep, Domain, Expectation, SceneObject, Task, Tile
from altl.errors import InputError
from altl.options import Options

__all__ = [
    "bundled_task_paths",
    "bundled_tasks_dir",
    "load_any",
    "load_domain",
    "load_task",
    "resolve_task",
]

_T = "tag:yaml.org,2002:"
_STR, _INT, _FLOAT, _BOOL, _NULL = (_T + t for t in ("str", "int", "float", "bool", "null"))
_KNOWN_TAGS = {_STR, _INT, _FLOAT, _BOOL, _NULL, _T + "seq", _T + "map"}
# Keys an object or demonstration step may carry besides its attributes: no attribute may be named so.
_RESERVED = ("id", "object", "at")
_OPTION_NAMES = {f.name for f in fields(Options)}
_MAX_DEPTH = 32  # for options values; aliases can make a node contain itself


class _StrictLoader(yaml.SafeLoader):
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
    _StrictLoader.add_implicit_resolver(_tag, re.compile(f"^(?:{_regexp})$"), list(_first))
del _tag, _regexp, _first


# -- public API ------------------------------------------------------------------------------------
def load_domain(path: str | Path) -> Domain:
    """Read and validate a domain file (attributes, tiles, table, colours, phrase order)."""
    return _build_domain(_read(Path(path)))


def load_task(path: str | Path) -> Task:
    """Read and validate a task file and the domain file it names (relative to the task file)."""
    return _build_task(_read(Path(path)))


def load_any(path: str | Path) -> Domain | Task:
    """Read a task file (it has ``actions``) or a domain file (it has ``attributes``), for ``validate``."""
    doc = _read(Path(path))
    keys = doc.top_keys()
    if "actions" in keys:
        return _build_task(doc)
    if "attributes" in keys:
        return _build_domain(doc)
    doc.fail(doc.root, "", "neither a task file (no 'actions' key) nor a domain file (no 'attributes' key)")


def bundled_tasks_dir() -> Path:
    """The bundled ``tasks/`` folder: the repository's in a source checkout, else ``altl/_tasks``."""
    package = Path(__file__).resolve().parent
    checkout = package.parent / "tasks"
    if (checkout / "domains").is_dir():
        return checkout
    return package / "_tasks"


def bundled_task_paths() -> list[Path]:
    """The bundled task files (``*.yaml`` beside ``domains/``), sorted by name."""
    folder = bundled_tasks_dir()
    return sorted(p for p in folder.glob("*.yaml") if p.is_file()) if folder.is_dir() else []


def resolve_task(name_or_path: str | None) -> Path:
    """The task file meant by a command-line TASK: None → the bundled sandwich, a path, or a bundled name."""
    folder = bundled_tasks_dir()
    if name_or_path is None:
        return folder / "sandwich.yaml"
    path = Path(name_or_path)
    if _is(path, "file"):
        return path
    if _is(path, "dir"):
        raise InputError("is a folder, not a task file", where=name_or_path)
    stem = name_or_path.removesuffix(".yaml")
    if re.fullmatch(r"[\w.-]+", stem) and _is(folder / f"{stem}.yaml", "file"):
        return folder / f"{stem}.yaml"
    names = ", ".join(p.stem for p in bundled_task_paths()) or "none"
    raise InputError(f"no such task file, and no bundled task of that name (bundled: {names})",
                     where=name_or_path)


# -- reading nodes -----------------------------------------------------------------------------------
def _is(path: Path, kind: str) -> bool:
    # Path.is_file raises on some OS errors (a name too long); to a user that is "not there".
    try:
        return path.is_file() if kind == "file" else path.is_dir()
    except (OSError, ValueError):
        return False


def _read(path: Path) -> _Doc:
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
        loader = _StrictLoader(text)
        return _Doc(path, loader.get_single_node())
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


def _join(field: str, key: str | int) -> str:
    if isinstance(key, int):
        return f"{field}[{key}]"
    return f"{field}.{key}" if field else key


def _shown(node: Node) -> str:
    if isinstance(node, SequenceNode):
        return "a list"
    if isinstance(node, MappingNode):
        return "a mapping"
    if node.tag == _NULL:
        return "nothing"
    text = node.value if len(node.value) <= 40 else node.value[:37] + "..."
    return text if node.tag in (_INT, _FLOAT, _BOOL) else repr(text)


class _Doc:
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
            self.fail(self.root, "", f"expected a mapping at the top level, got {_shown(self.root)}")
        return {k.value for k, _ in self.root.value if isinstance(k, ScalarNode)}

    def _tag(self, node: Node, field: str) -> None:
        if node.tag not in _KNOWN_TAGS:
            self.fail(node, field, f"unsupported YAML tag {node.tag}")

    def mapping(self, node: Node, field: str, required: Sequence[str] = (),
                optional: Sequence[str] | None = ()) -> dict[str, tuple[Node, Node]]:
        """``{key: (key node, value node)}`` in file order; ``optional=None`` admits any key."""
        self._tag(node, field)
        if not isinstance(node, MappingNode):
            self.fail(node, field, f"expected a mapping, got {_shown(node)}")
        entries: dict[str, tuple[Node, Node]] = {}
        for key, value in node.value:
            if not isinstance(key, ScalarNode) or key.tag not in _KNOWN_TAGS:
                self.fail(key, field, "a key must be a plain word")
            name = self._text(key, field)
            if name in entries:
                first = entries[name][0].start_mark.line + 1
                self.fail(key, _join(field, name), f"duplicate key {name!r} (first at line {first})")
            entries[name] = (key, value)
        if optional is not None:
            allowed = [*required, *optional]
            for name, (key, _) in entries.items():
                if name not in allowed:
                    self.fail(key, _join(field, name), f"unknown key (expected {', '.join(allowed)})")
        for name in required:
            if name not in entries:
                self.fail(node, _join(field, name), "required key is missing")
        return entries

    def sequence(self, node: Node, field: str) -> list[Node]:
        self._tag(node, field)
        if not isinstance(node, SequenceNode):
            self.fail(node, field, f"expected a list, got {_shown(node)}")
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
            self.fail(node, field, f"expected a string, got {_shown(node)}{hint}")
        text = self._text(node, field)
        if not text.strip():
            self.fail(node, field, "must not be empty")
        if word and re.search(r"\s", text):
            self.fail(node, field, f"must be one word, got {text!r}")
        return text

    def number(self, node: Node, field: str, *, positive: bool = False) -> float:
        self._tag(node, field)
        if not isinstance(node, ScalarNode) or node.tag not in (_INT, _FLOAT):
            self.fail(node, field, f"expected a number, got {_shown(node)}")
        text = node.value.lower()
        if text.endswith(".inf") or text == ".nan":
            self.fail(node, field, f"must be a finite number, got {node.value}")
        try:
            value = float(text)
        except ValueError:  # an explicit tag: !!float abc
            self.fail(node, field, f"expected a number, got {_shown(node)}")
        if not math.isfinite(value):
            self.fail(node, field, f"must be a finite number, got {node.value}")
        if positive and value <= 0:
            self.fail(node, field, f"must be positive, got {node.value}")
        return value

    def integer(self, node: Node, field: str, *, positive: bool = False) -> int:
        self._tag(node, field)
        if not isinstance(node, ScalarNode) or node.tag != _INT:
            self.fail(node, field, f"expected a whole number, got {_shown(node)}")
        try:
            value = int(node.value)
        except ValueError:  # an explicit tag (!!int abc), or more digits than Python converts
            self.fail(node, field, f"expected a whole number, got {_shown(node)}")
        if positive and value <= 0:
            self.fail(node, field, f"must be positive, got {node.value}")
        return value

    def pair(self, node: Node, field: str, *, positive: bool = False) -> tuple[float, float]:
        items = self.sequence(node, field)
        if len(items) != 2:
            self.fail(node, field, f"expected a list of two numbers [x, z], got {len(items)} items")
        x, z = (self.number(n, _join(field, i), positive=positive) for i, n in enumerate(items))
        return (x, z)

    def plain(self, node: Node, field: str, depth: int = 0) -> object:
        """Plain Python data (for ``options``): str, int, float, bool, None, list, dict."""
        self._tag(node, field)
        if depth > _MAX_DEPTH:
            self.fail(node, field, "nested too deeply")
        if isinstance(node, SequenceNode):
            return [self.plain(n, _join(field, i), depth + 1) for i, n in enumerate(node.value)]
        if isinstance(node, MappingNode):
            entries = self.mapping(node, field, optional=None)
            return {k: self.plain(v, _join(field, k), depth + 1) for k, (_, v) in entries.items()}
        if node.tag == _NULL:
            return None
        if node.tag == _BOOL:
            return node.value.lower() == "true"
        if node.tag == _INT:
            return self.integer(node, field)
        if node.tag == _FLOAT:
            return self.number(node, field)
        return self._text(node, field)


# -- domain files ------------------------------------------------------------------------------------
def _build_domain(doc: _Doc) -> Domain:
    keys = doc.top_keys()
    if "attributes" not in keys and "actions" in keys:
        doc.fail(doc.root, "attributes", "this is a task file, not a domain file (it has no 'attributes')")
    top = doc.mapping(doc.root, "", ("name", "attributes", "tiles", "table"), ("colors", "phrase"))
    name = doc.string(top["name"][1], "name")

    attributes: list[tuple[str, tuple[str, ...]]] = []
    node = top["attributes"][1]
    for attr, (key, value) in doc.mapping(node, "attributes", optional=None).items():
        field = _join("attributes", attr)
        doc.string(key, field, word=True)
        if attr in _RESERVED:
            doc.fail(key, field, f"{', '.join(map(repr, _RESERVED))} are reserved keys of objects, "
                                 "not attribute names")
        values: list[str] = []
        for i, item in enumerate(doc.sequence(value, field)):
            text = doc.string(item, _join(field, i), word=True)
            if text in values:
                doc.fail(item, _join(field, i), f"{text!r} is listed twice")
            values.append(text)
        if not values:
            doc.fail(value, field, "an attribute needs at least one value")
        attributes.append((attr, tuple(values)))
    if not attributes:
        doc.fail(node, "attributes", "a domain needs at least one attribute")
    names = [a for a, _ in attributes]

    node = top["tiles"][1]
    tiles_entries = doc.mapping(node, "tiles", optional=None)
    if "by" not in tiles_entries:
        doc.fail(node, "tiles.by", "required key is missing (the attribute whose value picks the geometry)")
    by = doc.string(tiles_entries["by"][1], "tiles.by")
    if by not in names:
        doc.fail(tiles_entries["by"][1], "tiles.by", f"{by!r} is not an attribute ({', '.join(names)})")
    by_values = dict(attributes)[by]
    tiles: dict[str, Tile] = {}
    for value, (key, geometry) in tiles_entries.items():
        field = _join("tiles", value)
        if value == "by":
            continue
        if value not in by_values:
            doc.fail(key, field, f"{value!r} is not a value of {by} ({', '.join(by_values)})")
        g = doc.mapping(geometry, field, ("width", "thickness"))
        tiles[value] = Tile(width_cm=doc.number(g["width"][1], _join(field, "width"), positive=True),
                            thickness_cm=doc.number(g["thickness"][1], _join(field, "thickness"),
                                                    positive=True))
    missing = [v for v in by_values if v not in tiles]
    if missing:
        doc.fail(node, _join("tiles", missing[0]), f"no tile geometry for {by} {', '.join(missing)}")

    table = doc.mapping(top["table"][1], "table", ("surface",))
    surface = doc.number(table["surface"][1], "table.surface")

    colors: dict[str, str] = {}
    if "colors" in top:
        every_value = {v for _, vs in attributes for v in vs}
        for value, (key, color) in doc.mapping(top["colors"][1], "colors", optional=None).items():
            field = _join("colors", value)
            if value not in every_value:
                doc.fail(key, field, "not a value of any attribute")
            if isinstance(color, ScalarNode) and color.tag == _NULL:
                doc.fail(color, field, 'expected a colour like "#d62728" in quotes (an unquoted # starts '
                                       "a YAML comment)")
            text = doc.string(color, field)
            if not re.fullmatch(r"#[0-9a-fA-F]{6}", text):
                doc.fail(color, field, f'expected a colour like "#d62728", got {text!r}')
            colors[value] = text

    phrase: list[str] = []
    if "phrase" in top:
        node = top["phrase"][1]
        for i, item in enumerate(doc.sequence(node, "phrase")):
            attr = doc.string(item, _join("phrase", i))
            if attr not in names or attr in phrase:
                doc.fail(item, _join("phrase", i), f"{attr!r} is not an attribute or is named twice")
            phrase.append(attr)
        left = [a for a in names if a not in phrase]
        if left:
            doc.fail(node, "phrase", f"must name every attribute once; it lacks {', '.join(left)}")

    with doc.located(doc.root, ""):
        return Domain(name=name, attributes=tuple(attributes), tile_by=by, tiles=tiles,
                      surface_cm=surface, colors=colors, phrase=tuple(phrase))


# -- task files --------------------------------------------------------------------------------------
def _build_task(doc: _Doc) -> Task:
    keys = doc.top_keys()
    if "actions" not in keys and "attributes" in keys:
        doc.fail(doc.root, "actions", "this is a domain file, not a task file (it has no 'actions')")
    top = doc.mapping(doc.root, "", ("name", "domain", "actions"), ("demonstrations", "scenes", "options"))
    name = doc.string(top["name"][1], "name")

    node = top["domain"][1]
    domain_path = doc.path.parent / doc.string(node, "domain")
    if not _is(domain_path, "file"):
        doc.fail(node, "domain", f"domain file not found: {domain_path}")
    domain = load_domain(domain_path)

    options, settings = _options(doc, top["options"][1]) if "options" in top else ({}, Options())

    node = top["actions"][1]
    action_nodes = doc.sequence(node, "actions")
    if not action_nodes:
        doc.fail(node, "actions", "a task needs at least one action")
    actions: list[Action] = []
    for i, action_node in enumerate(action_nodes):
        action = _action(doc, domain, action_node, _join("actions", i), settings.allow_empty)
        for j, other in enumerate(actions):
            if other.label == action.label:
                doc.fail(action_node, _join(_join("actions", i), "label"),
                         f"label {action.label!r} is also that of actions[{j}]")
        actions.append(action)

    demos = _demonstrations(doc, domain, actions, top["demonstrations"][1]) if "demonstrations" in top else ()
    scenes = _scenes(doc, domain, actions, top["scenes"][1]) if "scenes" in top else {}
    try:
        source = doc.path.resolve()
    except (OSError, RuntimeError):
        source = doc.path.absolute()
    with doc.located(doc.root, ""):
        return Task(name=name, domain=domain, actions=tuple(actions), demonstrations=demos,
                    scenes=scenes, options=options, source=source)


def _options(doc: _Doc, node: Node) -> tuple[dict[str, object], Options]:
    """The raw overrides (kept for the task), and the defaults with them applied (to check them now)."""
    entries = doc.mapping(node, "options", optional=None)
    raw = {name: doc.plain(value, _join("options", name)) for name, (_, value) in entries.items()}
    try:
        return raw, Options().with_overrides(raw)
    except InputError as e:
        name = (e.field or "").removeprefix("options.")
        at = node
        if name in entries:  # an unknown option is the key's fault, a bad value the value's
            at = entries[name][1] if name in _OPTION_NAMES else entries[name][0]
        raise InputError(e.message, where=doc.where(at), field=e.field) from None


def _value(doc: _Doc, domain: Domain, key: Node, node: Node, field: str, attr: str, also: str = "") -> str:
    """The value ``node`` gives attribute ``attr`` (named by ``key``): both must be in the domain."""
    if attr not in domain.names:
        doc.fail(key, field, f"unknown attribute (the domain has {', '.join(domain.names)}{also})")
    value = doc.string(node, field)
    values = domain.values(attr)
    if value not in values:
        doc.fail(node, field, f"{value!r} is not a value of {attr} ({', '.join(values)})")
    return value


def _action(doc: _Doc, domain: Domain, node: Node, field: str, allow_empty: bool) -> Action:
    entries = doc.mapping(node, field, ("label", "criteria", "expectations"))
    label = doc.string(entries["label"][1], _join(field, "label"))
    criteria_field = _join(field, "criteria")
    criteria_node = entries["criteria"][1]
    criteria = {
        attr: _value(doc, domain, key, value, _join(criteria_field, attr), attr)
        for attr, (key, value) in doc.mapping(criteria_node, criteria_field, optional=None).items()
    }
    if not criteria and not allow_empty:
        doc.fail(criteria_node, criteria_field, "empty criteria accept any object; the learner can only "
                                                "learn that with options: {allow_empty: true}")
    ex_field = _join(field, "expectations")
    ex = doc.mapping(entries["expectations"][1], ex_field, ("mean", "std"))
    mean = doc.pair(ex["mean"][1], _join(ex_field, "mean"))
    std = doc.pair(ex["std"][1], _join(ex_field, "std"), positive=True)
    return Action(label=label, criteria=Criteria.from_mapping(domain, criteria),
                  expectation=Expectation(mean=mean, std=std))


def _object(doc: _Doc, domain: Domain, node: Node, field: str,
            extra: str) -> tuple[SceneObject, Node | None]:
    """An object written as a mapping of attributes, as ``{object: "small blue rectangle"}`` or (for a
    demonstration step, ``extra == "at"``) as that string alone; also returns the ``extra`` key's node."""
    if extra == "at" and isinstance(node, ScalarNode):
        text = doc.string(node, field)
        with doc.located(node, field):
            return domain.parse_object(text), None
    if not isinstance(node, MappingNode):
        kind = "an object like 'small blue rectangle' or a mapping" if extra == "at" else "a mapping"
        doc.fail(node, field, f"expected {kind}, got {_shown(node)}")
    entries = doc.mapping(node, field, optional=None)
    extra_node = entries.pop(extra)[1] if extra in entries else None
    if "object" in entries:
        key, value = entries.pop("object")
        if entries:
            other, (other_key, _) = next(iter(entries.items()))
            doc.fail(other_key, _join(field, other), "give either 'object' or the attributes, not both")
        text = doc.string(value, _join(field, "object"))
        with doc.located(value, _join(field, "object")):
            return domain.parse_object(text), extra_node
    also = f"; an object may also have '{extra}' or 'object'"
    values = {attr: _value(doc, domain, key, value, _join(field, attr), attr, also)
              for attr, (key, value) in entries.items()}
    missing = [a for a in domain.names if a not in values]
    if missing:
        doc.fail(node, _join(field, missing[0]), f"the object lacks {', '.join(missing)}")
    return domain.make_object(values), extra_node


def _demonstrations(doc: _Doc, domain: Domain, actions: list[Action],
                    node: Node) -> tuple[tuple[DemoStep, ...], ...]:
    demos = []
    for d, demo_node in enumerate(doc.sequence(node, "demonstrations")):
        field = _join("demonstrations", d)
        step_nodes = doc.sequence(demo_node, field)
        if len(step_nodes) != len(actions):
            doc.fail(demo_node, field, f"has {len(step_nodes)} steps, but the task has {len(actions)} "
                                       "actions (one step per action, in execution order)")
        steps = []
        for s, (step_node, action) in enumerate(zip(step_nodes, actions, strict=True)):
            step_field = _join(field, s)
            obj, at_node = _object(doc, domain, step_node, step_field, "at")
            at = doc.pair(at_node, _join(step_field, "at")) if at_node is not None else None
            if not action.criteria.accepts(obj):
                doc.fail(step_node, step_field,
                         f"{domain.describe(obj)} does not meet the criteria of {action.label!r} "
                         f"({action.criteria.describe(domain)}): the simulated teacher would contradict "
                         "itself")
            steps.append(DemoStep(obj=obj, at=at))
        demos.append(tuple(steps))
    return tuple(demos)


def _scenes(doc: _Doc, domain: Domain, actions: list[Action],
            node: Node) -> dict[str, tuple[SceneObject, ...]]:
    scenes: dict[str, tuple[SceneObject, ...]] = {}
    for name, (key, value) in doc.mapping(node, "scenes", optional=None).items():
        field = _join("scenes", name)
        doc.string(key, field)
        if name == "random":
            doc.fail(key, field, "'random' is reserved: --scene random draws a fresh scene")
        items = doc.sequence(value, field)
        if not items:
            doc.fail(value, field, "a scene needs at least one object")
        objects: list[SceneObject] = []
        ids: dict[int, Node] = {}
        for j, item in enumerate(items):
            obj, id_node = _object(doc, domain, item, _join(field, j), "id")
            id_field = _join(_join(field, j), "id")
            if id_node is None:
                doc.fail(item, id_field, "required key is missing (every scene object has an id)")
            oid = doc.integer(id_node, id_field, positive=True)
            if oid in ids:
                doc.fail(id_node, id_field, f"id {oid} is used twice in scene {name!r} "
                                            f"(first at line {ids[oid].start_mark.line + 1})")
            ids[oid] = id_node
            objects.append(obj.with_id(oid))
        for action in actions:
            if not any(action.criteria.accepts(o) for o in objects):
                doc.fail(key, field, f"scene {name!r} is unsatisfiable: no object in it meets the criteria "
                                     f"of {action.label!r} ({action.criteria.describe(domain)})")
        scenes[name] = tuple(objects)
    return scenes
