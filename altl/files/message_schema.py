"""The JSON Schema of each session-file topic, generated from its message dataclass."""

from __future__ import annotations

from typing import Any

from pydantic import TypeAdapter
from pydantic.json_schema import GenerateJsonSchema


class _AllFieldsRequired(GenerateJsonSchema):
    """Marks every field required: messages always carry their full shape, defaults included."""

    def field_is_required(self, field: Any, total: bool) -> bool:
        return True


# What Foxglove's JSON Schema reader understands: one ``type`` a node, ``properties`` of an object,
# ``items`` of an array, ``required``, ``enum`` and ``description``. Everything else is left out.
FOXGLOVE_KEYWORDS = frozenset({"type", "properties", "items", "required", "enum", "description"})


def schema_for(message_type: type) -> dict[str, Any]:
    """The JSON Schema of a message dataclass, generated from its fields, in Foxglove's subset.

    ``$ref``s are inlined, every object gets a ``properties`` key, and a field that may be ``None``
    takes its value's type and is not ``required``: the writer leaves a missing value out rather than
    writing null (Foxglove's reader follows neither ``$defs``, ``anyOf`` nor a ``null`` type).
    Tuples become arrays of their first item's type; bounds, titles and defaults are dropped.

    Raises:
        TypeError: a recursive type, or a field of several non-null types (no single ``type``).
    """
    raw = TypeAdapter(message_type).json_schema(mode="serialization", schema_generator=_AllFieldsRequired)
    defs = raw.pop("$defs", {})

    def inline(node: Any, seen: tuple[str, ...]) -> Any:
        if isinstance(node, list):
            return [inline(item, seen) for item in node]
        if not isinstance(node, dict):
            return node
        node = dict(node)
        if "$ref" in node:
            name = node.pop("$ref").rsplit("/", 1)[-1]
            if name in seen:
                raise TypeError(f"{message_type.__name__}: recursive type {name} cannot be inlined")
            node = {**inline(defs[name], (*seen, name)), **node}
        return {key: inline(value, seen) for key, value in node.items()}

    return {"$schema": "https://json-schema.org/draft/2020-12/schema",
            **_foxglove(inline(raw, ()), message_type.__name__)}


def _nullable(node: dict[str, Any]) -> bool:
    return any(v.get("type") == "null" for v in node.get("anyOf", ()))


def _foxglove(node: dict[str, Any], where: str) -> dict[str, Any]:
    """``node`` (refs inlined) in Foxglove's subset of JSON Schema."""
    if "anyOf" in node:
        variants = [v for v in node["anyOf"] if v.get("type") != "null"]
        if len(variants) != 1:
            raise TypeError(f"{where}: a field of several types has no single JSON Schema type")
        extra = {k: v for k, v in node.items() if k != "anyOf"}
        node = {**variants[0], **{k: v for k, v in extra.items() if k == "description"}}
    out: dict[str, Any] = {k: v for k, v in node.items() if k in FOXGLOVE_KEYWORDS}
    if "prefixItems" in node and "items" not in node:
        out["items"] = node["prefixItems"][0]
    if out.get("type") == "object":
        props = node.get("properties", {})
        out["properties"] = {name: _foxglove(p, f"{where}.{name}") for name, p in props.items()}
        out["required"] = [name for name in node.get("required", ()) if not _nullable(props.get(name, {}))]
    if "items" in out:
        out["items"] = _foxglove(out["items"], f"{where}[]")
    return out
