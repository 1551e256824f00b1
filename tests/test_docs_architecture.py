"""docs/architecture.md: its recipes ("where a change goes") name the places a change really touches."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "architecture.md"


def _recipe(name: str) -> str:
    """The bullet of "Where a change goes" that starts with ``**name**``."""
    doc = DOC.read_text()
    recipes = doc[doc.index("## Where a change goes"):]
    start = recipes.index(f"- **{name}**")
    end = recipes.find("\n- **", start + 1)
    return " ".join(recipes[start:end if end > 0 else None].split())


def test_the_topic_recipe_names_every_place_a_topic_goes():
    recipe = _recipe("A message topic")
    for needle in ("altl/sessions/events.py", "altl/sessions/loop.py", "altl/files/messages.py", "`TOPICS`",
                   "`SCHEMA_NAMES`", "altl/sessions/wire.py", "docs/sessions.md", "`COMPARED`"):
        assert needle in recipe, needle


def test_the_sessions_page_has_a_row_for_every_topic_with_its_schema():
    from altl.files.messages import SCHEMA_NAMES, TOPICS

    page = (ROOT / "docs" / "sessions.md").read_text()
    table = page[page.index("## Topics"):page.index("\n\n", page.index("| topic |"))]
    rows = dict(re.findall(r"^\| `([^`]+)` \| `([^`]+)` \|", table, flags=re.M))
    assert rows == {topic: SCHEMA_NAMES[topic] for topic in TOPICS}


def test_every_file_a_recipe_names_exists():
    doc = DOC.read_text()
    recipes = doc[doc.index("## Where a change goes"):]
    named = set(re.findall(r"`((?:altl|docs|tests|tasks)/[\w/.-]*)`", recipes))
    assert named
    missing = sorted(p for p in named if not (ROOT / p).exists())
    assert not missing, missing


def test_the_teacher_recipe_says_where_a_built_in_teacher_goes_and_names_teacher_id():
    recipe = _recipe("A teacher")
    for needle in ("`TEACHERS`", "altl/teachers/registry.py", "`BUILT_IN`", "`teacher_id`", "`teacher_id_of`"):
        assert needle in recipe, needle
