"""The time a person would take for a session: thinking, speaking, recognition, the arm's motion.

The simulator's clock counts arm motion only; a person's time to grasp (the paper's Table IV and
Figs. 18–19, in minutes) also holds the pauses in which they decide and say each command. For a
session log this module adds, per utterance:

- **thinking** — the Keystroke-Level Model's mental-preparation operator M = 1.35 s (Card,
  Moran & Newell, "The keystroke-level model for user performance time with interactive
  systems", CACM 23(7), 1980), before every utterance. The model gives one M for everyone; no
  cited source gives a beginner's or an advanced user's own value, and the paper's Table IV
  (study-1 times per group) is not in the text we have, so every group gets the same M and the
  groups' times differ through the commands they give;
- **speaking** — the words said at 150 words a minute, the average conversational rate of US
  English speakers (National Center for Voice and Speech);
- **recognition** — the endpointer's closing silence (``EndpointerConfig.end_silence_ms``, 500 ms:
  the wait after the last word before the utterance is known to have ended) plus the default
  recognizer's measured live latency from the close to the command (Whisper tiny.en, 1.9 ms
  median: the decode finishes on the draft, before the close; ``docs/speech.md``, Figures);

and per autonomous move of the learner, its **announcement**. The assistant shows the sentence
("Heads up: I'm moving on my own ...") and starts the move at once, so by default (``shown``) the
user reads it while the arm moves — 238 words a minute, the mean silent reading rate of English
non-fiction (Brysbaert, "How many words do we read per minute?", J. Memory and Language 109,
2019) — and only reading that outlasts the move adds time. ``spoken`` models the paper's study
instead, where the operator said it aloud before the move: the whole sentence at the speaking
rate, before the motion. The **arm's motion** is the simulation's own clock (the log's ``t``
from ``session_start`` to ``session_end``), which paces every move at the A255's joint and
linear speed limits. The parts follow one another: the user watches a move end, then thinks,
then speaks.

The constants were fixed from these sources before any learner-on run, and nothing is fitted to
a learner-on result: the learner-on times are predictions of the model. For a recorded session
of a person (not ``simulated``) the log's own clock is wall time, so its time is *measured*: the
span from ``session_start`` to ``session_end``.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, replace
from typing import Any

from assistant.study.assumptions import DEFAULT, Assumptions

_LOGGER = logging.getLogger(__name__)

SPEAKING_RATE_WPS = DEFAULT.speaking_wps
"""Words spoken per second (150 words a minute, NCVS; ``assumptions.DEFAULT``)."""
ENDPOINT_SILENCE_S = 0.5
"""The endpointer's closing silence, seconds (``EndpointerConfig.end_silence_ms``)."""
RECOGNIZER_LATENCY_S = 0.0019
"""The close to the parsed command, live, the default engine (Whisper), median, seconds."""
READING_RATE_WPS = 238.0 / 60.0
"""Words read per second (238 words a minute, Brysbaert 2019)."""
ANNOUNCEMENTS: tuple[str, ...] = ("shown", "spoken")
"""How an autonomous move's announcement reaches the user (see the module docstring)."""


@dataclass(frozen=True, slots=True)
class SessionTime:
    """How long one session took a person, and of what."""

    total_s: float
    think_s: float
    speak_s: float
    recognize_s: float
    announce_s: float
    motion_s: float
    """The arm's motion (simulation clock); for a measured session, 0 (it is in ``total_s``)."""
    utterances: int
    measured: bool
    """True: a person's session, ``total_s`` is its wall-clock span; False: modelled."""

    def to_dict(self) -> dict[str, Any]:
        return {
            "total_s": round(self.total_s, 3),
            "think_s": round(self.think_s, 3),
            "speak_s": round(self.speak_s, 3),
            "recognize_s": round(self.recognize_s, 3),
            "announce_s": round(self.announce_s, 3),
            "motion_s": round(self.motion_s, 3),
            "utterances": self.utterances,
            "measured": self.measured,
        }


def words(text: str) -> int:
    """How many words a sentence has.

    >>> words("move down a little"), words("")
    (4, 0)
    """
    return len(str(text).split())


def speaking_s(text: str, rate_wps: float = SPEAKING_RATE_WPS) -> float:
    """Seconds to say ``text`` at ``rate_wps`` words a second.

    >>> speaking_s("move down a little bit")
    2.0
    """
    return words(text) / rate_wps


def announcement(
    *, turns: bool = False, around: bool = False, object_name: str = "", habit_grasps: int = 0
) -> str:
    """The sentence said before an autonomous move (the assistant's own, ``prompts``).

    ``turns``: the move began by turning the gripper (``orientation`` events before it).
    ``around``: it went down around the object, to a learned height (:func:`went_around`).
    ``object_name``: the session's object, which the sentence names.
    ``habit_grasps``: the move went to where the person grasped the object before (``habit``).
    """
    from assistant.dialogue import prompts
    from assistant.dialogue.messages import AnnounceAutonomous

    said = AnnounceAutonomous(None, turns, object_name, around, habit_grasps)
    return prompts.render(said)


def went_around(start: dict[str, Any], event: dict[str, Any]) -> bool:
    """Whether an approach went to the learned height (announced as "down around the object"):
    the session's orientation prediction had a height, and the move did not end at the paper's
    2.3 cm above the object (the fallback when the learned endpoint was refused)."""
    from assistant.dialogue.approach import ENDPOINT_ABOVE_M, ends_around

    orientation = start.get("orientation") or {}
    target, centre = event.get("target_xyz"), start.get("object_xyz")
    if orientation.get("height_m") is None or not target or not centre:
        return False
    return ends_around(tuple(target), tuple(centre), ENDPOINT_ABOVE_M)


APPROACHES: frozenset[str] = frozenset({"approach_stage", "habit"})
"""The reasons of an autonomous move that is an approach, announced (``orientation``: its turn)."""


def session_time(
    session: Any, *, announce: str | None = None, assumptions: Assumptions = DEFAULT
) -> SessionTime:
    """The time of one session (an ``assistant.sessions.Session``).

    Simulated sessions are modelled (see the module docstring) with ``assumptions`` (the
    registered ones by default; ``announce`` overrides theirs: ``shown``, read during the move,
    this assistant, or ``spoken``, said before it, the paper's operator); a person's are
    measured. After each approach the person looks for ``assumptions.look_s``.
    """
    if announce is not None:
        assumptions = replace(assumptions, announce=announce)
    if assumptions.announce not in ANNOUNCEMENTS:
        raise ValueError(
            f"expected announce in {ANNOUNCEMENTS}, actually: {assumptions.announce!r}"
        )
    events = session.events
    span = _span(events)
    if not session.start.get("simulated"):
        utterances = sum(1 for e in events if e.get("type") == "utterance")
        return SessionTime(span, 0.0, 0.0, 0.0, 0.0, 0.0, utterances, True)
    think_one = assumptions.think_s
    own = (session.start.get("orientation") or {}).get("grasps", 0)
    think = speak = recognize = announce_s = 0.0
    utterances = 0
    turning = False
    moving = 0.0  # the autonomous move's motion so far (its turns, then the move itself)
    for e in events:
        kind = e.get("type")
        if kind == "utterance":
            utterances += 1
            think += think_one
            speak += speaking_s(e.get("text") or "", assumptions.speaking_wps)
            recognize += ENDPOINT_SILENCE_S + RECOGNIZER_LATENCY_S
        elif kind == "autonomous_move" and e.get("reason") == "orientation":
            turning = True
            moving += _motion_s(e)
        elif kind == "autonomous_move" and e.get("reason") in APPROACHES:
            said = announcement(
                turns=turning,
                around=went_around(session.start, e),
                object_name=str(session.start.get("object", "")),
                habit_grasps=own if e.get("reason") == "habit" else 0,
            )
            if assumptions.announce == "spoken":
                announce_s += speaking_s(said, assumptions.speaking_wps)
            else:
                announce_s += max(0.0, words(said) / READING_RATE_WPS - moving - _motion_s(e))
            if e.get("accepted") and e.get("announced", True):
                announce_s += assumptions.look_s
            turning, moving = False, 0.0
    total = think + speak + recognize + announce_s + span
    return SessionTime(total, think, speak, recognize, announce_s, span, utterances, False)


def _motion_s(event: dict[str, Any]) -> float:
    """Simulated seconds an autonomous move's action took (0 when refused)."""
    try:
        return max(0.0, event["pose_after"]["sim_time_s"] - event["pose_before"]["sim_time_s"])
    except (KeyError, TypeError):
        return 0.0


def _span(events: list[dict[str, Any]]) -> float:
    """Seconds from the first event to the last (the log's clock)."""
    times = [float(e["t"]) for e in events if isinstance(e.get("t"), int | float)]
    return max(times) - min(times) if times else 0.0
