"""A task (with its domain inlined) as plain JSON data and back, for session files.

The shape follows the YAML task format, with the domain file's content in place of its path, so a
session file is self-contained: it replays without the task files it came from.
"""

from __future__ import annotations

from typing import Any

from altl.core.domain import Action, Criteria, DemoStep, Domain, Expectation, SceneObject, Task, Tile
from altl.errors import InputError, SessionFileError


def domain_to_dict(domain: Domain) -> dict[str, Any]:
    tiles: dict[str, Any] = {"by": domain.tile_by}
    for value, tile in domain.tiles.items():
        tiles[value] = {"width": tile.width_cm, "thickness": tile.thickness_cm}
    return {
        "name": domain.name,
        "attributes": {a: list(values) for a, values in domain.attributes},
        "tiles": tiles,
        "table": {"surface": domain.surface_cm},
        "colors": dict(domain.colors),
        "phrase": list(domain.phrase),
    }


def _object_dict(domain: Domain, obj: SceneObject) -> dict[str, Any]:
    d: dict[str, Any] = {} if obj.id is None else {"id": obj.id}
    d.update(domain.object_values(obj))
    return d


def task_to_dict(task: Task) -> dict[str, Any]:
    d = task.domain
    return {
        "name": task.name,
        "domain": domain_to_dict(d),
        "actions": [
            {
                "label": a.label,
                "criteria": a.criteria.as_mapping(d),
                "expectations": {"mean": list(a.expectation.mean), "std": list(a.expectation.std)},
            }
            for a in task.actions
        ],
        "demonstrations": [
            [{"object": d.object_values(s.obj), "at": list(s.at) if s.at else None} for s in demo]
            for demo in task.demonstrations
        ],
        "scenes": {name: [_object_dict(d, o) for o in objs] for name, objs in task.scenes.items()},
        "options": dict(task.options),
        "source": task.source.name if task.source else None,
    }


def domain_from_dict(data: dict[str, Any]) -> Domain:
    tiles = dict(data["tiles"])
    by = tiles.pop("by")
    return Domain(
        name=data["name"],
        attributes=tuple((a, tuple(v)) for a, v in data["attributes"].items()),
        tile_by=by,
        tiles={v: Tile(t["width"], t["thickness"]) for v, t in tiles.items()},
        surface_cm=float(data["table"]["surface"]),
        colors=dict(data.get("colors") or {}),
        phrase=tuple(data.get("phrase") or ()),
    )


def task_from_dict(data: dict[str, Any]) -> Task:
    """Rebuild a task recorded by ``task_to_dict``; ``SessionFileError`` if it is malformed."""
    try:
        domain = domain_from_dict(data["domain"])
        actions = tuple(
            Action(
                a["label"],
                Criteria.from_mapping(domain, a["criteria"]),
                Expectation(tuple(a["expectations"]["mean"]), tuple(a["expectations"]["std"])),
            )
            for a in data["actions"]
        )
        demos = tuple(
            tuple(
                DemoStep(domain.make_object(s["object"]), tuple(s["at"]) if s.get("at") else None)
                for s in demo
            )
            for demo in data.get("demonstrations", [])
        )
        scenes = {}
        for name, objs in data.get("scenes", {}).items():
            scenes[name] = tuple(
                domain.make_object({k: v for k, v in o.items() if k != "id"}, id=o.get("id")) for o in objs
            )
        return Task(data["name"], domain, actions, demos, scenes, dict(data.get("options") or {}))
    except (KeyError, TypeError, ValueError, AttributeError, InputError) as e:
        raise SessionFileError(f"the recorded task definition is malformed ({type(e).__name__}: {e})") from None
