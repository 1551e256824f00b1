"""docs/options.md lists every option with its real default, and names every legacy value."""

from __future__ import annotations

import re
from pathlib import Path

from altl.core.options import LEGACY_VALUES, Options

DOC = (Path(__file__).resolve().parents[2] / "docs" / "options.md").read_text()


def _rows() -> dict[str, str]:
    """option → its default, as the table writes them."""
    return {m[1]: m[2] for m in re.finditer(r"^\| `(\w+)` \| ([^|]+?) \|", DOC, flags=re.M)}


def test_every_option_is_in_the_table_with_its_default():
    rows = _rows()
    defaults = Options().to_dict()
    assert set(rows) == set(defaults)
    for name, value in defaults.items():
        written = rows[name]
        if isinstance(value, bool):
            assert written == str(value).lower(), name
        elif isinstance(value, int | float):
            assert float(written) == value, name
        elif isinstance(value, list):
            assert [float(v) for v in written.strip("[]").split(",")] == value, name
        else:
            assert written == value, name


def test_the_values_old_session_files_replay_with_are_named():
    legacy = " ".join(DOC[DOC.index("**Options added after a session was recorded.**"):].split())
    for name, value in LEGACY_VALUES.items():
        assert f"`{name}` (`{value}`)" in legacy, name
