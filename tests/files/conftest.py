"""What the session-file tests share: the paper's sandwich session as ``altl evaluate --record`` writes it."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from altl.cli.app import app


@pytest.fixture(scope="module")
def paper_session(tmp_path_factory) -> Path:
    """The paper's sandwich session, seed 0, recorded once for a test module (one chunk a message)."""
    root = tmp_path_factory.mktemp("runs")
    result = CliRunner().invoke(app, ["evaluate", "sandwich", "--scene", "paper", "--seed", "0", "--record",
                                      str(root)])
    assert result.exit_code == 0, result.output
    (path,) = root.glob("*.mcap")
    return path
