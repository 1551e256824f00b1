"""Shared by the replay tests: one recorded session, and a copy of a session file edited on the way."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from mcap.reader import make_reader
from mcap.writer import Writer
from typer.testing import CliRunner

from altl.cli.app import app


@pytest.fixture(scope="session")
def paper_session(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The sandwich on its paper scene, seed 2370 (the paper's own path), recorded by ``evaluate``."""
    root = tmp_path_factory.mktemp("rec")
    result = CliRunner().invoke(app, ["evaluate", "sandwich", "--scene", "paper", "--seed", "2370", "--record",
                                      str(root)])
    assert result.exit_code == 0, result.output
    [path] = root.glob("*.mcap")
    return path


def copy_session(src: Path, dst: Path, change: Callable[[str, dict, int], dict] = lambda topic, message, k: message,
                 schema: Callable[[str, Any], Any] = lambda topic, schema: schema,
                 keep: Callable[[str], bool] = lambda topic: True) -> Path:
    """``src`` copied to ``dst`` through mcap's own writer with its schemas, keeping the channels (and
    messages) of the topics ``keep`` keeps; ``change(topic, message, k)`` edits the k-th message of its
    topic and ``schema(topic, parsed)`` a channel's JSON schema."""
    with src.open("rb") as f, dst.open("wb") as out:
        reader, writer = make_reader(f), Writer(out)
        writer.start()
        channels: dict[int, int] = {}
        seen: dict[str, int] = {}
        for sch, channel, message in reader.iter_messages():
            if not keep(channel.topic):
                continue
            if channel.id not in channels:
                data = json.dumps(schema(channel.topic, json.loads(sch.data))).encode()
                channels[channel.id] = writer.register_channel(
                    channel.topic, channel.message_encoding, writer.register_schema(sch.name, sch.encoding, data))
            k = seen[channel.topic] = seen.get(channel.topic, 0) + 1
            payload = change(channel.topic, json.loads(message.data), k)
            writer.add_message(channels[channel.id], log_time=message.log_time, data=json.dumps(payload).encode(),
                               publish_time=message.publish_time, sequence=message.sequence)
        writer.finish()
    return dst


@pytest.fixture
def rewrite() -> Callable[..., Path]:
    """``copy_session``, for a test to call."""
    return copy_session
