"""Session logs: the JSONL event vocabulary, an append-only writer, a tolerant loader."""

from __future__ import annotations

from assistant.sessions.events import EVENT_TYPES, SCHEMA_VERSION, STAGES, make_event
from assistant.sessions.store import (
    Session,
    SessionWriter,
    load_session,
    load_sessions,
    new_session_id,
)

__all__ = [
    "EVENT_TYPES",
    "SCHEMA_VERSION",
    "STAGES",
    "Session",
    "SessionWriter",
    "load_session",
    "load_sessions",
    "make_event",
    "new_session_id",
]
