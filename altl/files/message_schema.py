"""The JSON Schema of each session-file topic, generated from its message dataclass."""

from __future__ import annotations

from typing import Any

from pydantic import TypeAdapter
from pydantic.json_schema import GenerateJsonSchema


class _AllFieldsRequired(GenerateJsonSchema):
    """Marks every field required: messages always carry their full shape, defaults included."""

    def field_is_required(self, field: Any, total: bool) -> bool:
        return True


def schema_for(message_type: type) -> dict[str, Any]:
    """The JSON Schema of a message dataclass, generated from its fields and self-contained.

    ``$ref``s are inlined and every object gets a ``properties`` key (the open-source Foxglove
    Studio's JSON Schema parser follows neither ``$defs`` nor objects without ``properties``).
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
        out = {key: inline(value, seen) for key, value in node.items()}
        if out.get("type") == "object":
            out.setdefault("properties", {})
        return out

    return {"$schema": "https://json-schema.org/draft/2020-12/schema", **inline(raw, ())}
