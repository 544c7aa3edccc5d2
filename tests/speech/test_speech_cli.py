"""``grasp-assistant replay``, ``devices`` and ``models`` from the command line."""

from __future__ import annotations

import json

import pytest

from assistant.cli import main
from assistant.paths import FIXTURES_DIR

KEYS = {"file", "engine", "heard", "nbest", "confidence", "kind", "commands", "latency_ms"}


def test_replay_json_one_object_per_utterance(capsys):
    files = [str(FIXTURES_DIR / "vad-pause.flac"), str(FIXTURES_DIR / "noise-clap-1.flac")]
    assert main(["replay", "--json", "--engine", "pocketsphinx", *files]) == 0
    lines = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
    assert len(lines) == 3  # two commands in vad-pause, one "no speech" line for the claps
    assert all(set(x) >= KEYS for x in lines)
    assert [x["kind"] for x in lines[:2]] == ["command", "command"]
    assert [x["commands"][0]["primitive"] for x in lines[:2]] == ["L", "O"]
    assert lines[0]["engine"] == "pocketsphinx" and lines[0]["latency_ms"] > 0
    assert lines[2]["kind"] == "rejected" and lines[2]["commands"] == []


def test_replay_bad_file_is_one_clear_line_and_others_go_on(tmp_path, capsys):
    """Issue 16: the others are still replayed, but the exit code says one failed."""
    bad = tmp_path / "notes.wav"
    bad.write_text("not audio at all")
    good = FIXTURES_DIR / "real/speech-commands/left/nesl_0d393936_nohash_0.wav"
    assert main(["replay", str(bad), str(good)]) == 1
    captured = capsys.readouterr()
    assert "1 of 2 file(s) could not be read" in captured.err
    out = captured.out.splitlines()
    assert "not a readable audio file" in out[0] and "notes.wav" in out[0]
    assert "Traceback" not in "\n".join(out)
    assert "L/default" in out[1]


def test_replay_only_bad_files_exits_1(tmp_path, capsys):
    bad = tmp_path / "empty.wav"
    bad.write_bytes(b"")
    assert main(["replay", "--json", str(bad)]) == 1
    (line,) = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
    assert line["kind"] == "rejected" and line["error"]


@pytest.mark.parametrize(
    ("engine", "option", "message"),
    [
        ("vosk", "--vosk-model", "not a Vosk model folder"),
        ("pocketsphinx", "--whisper-model", "--whisper-model: a Whisper model is used only by"),
    ],
    ids=["vosk without a model", "a whisper model without whisper"],
)
def test_a_model_option_that_cannot_be_used_is_one_line(engine, option, message, tmp_path, capsys):
    code = main(["replay", "--engine", engine, option, str(tmp_path),
                 str(FIXTURES_DIR / "vad-pause.flac")])  # fmt: skip
    assert code == 1
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_devices_json_is_a_list_even_with_no_device(monkeypatch, capsys):
    """Issue 16: it printed nothing at all when there was no microphone."""
    from assistant.speech import microphone

    monkeypatch.setattr(microphone, "list_input_devices", lambda: [])
    assert main(["devices", "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == []


def test_devices_and_models_list(capsys):
    assert main(["devices"]) in (0, 1)
    captured = capsys.readouterr()
    assert "input device" in (captured.out + captured.err)
    assert main(["models", "list"]) == 0
    out = capsys.readouterr().out
    assert "vosk-small-en-us" in out and "pocketsphinx" in out


def test_models_fetch_unknown_name_is_one_line(capsys, tmp_path):
    assert main(["models", "fetch", "nope", "--dest", str(tmp_path)]) == 1
    assert "unknown model 'nope'" in capsys.readouterr().err


def test_replay_execute_moves_the_simulated_arm(capsys):
    """End to end: audio -> PocketSphinx -> parser -> dialogue -> PyBullet A255."""
    files = [str(FIXTURES_DIR / "vad-pause.flac"), str(FIXTURES_DIR / "noise-cough-1.flac")]
    code = main(["replay", "--json", "--execute", "--engine", "pocketsphinx", *files])
    assert code == 0
    lines = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
    assert [x["executed"] for x in lines[:2]] == [[True], [True]]
    assert lines[2]["kind"] == "rejected" and lines[2].get("executed", []) == []


def test_replay_raw_pcm_from_stdin(monkeypatch, capsys):
    import io
    import sys

    import numpy as np
    import soxr

    from assistant.speech.sources import read_audio

    x = read_audio(FIXTURES_DIR / "vad-clipped-start.flac").astype(np.float32) / 32768
    pcm = (np.repeat(soxr.resample(x, 16_000, 8_000)[:, None], 2, axis=1) * 32767).astype("<i2")
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(pcm.tobytes())))
    args = ["replay", "--json", "--engine", "pocketsphinx", "--pcm-rate", "8000"]
    assert main([*args, "--pcm-channels", "2", "-"]) == 0
    (line,) = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
    assert line["file"] == "-" and line["kind"] == "command"
    assert line["commands"][0]["primitive"] == "L"


def test_replay_says_when_the_room_is_too_noisy(capsys):
    """A rejection in heavy noise says why (the voice barely above the background); a clean
    command gets no such hint, and its JSON line has no noise figure to report."""
    noisy = str(FIXTURES_DIR / "non-011-pink-5db.flac")  # a sentence in pink noise at 5 dB
    clean = str(FIXTURES_DIR / "cmd-011-tune-clean.flac")  # "move down a little", no noise
    assert main(["replay", "--engine", "pocketsphinx", noisy, clean]) == 0
    out = capsys.readouterr().out
    noisy_part, clean_part = out.split("cmd-011-tune-clean.flac")
    assert "rejected" in noisy_part and "It's noisy here" in noisy_part
    assert "D/" in clean_part and "noisy" not in clean_part
    assert main(["replay", "--json", "--engine", "pocketsphinx", noisy, clean]) == 0
    lines = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
    assert 2.0 < lines[0]["snr_db"] < 12.0  # mixed at 5 dB SNR
    assert lines[-1]["snr_db"] is None  # digital silence around it: no background to measure
