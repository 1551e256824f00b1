"""Which message that does not decode is damage, and which a bad write.

A chunk's CRC tells damage from a bad write: a message in a chunk whose CRC checks holds the bytes its
writer wrote, so one that does not decode was written wrong, and the reader refuses it. A message no CRC
vouches for (a file written without chunks, a chunk without a CRC) may have been damaged since: when its
bytes do not decode (not JSON, or not its topic's shape) it is passed over as damage, and counted lost,
as a damaged chunk is. The ``/altl/session`` message is never passed over: nothing replays without it,
so a malformed one is refused wherever it lies.
"""

from __future__ import annotations

import json

from altl.core.version import written_by_newer
from altl.files.message_check import MalformedMessage, NotJson, parse_message

SESSION = "/altl/session"


def undecodable(topic: str, encoding: str, data: bytes, session: bytes | None) -> str | None:
    """Why a message no CRC vouches for does not decode, so that it is damage; ``None`` when it decodes, is the
    session message, or is not JSON by its channel (left out as such). In a file a later altl wrote
    (``session``, the data of its session message, says so) a message that is JSON but not of the shape this
    version knows may be one that version added: not damage, but something to upgrade altl for."""
    if topic == SESSION or encoding != "json":
        return None
    try:
        parse_message(topic, data)
    except NotJson as e:
        return str(e)
    except MalformedMessage as e:
        return None if session is not None and written_by_newer(recorded_version(session)) else str(e)
    return None


def recorded_version(data: bytes) -> object:
    """The ``altl_version`` a session message records, read before the message is checked."""
    try:
        parsed = json.loads(data)
    except (ValueError, RecursionError):
        return None
    return parsed.get("altl_version") if isinstance(parsed, dict) else None
