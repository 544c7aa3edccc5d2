"""The microphone path without a sound card: the same stream interface, driven from a file."""

from __future__ import annotations

import sys
import threading

import pytest

from assistant.errors import AudioUnavailable
from assistant.paths import FIXTURES_DIR
from assistant.speech.filestream import file_stream_factory
from assistant.speech.microphone import (
    InputDevice,
    list_input_devices,
    open_microphone,
    resolve_device,
)
from assistant.speech.sources import file_utterances


def fixture_path(stem: str):
    return FIXTURES_DIR / f"{stem}.flac"


DEVICES = [
    InputDevice(0, "HDA Intel PCH: ALC3246 Analog (hw:0,0)", 2, 44_100.0, "ALSA", False),
    InputDevice(4, "USB PnP Sound Device: Audio (hw:1,0)", 1, 48_000.0, "ALSA", False),
    InputDevice(7, "default", 32, 44_100.0, "ALSA", True),
]


def test_device_by_index_name_and_default():
    assert resolve_device(4, DEVICES).index == 4
    assert resolve_device("4", DEVICES).index == 4
    assert resolve_device("usb", DEVICES).index == 4
    assert resolve_device("DEFAULT", DEVICES).index == 7
    assert resolve_device(None, DEVICES).index == 7


def test_ambiguous_or_unknown_device_lists_the_candidates():
    with pytest.raises(AudioUnavailable, match=r"several input devices; pick one of: 0: HDA"):
        resolve_device("hw:", DEVICES)
    with pytest.raises(AudioUnavailable, match=r"pick one of: 0: HDA.*4: USB.*7: default"):
        resolve_device("blue yeti", DEVICES)
    with pytest.raises(AudioUnavailable, match=r"no input device with index 9"):
        resolve_device(9, DEVICES)


def test_no_input_device_says_so():
    with pytest.raises(AudioUnavailable, match="no input device found"):
        resolve_device(None, [])
    with (
        pytest.raises(AudioUnavailable, match="no input device found"),
        open_microphone(devices=[]),
    ):
        pass


def test_missing_portaudio_says_what_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "sounddevice", None)  # import now fails, as without PortAudio
    with pytest.raises(AudioUnavailable, match="install libportaudio2"):
        list_input_devices()
    with pytest.raises(AudioUnavailable, match="install libportaudio2"), open_microphone():
        pass


def test_the_real_portaudio_answers_with_devices_or_a_clear_error():
    """On this machine (no sound card) PortAudio loads and lists no input, or lists real ones."""
    try:
        devices = list_input_devices()
    except AudioUnavailable as e:
        assert "PortAudio" in str(e)
        return
    if not devices:
        with pytest.raises(AudioUnavailable, match="no input device"), open_microphone():
            pass


@pytest.mark.parametrize("rate", [16_000, 44_100])
def test_file_driven_stream_gives_the_same_utterances_as_the_file(rate):
    """Callback thread -> queue -> (resampler) -> endpointer, exactly the live path."""
    from assistant.speech.endpoint import utterances

    path = fixture_path("vad-pause")
    with open_microphone(stream_factory=file_stream_factory(path, samplerate=rate)) as listening:
        live = list(utterances(listening, source="microphone"))
    offline = list(file_utterances(path))
    assert len(live) == len(offline) == 2
    assert all(u.source == "microphone" for u in live)
    for a, b in zip(live, offline, strict=True):
        assert abs(a.start_s - b.start_s) < 0.1
        assert abs(a.end_s - b.end_s) < 0.1


def test_live_stream_is_heard_end_to_end(pipeline):
    path = fixture_path("vad-pause")
    with open_microphone(stream_factory=file_stream_factory(path)) as listening:
        heard = list(pipeline.heard(listening, source="microphone"))
    assert [h.parse.kind for h in heard] == ["command", "command"]
    assert [c.primitive for h in heard for c in h.parse.commands] == ["L", "O"]
    assert all(h.latency_ms >= 0 for h in heard)


def test_push_to_talk_from_another_thread():
    """A key handler on another thread presses and releases; the markers reach the endpointer
    in order with the audio, and the utterance spans the press."""
    import time

    from assistant.speech.endpoint import Closed, Endpointer, EndpointerConfig
    from assistant.speech.pipeline import PRESS, RELEASE

    path = fixture_path("vad-long-silence")  # 5 s silence, a command, 5 s silence
    factory = file_stream_factory(path, realtime=True, speed=10.0)  # 10x real time: ~1.1 s

    def keys(listening):
        time.sleep(0.42)  # ~4.2 s into the audio
        listening.press()
        time.sleep(0.25)  # ~6.7 s
        listening.release()

    ep = Endpointer(EndpointerConfig(mode="push"))
    got = []
    with open_microphone(stream_factory=factory) as listening:
        presser = threading.Thread(target=keys, args=(listening,))
        presser.start()
        for item in listening:
            if item == PRESS:
                ep.press()
            else:
                got += [e.utterance for e in (ep.release() if item == RELEASE else ep.feed(item))
                        if isinstance(e, Closed)]  # fmt: skip
        presser.join()
    assert len(got) == 1
    # Loose bounds: thread scheduling on a busy machine moves the press by tens of ms.
    assert 3.0 < got[0].start_s < 5.0 and 5.5 < got[0].end_s < 8.5


def test_audio_the_sound_card_lost_is_said_once(caplog):
    """An input overflow (the CPU fell behind) loses words: the user is told why, once."""

    def overflowing(**kwargs):
        callback = kwargs["callback"]
        kwargs["callback"] = lambda data, frames, when, status: callback(
            data, frames, when, "input overflow"
        )
        return file_stream_factory(fixture_path("vad-pause"))(**kwargs)

    with caplog.at_level("WARNING"), open_microphone(stream_factory=overflowing) as listening:
        blocks = list(listening)
    assert len(blocks) > 1 and listening.overflows == len(blocks)
    lost = [r for r in caplog.records if "lost audio" in r.getMessage()]
    assert len(lost) == 1 and "words may be missing" in lost[0].getMessage()


ALSA_FILE_MICROPHONE = """\
pcm.!default {{
    type plug
    slave {{
        pcm {{ type file slave.pcm "null" file "/dev/null" infile "{raw}" format "raw" }}
        format S16_LE
        rate 16000
        channels 1
    }}
}}
"""
"""An ALSA default input that plays a raw file in (alsa-lib's own file and null plugins)."""

HEAR_THE_DEFAULT_MICROPHONE = """\
import argparse
from assistant.app import build_speech_pipeline
from assistant.speech.microphone import open_microphone
from assistant.speech.types import Heard
from assistant.tui.cli import voice_source
print("source", voice_source(argparse.Namespace(typed=False, speech=None))[0])
with build_speech_pipeline("whisper") as pipeline, open_microphone() as mic:
    heard = next(e for e in pipeline.events(mic, source="microphone") if isinstance(e, Heard))
print("heard", heard.parse.kind, [c.primitive for c in heard.parse.commands])
"""


def test_a_person_is_heard_through_portaudio_from_the_default_microphone(tmp_path):
    """PortAudio's real capture stream, with no sound card: ALSA's default input plays a
    person's "left" (Speech Commands) in. The app, finding it, listens to it by default."""
    import subprocess

    import numpy as np

    from assistant.speech.sources import read_audio

    person = FIXTURES_DIR / "real/speech-commands/left/nesl_0d393936_nohash_0.wav"
    silence = np.zeros(16_000, np.int16)
    raw = tmp_path / "room.raw"
    raw.write_bytes(np.concatenate([silence, read_audio(person), silence, silence]).tobytes())
    (tmp_path / ".asoundrc").write_text(ALSA_FILE_MICROPHONE.format(raw=raw))
    env = {"HOME": str(tmp_path), "PATH": "/usr/bin:/bin"}
    try:
        done = subprocess.run([sys.executable, "-c", HEAR_THE_DEFAULT_MICROPHONE], env=env,
                              capture_output=True, text=True, timeout=120)  # fmt: skip
    except subprocess.TimeoutExpired:
        pytest.fail("nothing was heard from the default microphone")
    if "source None" in done.stdout:
        pytest.skip("this PortAudio lists no ALSA input (no ALSA, or not built with it)")
    assert done.returncode == 0, done.stderr[-2000:]
    assert "source mic" in done.stdout
    assert "heard command ['L']" in done.stdout
