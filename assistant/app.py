"""The one place that builds concrete parts and wires them into an ``Assistant`` (STYLE.md, 24).

Front ends (the typed prompt, speech replay, the corpus generator) call ``build_assistant``;
tests that need a fake part construct ``Assistant`` directly.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path
from typing import Any

from assistant import paths
from assistant.dialogue.assistant import Assistant
from assistant.dialogue.types import DialogueConfig
from assistant.robot.types import Robot
from assistant.sessions.store import SessionWriter, new_session_id, user_sessions_dir

_LOGGER = logging.getLogger(__name__)

LEARNER_MODES = ("off", "offline", "online")


def user_models_dir(user: str, users_dir: Path | None = None) -> Path:
    """Where a user's own (extended) pattern table lives: ``recordings/users/<user>/``."""
    from assistant.sessions.store import user_sessions_dir

    return user_sessions_dir(users_dir or paths.USERS_DIR, user)


def learner_models_dir(
    user: str,
    users_dir: Path | None = None,
    models_dir: Path | None = None,
    *,
    simulated: bool = False,
) -> Path:
    """The tables a session starts from: the user's own once they have one, else the seed's.

    An explicit ``models_dir`` always wins; simulated users never read or write personal tables.
    """
    if models_dir is not None:
        return models_dir
    own = user_models_dir(user, users_dir)
    if not simulated and (own / "patterns.json").exists() and (own / "stages.json").exists():
        return own
    return paths.MODELS_DIR


def save_learned(assistant: Assistant, user: str, users_dir: Path | None = None) -> Path | None:
    """After an offline-learner session, keep what it learned of this user (JSON, not pickle)."""
    intent = assistant.intent
    if intent is None or getattr(intent, "mode", None) != "offline":
        return None
    if assistant.state.commands_executed == 0:
        return None  # nothing new was learned
    folder = user_models_dir(user, users_dir)
    folder.mkdir(parents=True, exist_ok=True)
    intent.save(folder)  # type: ignore[attr-defined]
    return folder


def build_assistant(
    *,
    object_name: str = "spoon",
    user: str = "guest",
    group: str | None = None,
    robot: Robot | None = None,
    gui: bool = False,
    realtime: bool = False,
    seed: int | None = None,
    sessions_dir: Path | None = None,
    session_path: Path | None = None,
    record: bool = True,
    learner: str = "off",
    models_dir: Path | None = None,
    confirm_autonomous: bool = False,
    simulated: bool = False,
    users_dir: Path | None = None,
    extra_start: dict[str, Any] | None = None,
    intent: Any | None = None,
) -> Assistant:
    """Build a ready ``Assistant``: the arm reset with ``object_name`` as the target.

    Args:
        robot: an arm to use; default a new ``PyBulletArm`` (DIRECT, or GUI with ``gui``);
            ``realtime`` paces it to the wall clock so a person can stop a move midway.
        sessions_dir: where the log goes (``<dir>/<user>/<session-id>.jsonl``); default
            ``recordings/sessions``. ``session_path`` names the file exactly instead.
        record: False writes no log (``replay`` without ``--record``).
        learner: ``off``, ``offline`` (the saved tables, kept and extended) or ``online``
            (cleared for each session).
        simulated: a simulated user; the log's clock is then the simulation clock, so a seeded
            run reproduces its log byte for byte.
        intent: an already built learner (e.g. the usability study's tables, fitted on other
            users' sessions) to use instead of loading one; only with a ``learner`` other than
            ``off``.
    """
    from assistant.language.parser import CommandParser
    from assistant.language.phrasebook import PhraseBook

    if learner not in LEARNER_MODES:
        raise ValueError(f"expected learner in {LEARNER_MODES}, actually: {learner!r}")
    if robot is None:
        from assistant.robot.pybullet_arm import PyBulletArm

        robot = PyBulletArm(gui=gui, seed=seed, realtime=realtime)
    robot.reset(seed=seed, object_name=object_name)

    phrasebook = None if simulated else PhraseBook.load(user, users_dir or paths.USERS_DIR)
    parser = CommandParser(phrasebook=phrasebook)

    if intent is not None and learner == "off":
        raise ValueError("an intent engine was given with learner='off'")
    if learner != "off" and intent is None:
        from assistant.learning.intent import IntentEngine

        intent = IntentEngine.load(
            learner_models_dir(user, users_dir, models_dir, simulated=simulated), mode=learner
        )

    writer = None
    session_id = None
    if record:
        if session_path is None:
            session_id = new_session_id(user, object_name)
            session_path = user_sessions_dir(sessions_dir or paths.SESSIONS_DIR, user) / (
                f"{session_id}.jsonl"
            )
        else:
            session_id = Path(session_path).stem
        arm = robot
        clock = (lambda: arm.state().sim_time_s) if simulated else time.monotonic
        writer = SessionWriter(session_path, clock=clock)

    info: dict[str, Any] = {
        "session_id": session_id,
        "user": user,
        "group": group,
        "object": object_name,
        "learner_mode": learner,
        "simulated": simulated,
        "seed": seed,
        "started_at": None if simulated else time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "object_xyz": [round(v, 5) for v in robot.object_position()],
        "start_pose": robot.state().to_dict(),
        **(extra_start or {}),
    }
    return Assistant(
        robot=robot,
        parser=parser,
        config=DialogueConfig(object_name=object_name, confirm_autonomous=confirm_autonomous),
        writer=writer,
        intent=intent,
        phrasebook=phrasebook,
        session_info=info,
    )
