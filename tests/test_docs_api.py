"""docs/api.md: every ```python block runs, in order and in one namespace, in an empty folder."""

from __future__ import annotations

import re
from pathlib import Path

DOC = Path(__file__).resolve().parent.parent / "docs" / "api.md"


def _blocks() -> list[str]:
    return re.findall(r"^```python\n(.*?)^```", DOC.read_text(), flags=re.S | re.M)


def test_the_page_has_the_promised_examples():
    text = "\n".join(_blocks())
    for needle in ("resolve_task", "OracleTeacher", "NoisyTeacher", "class StrictTeacher", "register_strategy",
                   "run_trials", "read_session_run"):
        assert needle in text, needle


def test_every_python_block_of_the_api_page_runs(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    namespace: dict[str, object] = {"__name__": "api_doc"}
    try:
        for k, block in enumerate(_blocks(), 1):
            exec(compile(block, f"{DOC.name} block {k}", "exec"), namespace)  # noqa: S102 - the doc's own code
    finally:
        from altl.learning.strategies import STRATEGIES

        STRATEGIES.pop("features-first", None)  # the page registers a strategy: other tests must not see it
    assert (tmp_path / "one.mcap").is_file() and (tmp_path / "runs.csv").is_file()

