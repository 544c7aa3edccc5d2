"""Issue 16: what a newcomer hits, each through the real parser, PyBullet arm and session log."""

from __future__ import annotations

import io
import threading
import time
from dataclasses import replace

import pytest

from assistant import paths
from assistant.app import build_assistant
from assistant.config import Config, StorageConfig
from assistant.learning.types import Intent
from assistant.robot.pybullet_arm import PyBulletArm
from assistant.sessions import load_session
from assistant.user_store import UserStore
from tests.fakes import ScriptedIntent


@pytest.fixture(scope="module")
def arm():
    with PyBulletArm() as a:
        yield a


def _session(arm, tmp_path, object_name="spoon", **kwargs):
    kwargs.setdefault("session_path", tmp_path / "s.jsonl")
    return build_assistant(
        Config.of(object_name=object_name, user="ana", users_dir=tmp_path / "users", **kwargs),
        robot=arm,
    )


# --- 1. magnitudes -----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("object_name", "said", "axis", "sign"),
    [("spoon", "move left a lot", 1, 1), ("key", "move forward a lot", 0, 1)],
)
def test_a_lot_toward_the_object_stops_short_of_it(arm, tmp_path, object_name, said, axis, sign):
    """Default motion: "a lot" toward the object goes 90 % of the way along that direction."""
    assistant = _session(arm, tmp_path, object_name)
    start = arm.state().tool_xyz
    target = arm.object_position()
    offset = sign * (target[axis] - start[axis])
    assert offset > 0
    reply = assistant.handle_text(said)
    assert reply.results[0].ok
    moved = sign * (arm.state().tool_xyz[axis] - start[axis])
    assert moved == pytest.approx(0.9 * offset, abs=0.002)
    assistant.finish()
    session = load_session(tmp_path / "s.jsonl")
    assert session.start["motion"] == "toward"


def test_paper_motion_is_eq1_read_literally_and_logged(arm, tmp_path):
    assistant = _session(arm, tmp_path, "spoon", motion="paper")
    start = arm.state().tool_xyz
    d = sum((a - b) ** 2 for a, b in zip(start, arm.object_position(), strict=True)) ** 0.5
    assistant.handle_text("move left a lot")
    assert arm.state().tool_xyz[1] - start[1] == pytest.approx(0.9 * d, abs=0.002)
    assert arm.state().tool_xyz[1] > arm.object_position()[1]  # past the spoon
    assistant.finish()
    assert load_session(tmp_path / "s.jsonl").start["motion"] == "paper"


# --- 2. the autonomous approach -------------------------------------------------------------------


def _approach(next_command: str | None = "D") -> Intent:
    return Intent(
        next_command=next_command,
        next_probability=0.9,
        stage="T",
        stage_probability=0.9,
        approach=True,
    )


def test_the_autonomous_approach_ends_pointing_down_and_the_grasp_can_go_on(arm, tmp_path):
    assistant = _session(arm, tmp_path, "spoon")
    assistant.intent = ScriptedIntent(
        [_approach(), Intent(next_command="TD", next_probability=0.9)]
    )
    reply = assistant.handle_text("move left a lot")
    autonomous = reply.results[-1]
    assert len(reply.results) == 2 and autonomous.ok
    assert autonomous.after.pitch_deg == pytest.approx(-90.0, abs=0.5)
    target = arm.object_position()
    assert autonomous.after.tool_xyz == pytest.approx(
        (target[0], target[1], target[2] + 0.023), abs=0.003
    )
    # From there the grasp can be finished: down is possible, and "tilt down" is never offered.
    reply = assistant.handle_text("move down")
    assert reply.results[0].ok
    assert not any(m.key == "prediction" for m in reply.messages)
    assistant.finish()
    events = load_session(tmp_path / "s.jsonl").events
    intents = [e for e in events if e["type"] == "intent"]
    assert [e["index"] for e in intents] == [0, 1]
    assert intents[1]["next_command"] == "TD" and not intents[1]["shown"]
    assert intents[1]["withheld"] == "joint_limit"


def test_the_approach_ends_at_the_pitch_of_this_users_last_grasp_of_the_object(arm, tmp_path):
    sessions = tmp_path / "sessions"
    first = _session(arm, tmp_path, "spoon", session_path=None, sessions_dir=sessions)
    lines = ["tilt down", "tilt down a little", "rotate left more", "move left a lot"]
    lines += ["move forward a lot", "move down a lot", "move down a lot", "close the gripper"]
    for line in [*lines, "move up"]:
        first.handle_text(line)
    assert first.grasped
    second = _session(
        arm, tmp_path, "spoon", session_path=None, sessions_dir=sessions, learner="offline"
    )
    assert second.config.approach_pitch_deg == pytest.approx(-81.0, abs=0.5)
    second.intent = ScriptedIntent([_approach()])
    autonomous = second.handle_text("move left a lot").results[-1]
    assert autonomous.ok and autonomous.after.pitch_deg == pytest.approx(-81.0, abs=0.5)


def test_an_approach_the_arm_would_refuse_is_never_announced(arm, tmp_path):
    """Checked whole first: with the approach's pitch out of the wrist's range nothing is said."""
    assistant = _session(arm, tmp_path, "spoon")
    assistant.config = replace(assistant.config, approach_pitch_deg=-120.0)
    assistant.intent = ScriptedIntent([_approach()])
    reply = assistant.handle_text("move left a lot")
    assert len(reply.results) == 1
    assert not any(m.key.endswith("_autonomous") for m in reply.messages)
    assistant.finish()
    (skipped,) = [
        e for e in load_session(tmp_path / "s.jsonl").events if e["type"] == "autonomous_move"
    ]
    assert skipped["announced"] is False and skipped["refusal"] == "joint_limit"


def test_undo_after_an_autonomous_move_says_what_it_undoes(arm, tmp_path):
    assistant = _session(arm, tmp_path, "spoon", record=False)
    assistant.intent = ScriptedIntent([_approach()])
    before = assistant.handle_text("move left a lot").results[0].after
    reply = assistant.handle_text("undo")
    assert "Undoing my own move" in " ".join(reply.lines)
    assert reply.results[0].ok
    assert arm.state().tool_xyz == pytest.approx(before.tool_xyz, abs=0.002)
    assert arm.state().pitch_deg == pytest.approx(before.pitch_deg, abs=0.5)
    reply = assistant.handle_text("undo")
    assert "Undoing 'move left'" in " ".join(reply.lines)


# --- 3. taught words never hijack built-in commands ---------------------------------------------


def test_a_built_in_word_cannot_be_taught_and_built_in_phrases_keep_their_meaning(arm, tmp_path):
    assistant = _session(arm, tmp_path, "spoon", record=False)
    reply = assistant.handle_text("when I say go, I mean move left")
    text = " ".join(reply.lines)
    assert "can't learn 'go'" in text and "go forward" in text
    assert assistant.phrasebook.phrases() == {}
    for said, primitives in (("go forward", ["F"]), ("go lower", ["D"])):
        parse = assistant.parser.parse(said)
        assert [c.primitive for c in parse.commands] == primitives
    assert "Got it" in " ".join(assistant.handle_text("when I say scoot, I mean move left").lines)
    assert [c.primitive for c in assistant.parser.parse("scoot").commands] == ["L"]


def test_an_old_taught_built_in_word_only_matches_the_whole_utterance(tmp_path):
    """A book written before the refusal existed: 'go' still means move left alone, no more."""
    from assistant.language.parser import CommandParser
    from assistant.language.phrasebook import PhraseBook

    book = PhraseBook("ana", tmp_path / "ana" / "phrases.json", {"go": "move left"})
    parser = CommandParser(phrasebook=book)
    assert [c.primitive for c in parser.parse("go").commands] == ["L"]
    assert [c.primitive for c in parser.parse("go forward").commands] == ["F"]
    assert [c.primitive for c in parser.parse("go lower").commands] == ["D"]


# --- 4. refusals say the true cause and what is possible -----------------------------------------


@pytest.mark.parametrize(
    ("said", "words", "room"),
    [
        ("move down 20 cm", "hit the table", "I can go down at most 15.2 cm before the table"),
        ("move back 25 cm", "robot's own base", "I can go back at most 12.3 cm"),
        ("tilt down a lot", "tilt that far", "I can tilt down at most 45° more"),
    ],
)
def test_a_refusal_names_the_true_cause_and_what_is_possible(arm, tmp_path, said, words, room):
    assistant = _session(arm, tmp_path, "spoon")
    reply = assistant.handle_text(said)
    assert not reply.results[0].ok
    text = " ".join(reply.lines)
    assert words in text and room in text
    for jargon in ("joint", "singular", "limit"):
        assert jargon not in text
    # What it says is possible is: the arm goes there.
    if said.startswith("move down"):
        assert assistant.handle_text("move down 15 cm").results[0].ok
    assistant.finish()
    command = load_session(tmp_path / "s.jsonl").commands[0]
    assert command["ok"] is False
    assert command["cause"] == {"move dow": "table", "move bac": "base"}.get(said[:8], "tilt")
    assert command["possible"] > 0


@pytest.mark.parametrize(
    ("said", "words"),
    [("move down 0 cm", "Zero is no move at all"), ("go forward ten metres", "farther than")],
)
def test_a_wrong_amount_says_why_and_offers_only_fitting_commands(arm, tmp_path, said, words):
    assistant = _session(arm, tmp_path, "spoon", record=False)
    reply = assistant.handle_text(said)
    assert reply.results == ()
    text = " ".join(reply.lines)
    assert words in text and "more than I will move" not in text
    assert "'yes'" not in text


# --- 6. learned data never locks a user out, nor is lost ------------------------------------------


@pytest.mark.parametrize("damaged", ["patterns.json", "stages.json"])
def test_a_damaged_personal_table_is_kept_aside_and_the_session_starts(arm, tmp_path, damaged):
    own = UserStore("ana", StorageConfig(users_dir=tmp_path / "users")).models_dir
    own.mkdir(parents=True)
    for name in ("patterns.json", "stages.json"):
        (own / name).write_bytes((paths.MODELS_DIR / name).read_bytes())
    (own / damaged).write_text('{"v": 1, "patterns": [[1, 2', "utf-8")  # cut short by a crash
    assistant = _session(arm, tmp_path, "spoon", learner="offline", record=False)
    (notice,) = [m for m in assistant.notices if m.key == "data_damaged"]
    assert str(own / damaged) in notice.text and "shared tables" in notice.text
    assert (own / f"{damaged}.damaged").read_text("utf-8").startswith('{"v": 1, "patterns"')
    assert assistant.handle_text("move down").results[0].ok  # the session goes on


def test_a_damaged_phrase_book_is_kept_aside(arm, tmp_path):
    book = tmp_path / "users" / "ana" / "phrases.json"
    book.parent.mkdir(parents=True)
    book.write_text("{not json", "utf-8")
    assistant = _session(arm, tmp_path, "spoon", record=False)
    assert "taught phrases" in assistant.notices[0].text
    assert (book.parent / "phrases.json.damaged").read_text("utf-8") == "{not json"
    assert "Got it" in " ".join(assistant.handle_text("when I say scoot, I mean move left").lines)


def test_what_the_learner_learns_is_saved_after_every_command(arm, tmp_path):
    """No exit needed: a crash after a command loses nothing of it."""
    from assistant.learning.patterns import PatternTable

    assistant = _session(arm, tmp_path, "spoon", learner="offline", record=False)
    saved = (
        UserStore("ana", StorageConfig(users_dir=tmp_path / "users")).models_dir / "patterns.json"
    )
    assert not saved.exists()
    assistant.handle_text("tilt down")
    after_one = saved.read_bytes()  # saved already, before any exit
    PatternTable.load(saved)  # whole, readable JSON
    assistant.handle_text("tilt down a little")
    assert saved.read_bytes() != after_one  # the second command is in it too
    assert not list(saved.parent.glob(".*.tmp"))  # atomic: no temporary file left behind


def test_per_user_data_defaults_to_the_users_data_folder_and_reads_the_old_place(
    arm, tmp_path, monkeypatch
):
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "xdg"))
    legacy = tmp_path / "recordings" / "users"
    monkeypatch.setattr(paths, "USERS_DIR", legacy)
    (legacy / "ana").mkdir(parents=True)
    (legacy / "ana" / "phrases.json").write_text(
        '{"v": 1, "user": "ana", "phrases": {"scoot": "move left"}}', "utf-8"
    )
    for name in ("patterns.json", "stages.json"):
        (legacy / "ana" / name).write_bytes((paths.MODELS_DIR / name).read_bytes())
    assert UserStore("ana").learner_dir() == legacy / "ana"
    assistant = build_assistant(
        Config.of(object_name="spoon", user="ana", learner="offline"), robot=arm
    )
    assert [c.primitive for c in assistant.parser.parse("scoot").commands] == ["L"]
    assistant.handle_text("when I say zoom, I mean move forward")
    assistant.handle_text("move down")
    assistant.handle_text("move down")
    assistant.finish()
    home = tmp_path / "xdg" / "grasp-assistant"
    phrases = (home / "users" / "ana" / "phrases.json").read_text("utf-8")
    assert "scoot" in phrases and "zoom" in phrases  # the old book moved, with the new phrase
    assert (home / "users" / "ana" / "patterns.json").exists()
    assert list((home / "sessions" / "ana").glob("*.jsonl"))
    assert UserStore("ana").learner_dir() == home / "users" / "ana"


# --- 5. a missed grasp says why -------------------------------------------------------------------

TILTED = ["tilt down", "tilt down a little", "tilt down a little"]


def test_a_close_beside_the_object_says_it_missed_and_where_the_object_is(arm, tmp_path):
    assistant = _session(arm, tmp_path, "spoon")
    for line in [*TILTED, "move down a lot", "move down a lot"]:
        assert assistant.handle_text(line).results[0].ok
    reply = assistant.handle_text("close the gripper")
    text = " ".join(reply.lines)
    assert "not holding the spoon" in text and "beside it" in text and "to the left" in text
    assistant.finish()
    close = load_session(tmp_path / "s.jsonl").commands[-1]
    assert close["grasp"]["held"] is False and close["grasp"]["miss"] == "beside"


def test_jaws_along_the_object_say_which_way_to_rotate():
    """The reason itself (the arm rarely lets jaws close along a spoon: they press on it first)."""
    from assistant.dialogue.prompts import grasp_news
    from assistant.robot.grasping import grasp_check

    box = ((0.24, 0.16, 0.0), (0.26, 0.18, 0.008))
    check = grasp_check(
        gripping=False, tips_z=0.004, bounds=box, tool_xyz=(0.25, 0.17, 0.004), yaw_error_deg=-60
    )
    assert check == {"held": False, "miss": "along", "by": 60.0, "toward": "RR"}
    assert "along its length" in grasp_news(check, "spoon") and "'rotate right'" in grasp_news(
        check, "spoon"
    )


def test_a_close_on_the_object_says_it_is_held(arm, tmp_path):
    assistant = _session(arm, tmp_path, "spoon", record=False)
    lines = [*TILTED, "rotate left more", "move left a lot", "move forward a lot"]
    for line in [*lines, "move down a lot", "move down a lot", "move down"]:
        assert assistant.handle_text(line).results[0].ok
    text = " ".join(assistant.handle_text("close the gripper").lines)
    assert "The fingers have the spoon" in text


# --- 7. learn fit --sessions on a person's sessions ----------------------------------------------

SPOON = [*TILTED, "rotate left more", "move left a lot", "move forward a lot", "move down a lot"]


@pytest.mark.parametrize("learner", ["offline", "off"])
def test_learn_fit_takes_a_persons_sessions(arm, tmp_path, capsys, learner):
    """Labelled by the live engine's stages (offline, recognised after every command:
    ``unfiltered``; the paper's filter leaves some commands to be inferred), or inferred
    (learner off)."""
    import json

    from assistant.cli import main
    from assistant.learning.intent import IntentEngine

    folder = tmp_path / "sessions"
    for n in range(2):
        path = folder / f"s{n}.jsonl"
        settings = "unfiltered"
        assistant = _session(
            arm, tmp_path, "spoon", learner=learner, learner_settings=settings, session_path=path
        )
        for line in SPOON:
            assistant.handle_text(line)
        assistant.finish()
    if learner == "offline":
        intents = [e for e in load_session(folder / "s0.jsonl").events if e["type"] == "intent"]
        assert len(intents) >= len(SPOON) and intents[-1]["stage"] in {"R", "T", "G", "M"}
    out = tmp_path / "models"
    code = main(["learn", "fit", "--sessions", str(folder), "--out", str(out), "--json"])
    assert code == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["sessions"] == 2 and summary["commands"] == 2 * len(SPOON)
    assert (summary["inferred_labels"] > 0) == (learner == "off")
    engine = IntentEngine.load(out, mode="offline")
    # What this person did twice is now a pattern the learner predicts from.
    for primitive in ["TD", "TD", "TD", "RL"]:
        intent = engine.observe(primitive)
    assert intent.next_command == "L"


# --- 8. the smaller things ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("said", "words"),
    [
        ("grab the fork", "There is no fork here"),
        ("line up", "'rotate left', 'rotate right'"),
    ],
)
def test_words_that_are_not_the_command_they_resemble_move_nothing(arm, tmp_path, said, words):
    assistant = _session(arm, tmp_path, "spoon", record=False)
    before = arm.state()
    reply = assistant.handle_text(said)
    assert reply.parse.kind == "rejected" and reply.results == ()
    assert words in " ".join(reply.lines)
    assert arm.state().opening_m == pytest.approx(before.opening_m, abs=1e-4)
    assert arm.state().tool_xyz == pytest.approx(before.tool_xyz, abs=1e-4)
    assert assistant.handle_text("grab the spoon").parse.commands[0].primitive == "C"


def test_after_no_the_offer_waits_for_a_new_stage_or_a_few_commands(arm, tmp_path):
    assistant = _session(arm, tmp_path, "spoon", confirm_autonomous=True)
    assistant.intent = ScriptedIntent([_approach(None) for _ in range(8)])

    def offered(text: str) -> bool:
        return any(m.key == "offer_autonomous" for m in assistant.handle_text(text).messages)

    assert offered("move left a little")
    assert "stay here" in " ".join(assistant.handle_text("no").lines)
    assert not offered("move left a little")  # the very next command: not asked again
    assert not offered("move left a little")
    assert offered("move left a little")  # three commands on, still approaching: ask again
    assistant.finish()
    moves = [e for e in load_session(tmp_path / "s.jsonl").events if e["type"] == "autonomous_move"]
    assert [m["accepted"] for m in moves] == [False]


@pytest.fixture
def ctrl_c_heard():
    """Python's own Ctrl-C handler for the test: a shell that starts the suite in the background
    (``cmd &``, no job control) has it ignore SIGINT, and then a simulated Ctrl-C does nothing."""
    import signal

    before = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, before)


def _interrupt_after(*delays_s: float) -> None:
    """Press Ctrl-C (a KeyboardInterrupt in the main thread) after each delay, from a timer."""
    import _thread

    def press() -> None:
        for delay in delays_s:
            time.sleep(delay)
            _thread.interrupt_main()

    threading.Thread(target=press, daemon=True).start()


def _held_open_input(lines: list[str], hold: threading.Event):
    yield from lines
    hold.wait(5.0)  # the user is thinking: no more input for now


@pytest.mark.parametrize(("presses", "code"), [((0.3, 0.3), 130), ((0.3,), 0)])
def test_ctrl_c_halts_first_and_quits_only_when_pressed_twice(
    arm, tmp_path, presses, code, ctrl_c_heard
):
    from rich.console import Console

    from assistant.tui.prompt import typed_prompt

    assistant = _session(arm, tmp_path, "spoon")
    hold = threading.Event()
    console = Console(file=io.StringIO(), highlight=False)
    conversation = typed_prompt(
        assistant, lines=_held_open_input(["move left a little"], hold), console=console
    )
    _interrupt_after(*presses)
    if len(presses) == 1:
        threading.Timer(1.2, hold.set).start()  # then the input ends: the session ends normally
    assert conversation.run() == code
    printed = console.file.getvalue()
    assert "Press Ctrl-C again within 2 s to quit" in printed
    end = load_session(tmp_path / "s.jsonl").events[-1]
    assert end["type"] == "session_end"
    assert end["reason"] == ("interrupted" if code == 130 else "quit")


def test_a_prediction_from_one_observation_is_not_shown_as_certain(arm, tmp_path):
    assistant = _session(arm, tmp_path, "spoon", learner="online")
    for line in ["move left a little", "move right a little", "move left a little"]:
        assistant.handle_text(line)
    reply = assistant.handle_text("move right a little")
    (shown,) = [m.text for m in reply.messages if m.key == "prediction"]
    assert shown == "I think you'll say 'move left' next (67%, seen once)."
    assistant.finish()
    events = load_session(tmp_path / "s.jsonl").events
    intent = [e for e in events if e["type"] == "intent"][-1]
    assert intent["next_probability"] == 1.0 and intent["next_seen"] == intent["next_total"] == 1
