"""The console script as a new user meets it: help, version, the typed session, bad input."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from tests.dialogue.test_assistant import SPOON_BY_TYPING

SCRIPT = Path(sys.executable).with_name("grasp-assistant")


def run(*args: str, stdin: str = "", timeout: float = 120) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [str(SCRIPT), *args],
        input=stdin,
        capture_output=True,
        text=True,
        timeout=timeout,
        env={"PATH": "/usr/bin:/bin", "COLUMNS": "200", "HOME": str(Path.home())},
    )


def test_help_lists_the_sub_commands():
    out = run("--help")
    assert out.returncode == 0
    for name in ("run", "parse", "replay", "devices", "models", "corpus", "learn", "experiment"):
        assert name in out.stdout


def test_python_dash_m_assistant_is_the_same_program():
    out = subprocess.run(
        [sys.executable, "-m", "assistant", "--version"], capture_output=True, text=True
    )
    assert out.returncode == 0 and out.stdout.startswith("grasp-assistant ")


def test_a_usage_mistake_is_one_message_not_a_traceback():
    out = run("run", "--object", "sandwich")
    assert out.returncode == 2
    assert "invalid choice" in out.stderr and "Traceback" not in out.stderr


def test_typing_at_the_prompt_grasps_the_spoon(tmp_path):
    lines = ["um, make me a sandwich", *SPOON_BY_TYPING]
    out = run(
        "run",
        "--typed",
        "--object",
        "spoon",
        "--user",
        "newcomer",
        "--fast",
        "--learner",
        "off",
        "--sessions-dir",
        str(tmp_path),
        "--users-dir",
        str(tmp_path / "users"),
        stdin="\n".join(lines) + "\n",
    )
    assert out.returncode == 0, out.stderr
    assert "Traceback" not in out.stderr
    assert "I didn't understand that" in out.stdout
    assert "Grasped the spoon" in out.stdout
    assert "spoon" in out.stdout and "cm away" in out.stdout
    (log,) = (tmp_path / "newcomer").glob("*.jsonl")
    events = [json.loads(line) for line in log.read_text().splitlines()]
    assert events[-1] == {**events[-1], "type": "session_end", "reason": "grasped", "grasped": True}


def test_the_session_ends_cleanly_at_end_of_input(tmp_path):
    out = run(
        "run",
        "--typed",
        "--object",
        "key",
        "--fast",
        "--sessions-dir",
        str(tmp_path),
        "--users-dir",
        str(tmp_path / "users"),
        "--voice-out",  # the line mode speaks through the screen reader, and says so
        stdin="move up\n",
    )
    assert out.returncode == 0 and "Traceback" not in out.stderr
    assert "--voice-out is for the full-screen app" in out.stdout
    (log,) = (tmp_path / "guest").glob("*.jsonl")
    last = json.loads(log.read_text().splitlines()[-1])
    assert last["type"] == "session_end" and last["reason"] == "quit"


def test_the_learner_announces_its_move_and_keeps_the_users_habits(tmp_path):
    """With the offline learner, an approach triggers an announced autonomous move.

    The unfiltered settings: with the paper's (the default since issue 19) the stage is only
    asked after a command Phase I predicted, which this new user's first commands never are.
    """
    users = tmp_path / "users"
    out = run(
        "run",
        "--object",
        "spoon",
        "--user",
        "ana",
        "--fast",
        "--learner-settings",
        "unfiltered",
        "--sessions-dir",
        str(tmp_path),
        "--users-dir",
        str(users),
        stdin="\n".join(SPOON_BY_TYPING[:7]) + "\nquit\n",
    )
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    announce = next(i for i, line in enumerate(lines) if line.startswith("Heads up"))
    after = " ".join(lines[announce + 1 :])
    around = "down around the spoon" in lines[announce]
    assert ("moved down around the spoon" if around else "moved above the spoon") in after
    assert (users / "ana" / "patterns.json").exists()
    (log,) = (tmp_path / "ana").glob("*.jsonl")
    events = [json.loads(line) for line in log.read_text().splitlines()]
    (auto,) = [e for e in events if e["type"] == "autonomous_move"]
    assert auto["announced"] and auto["ok"]


def test_speaking_from_a_file_moves_the_arm_as_typing_would(tmp_path):
    """The README's --speech path with committed recordings: heard, executed, logged — and the
    arm ends exactly where typing the heard words takes it."""
    fixtures = Path(__file__).parent.parent / "recordings" / "fixtures"
    # Clips PocketSphinx hears right and Whisper's stop check is clearly not a stop for (a share
    # of 2e-4 and 1e-5 against the rule's 0.1): "bring it left", at 0.07, was a stop on another
    # CPU (issue 29).
    heard_texts = ["move down a little", "left a little further"]
    clips = [fixtures / "cmd-011-tune-clean.flac", fixtures / "cmd-018-tune-clean.flac"]
    assert [_manifest_text(fixtures, c) for c in clips] == heard_texts
    speech_log = _session(
        tmp_path / "speech",
        "run",
        "--speech",
        str(_concatenate(tmp_path / "two.wav", clips)),
        "--engine",
        "pocketsphinx",
    )
    typed_log = _session(tmp_path / "typed", "run", "--typed", stdin="\n".join(heard_texts) + "\n")
    spoken = [e for e in speech_log if e["type"] == "utterance"]
    assert [u["text"] for u in spoken] == heard_texts
    assert all(u["source"] == "microphone" and u["engine"] == "pocketsphinx" for u in spoken)
    assert all(u["nbest"] and u["latency_ms"] > 0 for u in spoken)
    said = [e for e in speech_log if e["type"] == "command"]
    typed = [e for e in typed_log if e["type"] == "command"]
    assert [c["primitive"] for c in said] == ["D", "L"] and all(c["ok"] for c in said)
    for a, b in zip(said, typed, strict=True):
        assert a["pose_after"]["joints_deg"] == pytest.approx(
            b["pose_after"]["joints_deg"], abs=1e-3
        )


def test_a_command_lost_in_noise_says_the_room_is_noisy_and_moves_nothing(tmp_path):
    """Speech in heavy noise is rejected with the reason a user can act on, and logged with
    its speech-over-background figure; the clean command after it still goes through."""
    fixtures = Path(__file__).parent.parent / "recordings" / "fixtures"
    clips = [fixtures / "non-011-pink-5db.flac", fixtures / "cmd-011-tune-clean.flac"]
    wav = _concatenate(tmp_path / "noisy-then-clean.wav", clips)
    out = run(
        "run", "--speech", str(wav), "--engine", "pocketsphinx", "--object", "spoon",
        "--fast", "--learner", "off", "--sessions-dir", str(tmp_path),
        "--users-dir", str(tmp_path / "users"),
    )  # fmt: skip
    assert out.returncode == 0 and "Traceback" not in out.stderr, out.stderr
    assert "I didn't catch that." in out.stdout and "It's noisy here" in out.stdout
    assert "Done: move down." in out.stdout
    (log,) = (tmp_path / "guest").glob("*.jsonl")
    events = [json.loads(line) for line in log.read_text().splitlines()]
    first = next(e for e in events if e["type"] == "utterance")
    assert first["parse"]["kind"] == "rejected" and first["snr_db"] < 12.0
    assert [e["primitive"] for e in events if e["type"] == "command"] == ["D"]


def _manifest_text(folder: Path, clip: Path) -> str:
    manifest = json.loads((folder / "manifest.json").read_text())
    (entry,) = [f for f in manifest["files"] if f["file"] == clip.name]
    return entry["text"]


def _concatenate(out: Path, files: list[Path]) -> Path:
    import numpy as np
    import soundfile as sf

    pause = np.zeros(16_000, dtype=np.int16)
    parts = []
    for f in files:
        data, rate = sf.read(f, dtype="int16")
        assert rate == 16_000
        parts += [data, pause]
    sf.write(out, np.concatenate(parts), 16_000, subtype="PCM_16")
    return out


def _session(folder: Path, *args: str, stdin: str = "") -> list[dict]:
    out = run(
        *args,
        "--object",
        "spoon",
        "--user",
        "u",
        "--fast",
        "--learner",
        "off",
        "--sessions-dir",
        str(folder),
        "--users-dir",
        str(folder / "users"),
        stdin=stdin,
    )
    assert out.returncode == 0, out.stderr
    (log,) = (folder / "u").glob("*.jsonl")
    return [json.loads(line) for line in log.read_text().splitlines()]


def test_no_microphone_says_why_and_carries_on_typed(tmp_path):
    out = run(
        "run",
        "--speech",
        "mic",
        "--device",
        "no-such-microphone",
        "--object",
        "key",
        "--fast",
        "--no-record",
        "--users-dir",
        str(tmp_path),
        stdin="move up\nquit\n",
    )
    assert out.returncode == 0 and "Traceback" not in out.stderr
    assert "No speech input" in out.stdout and "Carrying on with typed commands" in out.stdout
    assert "Done: move up." in out.stdout


def test_a_corrupt_recording_is_refused_by_name_before_a_session_starts(tmp_path):
    bad = tmp_path / "broken.wav"
    bad.write_bytes(b"RIFF\x00\x00\x00\x00WAVEfmt garbage")
    logs = tmp_path / "sessions"
    for audio, said in [(bad, "broken.wav"), (tmp_path, "is a folder")]:
        out = run(
            "run", "--speech", str(audio), "--object", "key", "--fast", "--sessions-dir",
            str(logs), "--users-dir", str(tmp_path / "users"),
        )  # fmt: skip
        assert out.returncode == 1
        assert said in out.stderr and "Traceback" not in out.stderr
        assert out.stdout == "" and not logs.exists()  # no session, so no empty log


@pytest.mark.parametrize("command", [["run", "--plain"], ["replay", "x.wav"], ["parse", "left"]])
def test_a_user_name_that_cannot_be_a_folder_is_a_usage_error(command):
    out = run(*command, "--user", "")
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert "argument --user: a user name needs letters or digits" in out.stderr


def test_a_recording_with_no_speech_in_it_says_so_and_moves_nothing(tmp_path):
    """A silent (or wrong) file is not a session that silently ends: the user is told."""
    import numpy as np
    import soundfile as sf

    quiet = tmp_path / "quiet.wav"
    sf.write(quiet, np.zeros(32_000, dtype=np.int16), 16_000, subtype="PCM_16")
    out = run(
        "run", "--speech", str(quiet), "--object", "key", "--fast", "--learner", "off",
        "--no-record", "--users-dir", str(tmp_path),
    )  # fmt: skip
    assert out.returncode == 0 and "Traceback" not in out.stderr, out.stderr
    assert "No speech was heard in the audio." in out.stdout
    assert "Done:" not in out.stdout


def test_a_folder_that_cannot_be_written_is_one_line_and_the_session_goes_on(tmp_path):
    """Tried as a user: --users-dir /proc/x ended the session with a traceback after the first
    command, --sessions-dir /proc/x before it."""
    a_file = tmp_path / "notes.txt"
    a_file.write_text("not a folder\n")
    out = run("run", "--plain", "--sessions-dir", str(a_file / "logs"), "--user", "ada")
    assert out.returncode == 1 and "Traceback" not in out.stderr
    assert "can't use" in out.stderr and "notes.txt" in out.stderr
    out = run(
        "run", "--plain", "--no-record", "--users-dir", str(a_file / "users"), "--user", "ada",
        stdin="move up\nmove down\n",
    )  # fmt: skip
    assert out.returncode == 0 and "Traceback" not in out.stderr
    assert out.stdout.count("I can't keep what I learn of your habits") == 1  # said once
    assert "Done: move down." in out.stdout  # the session went on
    assert "could not be kept" in out.stdout


@pytest.mark.parametrize(
    "command",
    [["run", "--seed", "-5"], ["corpus", "generate", "--seed", "x"], ["experiment", "study",
     "--jobs", "0"]],
)  # fmt: skip
def test_a_number_out_of_range_is_a_usage_error(command):
    out = run(*command)
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert "error: argument --" in out.stderr
