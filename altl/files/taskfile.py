"""YAML → validated ``Domain`` and ``Task`` (design §2), every error located as ``file:line:column``.

The node tree and its typed readers are in ``altl.files.yamlnodes``; this module knows the two formats.
Nothing but ``InputError`` leaves ``load_*``.
"""

from __future__ import annotations

import re
from dataclasses import fields
from pathlib import Path

from yaml.nodes import MappingNode, Node, ScalarNode

from altl.core.domain import Action, Criteria, DemoStep, Domain, Expectation, SceneObject, Task, Tile
from altl.core.options import Options
from altl.errors import InputError
from altl.files.yamlnodes import NULL, YamlDoc, is_path, join_field, read_yaml, shown

__all__ = [
    "bundled_task_paths",
    "bundled_tasks_dir",
    "load_any",
    "load_domain",
    "load_task",
    "resolve_task",
]

# Keys an object or demonstration step may carry besides its attributes: no attribute may be named so.
_RESERVED = ("id", "object", "at")
_OPTION_NAMES = {f.name for f in fields(Options)}


# -- public API ------------------------------------------------------------------------------------
def load_domain(path: str | Path) -> Domain:
    """Read and validate a domain file (attributes, tiles, table, colours, phrase order)."""
    return _build_domain(read_yaml(Path(path)))


def load_task(path: str | Path) -> Task:
    """Read and validate a task file and the domain file it names (relative to the task file)."""
    return _build_task(read_yaml(Path(path)))


def load_any(path: str | Path) -> Domain | Task:
    """Read a task file (it has ``actions``) or a domain file (it has ``attributes``), for ``validate``."""
    doc = read_yaml(Path(path))
    keys = doc.top_keys()
    if "actions" in keys:
        return _build_task(doc)
    if "attributes" in keys:
        return _build_domain(doc)
    doc.fail(doc.root, "", "neither a task file (no 'actions' key) nor a domain file (no 'attributes' key)")


def bundled_tasks_dir() -> Path:
    """The bundled ``tasks/`` folder: the repository's in a source checkout, else ``altl/_tasks``."""
    package = Path(__file__).resolve().parent.parent  # altl/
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
    if is_path(path, "file"):
        return path
    if is_path(path, "dir"):
        raise InputError("is a folder, not a task file", where=name_or_path)
    stem = name_or_path.removesuffix(".yaml")
    if re.fullmatch(r"[\w.-]+", stem) and is_path(folder / f"{stem}.yaml", "file"):
        return folder / f"{stem}.yaml"
    names = ", ".join(p.stem for p in bundled_task_paths()) or "none"
    raise InputError(f"no such task file, and no bundled task of that name (bundled: {names})",
                     where=name_or_path)


# -- reading nodes -----------------------------------------------------------------------------------

# -- domain files ------------------------------------------------------------------------------------
def _build_domain(doc: YamlDoc) -> Domain:
    keys = doc.top_keys()
    if "attributes" not in keys and "actions" in keys:
        doc.fail(doc.root, "attributes", "this is a task file, not a domain file (it has no 'attributes')")
    top = doc.mapping(doc.root, "", ("name", "attributes", "tiles", "table"), ("colors", "phrase"))
    name = doc.string(top["name"][1], "name")

    attributes: list[tuple[str, tuple[str, ...]]] = []
    node = top["attributes"][1]
    for attr, (key, value) in doc.mapping(node, "attributes", optional=None).items():
        field = join_field("attributes", attr)
        doc.string(key, field, word=True)
        if attr in _RESERVED:
            doc.fail(key, field, f"{', '.join(map(repr, _RESERVED))} are reserved keys of objects, "
                                 "not attribute names")
        values: list[str] = []
        for i, item in enumerate(doc.sequence(value, field)):
            text = doc.string(item, join_field(field, i), word=True)
            if text in values:
                doc.fail(item, join_field(field, i), f"{text!r} is listed twice")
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
        field = join_field("tiles", value)
        if value == "by":
            continue
        if value not in by_values:
            doc.fail(key, field, f"{value!r} is not a value of {by} ({', '.join(by_values)})")
        g = doc.mapping(geometry, field, ("width", "thickness"))
        tiles[value] = Tile(width_cm=doc.number(g["width"][1], join_field(field, "width"), positive=True),
                            thickness_cm=doc.number(g["thickness"][1], join_field(field, "thickness"),
                                                    positive=True))
    missing = [v for v in by_values if v not in tiles]
    if missing:
        doc.fail(node, join_field("tiles", missing[0]), f"no tile geometry for {by} {', '.join(missing)}")

    table = doc.mapping(top["table"][1], "table", ("surface",))
    surface = doc.number(table["surface"][1], "table.surface")

    colors: dict[str, str] = {}
    if "colors" in top:
        every_value = {v for _, vs in attributes for v in vs}
        for value, (key, color) in doc.mapping(top["colors"][1], "colors", optional=None).items():
            field = join_field("colors", value)
            if value not in every_value:
                doc.fail(key, field, "not a value of any attribute")
            if isinstance(color, ScalarNode) and color.tag == NULL:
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
            attr = doc.string(item, join_field("phrase", i))
            if attr not in names or attr in phrase:
                doc.fail(item, join_field("phrase", i), f"{attr!r} is not an attribute or is named twice")
            phrase.append(attr)
        left = [a for a in names if a not in phrase]
        if left:
            doc.fail(node, "phrase", f"must name every attribute once; it lacks {', '.join(left)}")

    with doc.located(doc.root, ""):
        return Domain(name=name, attributes=tuple(attributes), tile_by=by, tiles=tiles,
                      surface_cm=surface, colors=colors, phrase=tuple(phrase))


# -- task files --------------------------------------------------------------------------------------
def _build_task(doc: YamlDoc) -> Task:
    keys = doc.top_keys()
    if "actions" not in keys and "attributes" in keys:
        doc.fail(doc.root, "actions", "this is a domain file, not a task file (it has no 'actions')")
    top = doc.mapping(doc.root, "", ("name", "domain", "actions"), ("demonstrations", "scenes", "options"))
    name = doc.string(top["name"][1], "name")

    node = top["domain"][1]
    domain_path = doc.path.parent / doc.string(node, "domain")
    if not is_path(domain_path, "file"):
        doc.fail(node, "domain", f"domain file not found: {domain_path}")
    domain = load_domain(domain_path)

    options, settings = _options(doc, top["options"][1]) if "options" in top else ({}, Options())

    node = top["actions"][1]
    action_nodes = doc.sequence(node, "actions")
    if not action_nodes:
        doc.fail(node, "actions", "a task needs at least one action")
    actions: list[Action] = []
    for i, action_node in enumerate(action_nodes):
        action = _action(doc, domain, action_node, join_field("actions", i), settings.allow_empty)
        for j, other in enumerate(actions):
            if other.label == action.label:
                doc.fail(action_node, join_field(join_field("actions", i), "label"),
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


def _options(doc: YamlDoc, node: Node) -> tuple[dict[str, object], Options]:
    """The raw overrides (kept for the task), and the defaults with them applied (to check them now)."""
    entries = doc.mapping(node, "options", optional=None)
    raw = {name: doc.plain(value, join_field("options", name)) for name, (_, value) in entries.items()}
    try:
        return raw, Options().with_overrides(raw)
    except InputError as e:
        name = (e.field or "").removeprefix("options.")
        at = node
        if name in entries:  # an unknown option is the key's fault, a bad value the value's
            at = entries[name][1] if name in _OPTION_NAMES else entries[name][0]
        raise InputError(e.message, where=doc.where(at), field=e.field) from None


def _value(doc: YamlDoc, domain: Domain, key: Node, node: Node, field: str, attr: str, also: str = "") -> str:
    """The value ``node`` gives attribute ``attr`` (named by ``key``): both must be in the domain."""
    if attr not in domain.names:
        doc.fail(key, field, f"unknown attribute (the domain has {', '.join(domain.names)}{also})")
    value = doc.string(node, field)
    values = domain.values(attr)
    if value not in values:
        doc.fail(node, field, f"{value!r} is not a value of {attr} ({', '.join(values)})")
    return value


def _action(doc: YamlDoc, domain: Domain, node: Node, field: str, allow_empty: bool) -> Action:
    entries = doc.mapping(node, field, ("label", "criteria", "expectations"))
    label = doc.string(entries["label"][1], join_field(field, "label"))
    criteria_field = join_field(field, "criteria")
    criteria_node = entries["criteria"][1]
    criteria = {
        attr: _value(doc, domain, key, value, join_field(criteria_field, attr), attr)
        for attr, (key, value) in doc.mapping(criteria_node, criteria_field, optional=None).items()
    }
    if not criteria and not allow_empty:
        doc.fail(criteria_node, criteria_field, "empty criteria accept any object; the learner can only "
                                                "learn that with options: {allow_empty: true}")
    ex_field = join_field(field, "expectations")
    ex = doc.mapping(entries["expectations"][1], ex_field, ("mean", "std"))
    mean = doc.pair(ex["mean"][1], join_field(ex_field, "mean"))
    std = doc.pair(ex["std"][1], join_field(ex_field, "std"), positive=True)
    return Action(label=label, criteria=Criteria.from_mapping(domain, criteria),
                  expectation=Expectation(mean=mean, std=std))


def _object(doc: YamlDoc, domain: Domain, node: Node, field: str,
            extra: str) -> tuple[SceneObject, Node | None]:
    """An object written as a mapping of attributes, as ``{object: "small blue rectangle"}`` or (for a
    demonstration step, ``extra == "at"``) as that string alone; also returns the ``extra`` key's node."""
    if extra == "at" and isinstance(node, ScalarNode):
        text = doc.string(node, field)
        with doc.located(node, field):
            return domain.parse_object(text), None
    if not isinstance(node, MappingNode):
        kind = "an object like 'small blue rectangle' or a mapping" if extra == "at" else "a mapping"
        doc.fail(node, field, f"expected {kind}, got {shown(node)}")
    entries = doc.mapping(node, field, optional=None)
    extra_node = entries.pop(extra)[1] if extra in entries else None
    if "object" in entries:
        key, value = entries.pop("object")
        if entries:
            other, (other_key, _) = next(iter(entries.items()))
            doc.fail(other_key, join_field(field, other), "give either 'object' or the attributes, not both")
        text = doc.string(value, join_field(field, "object"))
        with doc.located(value, join_field(field, "object")):
            return domain.parse_object(text), extra_node
    also = f"; an object may also have '{extra}' or 'object'"
    values = {attr: _value(doc, domain, key, value, join_field(field, attr), attr, also)
              for attr, (key, value) in entries.items()}
    missing = [a for a in domain.names if a not in values]
    if missing:
        doc.fail(node, join_field(field, missing[0]), f"the object lacks {', '.join(missing)}")
    return domain.make_object(values), extra_node


def _demonstrations(doc: YamlDoc, domain: Domain, actions: list[Action],
                    node: Node) -> tuple[tuple[DemoStep, ...], ...]:
    demos = []
    for d, demo_node in enumerate(doc.sequence(node, "demonstrations")):
        field = join_field("demonstrations", d)
        step_nodes = doc.sequence(demo_node, field)
        if len(step_nodes) != len(actions):
            doc.fail(demo_node, field, f"has {len(step_nodes)} steps, but the task has {len(actions)} "
                                       "actions (one step per action, in execution order)")
        steps = []
        for s, (step_node, action) in enumerate(zip(step_nodes, actions, strict=True)):
            step_field = join_field(field, s)
            obj, at_node = _object(doc, domain, step_node, step_field, "at")
            at = doc.pair(at_node, join_field(step_field, "at")) if at_node is not None else None
            if not action.criteria.accepts(obj):
                doc.fail(step_node, step_field,
                         f"{domain.describe(obj)} does not meet the criteria of {action.label!r} "
                         f"({action.criteria.describe(domain)}): the simulated teacher would contradict "
                         "itself")
            steps.append(DemoStep(obj=obj, at=at))
        demos.append(tuple(steps))
    return tuple(demos)


def _scenes(doc: YamlDoc, domain: Domain, actions: list[Action],
            node: Node) -> dict[str, tuple[SceneObject, ...]]:
    scenes: dict[str, tuple[SceneObject, ...]] = {}
    for name, (key, value) in doc.mapping(node, "scenes", optional=None).items():
        field = join_field("scenes", name)
        doc.string(key, field)
        if name == "random":
            doc.fail(key, field, "'random' is reserved: --scene random draws a fresh scene")
        items = doc.sequence(value, field)
        if not items:
            doc.fail(value, field, "a scene needs at least one object")
        objects: list[SceneObject] = []
        ids: dict[int, Node] = {}
        for j, item in enumerate(items):
            obj, id_node = _object(doc, domain, item, join_field(field, j), "id")
            id_field = join_field(join_field(field, j), "id")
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
