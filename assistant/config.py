"""Settings in one place: the frozen dataclasses a session is built from, and their value enums.

The command line builds one ``Config`` (``tui/cli.py``) and passes it down; nothing below it
reads arguments, files or the environment for a setting (STYLE.md, 20-21). Each part groups
what one stage needs: ``SessionConfig`` the dialogue and the arm, ``LearnerConfig`` the
learner, ``StorageConfig`` where a person's data and logs live, ``SpeechConfig`` the speech
pipeline. ``Config.of`` builds one from flat keywords, for tests and scripts.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from enum import StrEnum
from functools import cache
from pathlib import Path
from typing import Any


class LearnerMode(StrEnum):
    """Whether the learner runs, and what its table keeps (paper III-A's two tables)."""

    OFF = "off"
    OFFLINE = "offline"
    """The saved tables, kept and extended with every session."""
    ONLINE = "online"
    """A table of this session only."""


class LearnerSettings(StrEnum):
    """The learner's named configurations (``learning.intent.SETTINGS``)."""

    PERSONAL = "personal"
    """The default: the person's own history first, the early move to their own grasp."""
    ARM_AWARE = "arm-aware"
    PAPER = "paper"
    UNFILTERED = "unfiltered"
    CONFIDENT = "confident"


class Motion(StrEnum):
    """How a translation's size is read (``robot.motion``)."""

    TOWARD = "toward"
    PAPER = "paper"


class Group(StrEnum):
    """A user's experience, as the paper grouped its participants."""

    BEGINNER = "beginner"
    INTERMEDIATE = "intermediate"
    ADVANCED = "advanced"


@cache
def object_names() -> tuple[str, ...]:
    """The objects on the table, from the scene (``sim/scene.toml``), in its order."""
    from assistant.robot.scene import load_scene

    return load_scene().names()


@dataclass(frozen=True, slots=True)
class SessionConfig:
    """The dialogue and the arm of one session."""

    object_name: str = "spoon"
    user: str = "guest"
    group: Group | None = None
    seed: int | None = None
    """The simulation's seed (the objects' start jitter, when the arm has any)."""
    gui: bool = False
    """A PyBullet window beside the terminal."""
    realtime: bool = False
    """The arm moves at the wall clock's pace, so a person can stop it midway."""
    motion: Motion = Motion.TOWARD
    confirm_autonomous: bool = False
    """Ask "shall I?" before an autonomous move instead of announcing it."""
    simulated: bool = False
    """A simulated user: the log's clock is the simulation's; no person's data is read or kept."""
    paper_approach: bool = False
    """The autonomous approach keeps the gripper's pitch, as the paper's did (the study's
    study 2), instead of ending pointing down."""
    extra_start: dict[str, Any] = field(default_factory=dict)
    """More fields of the log's ``session_start`` (the study's condition and seed...)."""


@dataclass(frozen=True, slots=True)
class LearnerConfig:
    """The learner of a session."""

    mode: LearnerMode = LearnerMode.OFF
    settings: LearnerSettings = LearnerSettings.PERSONAL
    orient: bool = True
    """The autonomous move turns the gripper the way this person (else people) grasped the
    object before (``learning.grasp_history``)."""
    models_dir: Path | None = None
    """The tables to start from; default the person's own, else the committed ``models/``."""


@dataclass(frozen=True, slots=True)
class StorageConfig:
    """Where a person's data and the session's log go."""

    sessions_dir: Path | None = None
    """The sessions root (``<root>/<user>/<session-id>.jsonl``); default the user's data folder."""
    users_dir: Path | None = None
    """Taught phrases and learned habits; default the user's data folder (the old
    ``recordings/users`` is still read)."""
    session_path: Path | None = None
    """The log's file exactly, instead of a new one under ``sessions_dir``."""
    record: bool = True
    """Write a session log."""


@dataclass(frozen=True, slots=True)
class SpeechConfig:
    """The speech pipeline (``app.build_speech_pipeline``)."""

    engine: str = "auto"
    vosk_model: Path | None = None
    whisper_model: Path | None = None
    push_to_talk: bool = False
    denoise: bool = True
    """Let RNNoise clean what PocketSphinx hears (Whisper hears the audio as it is)."""
    voice_learning: bool = True
    """Keep the person's takes of what they vouched for and hear them by those too
    (``speech.voice``)."""


@dataclass(frozen=True, slots=True)
class Config:
    """Everything a session is built from."""

    session: SessionConfig = field(default_factory=SessionConfig)
    learner: LearnerConfig = field(default_factory=LearnerConfig)
    storage: StorageConfig = field(default_factory=StorageConfig)
    speech: SpeechConfig = field(default_factory=SpeechConfig)

    @classmethod
    def of(cls, **options: Any) -> Config:
        """A config from flat keywords: each the name of a field of one part, except the
        learner's ``mode`` and ``settings``, given as ``learner`` and ``learner_settings``.

        >>> c = Config.of(object_name="key", learner="offline", record=False)
        >>> c.session.object_name, c.learner.mode, c.storage.record
        ('key', <LearnerMode.OFFLINE: 'offline'>, False)

        Raises:
            TypeError: a keyword that names no field.
            ValueError: a value outside its enum (the message lists the choices).
        """
        renamed = {"learner": "mode", "learner_settings": "settings"}
        options = {renamed.get(k, k): v for k, v in options.items()}
        parts: dict[str, Any] = {}
        for name, kind in (("session", SessionConfig), ("learner", LearnerConfig),
                           ("storage", StorageConfig), ("speech", SpeechConfig)):  # fmt: skip
            mine = {f.name for f in fields(kind)}
            chosen = {k: options.pop(k) for k in list(options) if k in mine}
            parts[name] = kind(**_typed(kind, chosen))
        if options:
            raise TypeError(f"no such setting {sorted(options)!r}")
        return cls(**parts)


_ENUMS: dict[str, type[StrEnum]] = {
    "group": Group,
    "motion": Motion,
    "mode": LearnerMode,
    "settings": LearnerSettings,
}


def _typed(kind: type, values: dict[str, Any]) -> dict[str, Any]:
    """``values`` with each enum field's value as its enum, and paths as ``Path``."""
    out = dict(values)
    for name, enum in _ENUMS.items():
        if out.get(name) is not None and name in {f.name for f in fields(kind)}:
            try:
                out[name] = enum(out[name])
            except ValueError:
                choices = ", ".join(e.value for e in enum)
                bad = out[name]
                raise ValueError(f"expected {name} from {choices}, actually: {bad!r}") from None
    for name, value in out.items():
        if name.endswith(("_dir", "_path", "_model")) and isinstance(value, str):
            out[name] = Path(value)
    return out
