"""The session log's event vocabulary: one JSON object per line, each with ``type`` and ``v``.

Event types (DESIGN.md, "Sessions"):

- ``session_start``: ``session_id``, ``user``, ``group``, ``object``, ``learner_mode``,
  ``simulated`` (bool), ``seed`` (or null), ``started_at`` (ISO time or null for simulated runs).
- ``utterance``: ``source`` (typed | microphone | file | simulated), ``text``, ``audio`` (path or
  null), ``engine``, ``nbest`` (list of ``{"text", "confidence"}``), ``confidence``,
  ``latency_ms``, ``snr_db`` (speech over the background in dB, or null; spoken input only),
  ``parse`` (a ``ParseResult.to_dict()``).
- ``command``: ``index`` (0-based within the session), ``primitive``, ``magnitude``, ``factor``,
  ``distance_m``, ``phrase`` (what was said), ``ok``, ``reason``, ``pose_before``,
  ``pose_after``, ``stage`` (R/T/G/M or null), ``prediction`` (what the learner showed, or null).
- ``autonomous_move``: ``reason``, ``target_xyz``, ``announced`` (bool), ``accepted`` (bool),
  ``ok``, ``stopped`` (bool).
- ``intent``: what the live learner made of command ``index``: ``stage`` (R/T/G/M or null) and
  ``stage_probability``, ``approach`` (bool), ``next_command``, ``next_probability``,
  ``next_seen``, ``shown`` (bool: the prediction was shown) and ``withheld`` (why the arm would
  refuse the prediction, when it was not shown). ``learn fit --sessions`` takes its stage labels
  from here when a command has none.
- ``meta``: ``name`` and ``argument`` (stop, undo, teach...).
- ``confirmation``: ``text`` (what the recognizer was not sure of) and ``confirmed`` (null when
  "did you say ...?" is asked, then true or false with the answer).
- ``grasp``: ``success``, ``object``, ``both_fingers``, ``lifted_m``.
- ``session_end``: ``reason`` (grasped | quit | interrupted, by Ctrl-C twice | gave_up | error),
  ``commands``, ``grasped``.

Every event also has ``t``: seconds since the session started, from the injected clock (the
simulation clock for simulated sessions, so a corpus regenerates byte for byte).
"""

from __future__ import annotations

from typing import Any

SCHEMA_VERSION = 1
"""Bumped when an event's fields change meaning; loaders accept this version and older."""

EVENT_TYPES: frozenset[str] = frozenset(
    {
        "session_start",
        "utterance",
        "command",
        "intent",
        "autonomous_move",
        "meta",
        "confirmation",
        "grasp",
        "session_end",
    }
)

STAGES: tuple[str, ...] = ("R", "T", "G", "M")
"""Grasping stages (paper III-B): orient/rotate, approach/translate, grasp attempt, mixed."""


def make_event(event_type: str, t: float, **fields: Any) -> dict[str, Any]:
    """Build one event dict in the order it is written (type, v, t, then the fields).

    >>> make_event("grasp", 1.5, success=True)
    {'type': 'grasp', 'v': 1, 't': 1.5, 'success': True}
    """
    if event_type not in EVENT_TYPES:
        raise ValueError(f"expected one of {sorted(EVENT_TYPES)}, actually: {event_type!r}")
    return {"type": event_type, "v": SCHEMA_VERSION, "t": round(float(t), 4), **fields}
