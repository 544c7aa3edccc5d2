"""The study's runs as their logs tell them: one ``Run`` per session, timed by the model.

Every figure of the usability study comes from session logs (``run_of``), the same way for a
simulated study's logs and for a folder of people's recorded sessions (``runs_of``); a person's
session is timed by its own clock, a simulated one by ``assistant.study.timing``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from assistant.study.assumptions import DEFAULT, Assumptions
from assistant.study.timing import APPROACHES, session_time

UNDO_MARGIN_M = 0.01
"""A translation right after an autonomous move that takes the tool this much farther from the
object (or any rise) undoes the move, metres."""
TRANSLATIONS = frozenset({"L", "R", "F", "B", "U", "D"})


@dataclass(frozen=True, slots=True)
class Run:
    """One session of the study, as its log tells it."""

    condition: str
    seed: int | None
    user: str
    group: str
    object_name: str
    commands: int
    grasped: bool
    time_s: float
    measured: bool
    """True: a person's wall-clock time; False: the time model's."""
    motion_s: float
    """Of ``time_s``, the arm's motion (simulation clock; 0 for a measured session)."""
    first_trigger: int | None
    """How many commands the user had given when the learner first moved the arm; None: never."""
    approaches: int
    """Autonomous moves to the endpoint that were made."""
    undone: int
    """Of those, how many the user's next translation (or an undo) took back."""
    source: str = ""
    repetition: int = 1
    """Which time the user grasped the object in this condition (1: the first)."""


@dataclass(slots=True)
class StudyResult:
    """The runs of every condition and seed."""

    runs: list[Run] = field(default_factory=list)
    seeds: list[int | None] = field(default_factory=list)
    wall_s: float = 0.0
    folder: str | None = None
    assumptions: Assumptions = DEFAULT
    """The model the runs were made and timed with (``assistant.study.assumptions``)."""
    sessions: list[Any] = field(default_factory=list)
    """The logs the runs were read from (to time them again with other assumptions)."""


def _condition_of(start: dict[str, Any]) -> str:
    """A log's condition: its ``study_condition``, else from its learner mode: off, auto, or
    auto_orient when the session's learner predicted an orientation (a person's ``run``)."""
    condition = start.get("study_condition")
    if condition:
        return str(condition)
    if start.get("learner_mode", "off") == "off":
        return "off"
    return "auto_orient" if start.get("orientation") else "auto"


def run_of(session: Any, *, announce: str | None = None, assumptions: Assumptions = DEFAULT) -> Run:
    """One session log (``assistant.sessions.Session``) as a ``Run``.

    ``assumptions``: the time model's (``assistant.study.timing.session_time``); ``announce``
    overrides how it counts an autonomous move's announcement.
    """
    start = session.start
    object_xyz = start.get("object_xyz") or (0.0, 0.0, 0.0)
    commands = 0
    first: int | None = None
    approaches = undone = 0
    watching: tuple[float, float] | None = None  # (height, distance) after the last approach
    for e in session.events:
        kind = e.get("type")
        if kind == "autonomous_move" and e.get("reason") in APPROACHES:
            if e.get("accepted") and e.get("ok"):
                approaches += 1
                first = commands if first is None else first
                tool = e["pose_after"]["tool_xyz"]
                watching = (tool[2], math.dist(tool, object_xyz))
        elif kind == "meta" and e.get("name") == "undo" and watching is not None:
            undone += 1
            watching = None
        elif kind == "command":
            commands += 1
            if watching is not None and e.get("primitive") == "C":
                # Closing where the move left the gripper keeps it; the lift that follows is
                # the grasp's, not an undoing.
                watching = None
            if watching is not None and e.get("primitive") in TRANSLATIONS and e.get("ok"):
                tool = e["pose_after"]["tool_xyz"]
                rose = tool[2] > watching[0] + 1e-3
                if rose or math.dist(tool, object_xyz) > watching[1] + UNDO_MARGIN_M:
                    undone += 1
                watching = None
    seed = start.get("study_seed")
    spent = session_time(session, announce=announce, assumptions=assumptions)
    return Run(
        condition=_condition_of(start),
        seed=None if seed is None else int(seed),
        user=session.user,
        group=session.group or "unknown",
        object_name=session.object_name,
        commands=commands,
        grasped=session.grasped,
        time_s=spent.total_s,
        measured=spent.measured,
        motion_s=spent.motion_s,
        first_trigger=first,
        approaches=approaches,
        undone=undone,
        source=session.path.name,
        repetition=int(start.get("study_repetition") or 1),
    )


def runs_of(
    folder: Path | str, *, announce: str | None = None, assumptions: Assumptions = DEFAULT
) -> list[Run]:
    """Every session log under ``folder`` (practice objects left out) as runs.

    Raises:
        SessionFormatError: no such folder, or no session logs in it.
    """
    from assistant.sessions.store import load_session_folder
    from assistant.study.experiments.study import PRACTICE_OBJECTS

    sessions = load_session_folder(folder)
    return [
        run_of(s, announce=announce, assumptions=assumptions)
        for s in sessions
        if s.object_name not in PRACTICE_OBJECTS
    ]
