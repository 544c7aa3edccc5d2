"""Real-noise benchmark: the recognizers in recorded noise that no fixture was made from.

    .venv/bin/python -m benchmarks realnoise [--quick]

The fixtures' noises are made by sox and espeak-ng; these are recordings. They come from two
Debian packages (``bash scripts/install.sh --dev`` installs them; GPL-2+, so they are mixed here
at run time and never committed):

- ``typing``: the key presses and releases of an IBM Model M keyboard, recorded for
  ``bucklespring-data``, strung together at a typist's pace: what a user at this terminal makes
  while the microphone is open;
- ``talker``: one person speaking beside the user, a conversation nobody meant for the arm
  (the Dutch voice actors of the game Fish Fillets NG, ``fillets-ng-data-nl``);
- ``chatter``: four of them at once, the noise of a room of people.

Each is mixed into the natural voices' clean command clips at 20, 10 and 5 dB SNR, the way the
fixtures are (``scripts/make_fixtures.py``: SNR over the speech's active frames), and played
alone as audio that must never become a command. Figures, per engine (``whisper``, the default,
and ``pocketsphinx``), each through the whole speech pipeline:

- ``{engine}_accuracy_{noise}_{level}``: command clips right (primitive and magnitude exact);
- ``{engine}_wrong_command_executed_rate``: command clips where another command was executed;
- ``{engine}_false_accepts_{noise}`` of ``n_alone_{noise}`` clips of the noise alone.

Everything random comes from one seed, so a run reproduces exactly.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

KEYS_DIR = Path("/usr/share/buckle/wav")
"""``bucklespring-data``: ``<scancode>-0.wav`` is a key's press, ``<scancode>-1.wav`` its
release (44.1 kHz)."""
VOICES_DIR = Path("/usr/share/games/fillets-ng/sound")
"""``fillets-ng-data-nl``: the game's Dutch dialogue, ``<scene>/nl/*.ogg`` (22 kHz)."""
APT_PACKAGES = ("bucklespring-data", "fillets-ng-data-nl")
NOISES = ("typing", "talker", "chatter")
LEVELS_DB = (20, 10, 5)
ENGINES = ("whisper", "pocketsphinx")
NOISE_S = 90.0
"""Seconds of each noise made; every clip takes a random slice of it."""
ALONE_CLIPS = 12
ALONE_S = 4.0
SEED = 2010
RATE_HZ = 16_000


def _read(path: Path) -> np.ndarray:
    from assistant.speech.sources import read_audio

    return read_audio(path).astype(np.float32) / 32768.0


def _normalized(x: np.ndarray) -> np.ndarray:
    return x / (np.sqrt(np.mean(x**2)) + 1e-12)


def typing(seconds: float, rng: np.random.Generator) -> np.ndarray:
    """A typist: 3 to 10 keys a second, each pressed and released 60-140 ms later, with a
    pause of 0.3-1.2 s after about one key in seven (the end of a word, a moment's thought)."""
    sounds = {path.name: _read(path) for path in KEYS_DIR.glob("*.wav")}
    presses = sorted(name for name in sounds if name.endswith("-0.wav"))
    out = np.zeros(int(seconds * RATE_HZ), np.float32)
    t = float(rng.uniform(0.0, 0.3))
    while t < seconds:
        press = presses[int(rng.integers(len(presses)))]
        release = press.removesuffix("0.wav") + "1.wav"
        for name, at in ((press, t), (release, t + float(rng.uniform(0.06, 0.14)))):
            if name in sounds:
                _add(out, sounds[name], int(at * RATE_HZ))
        t += float(rng.uniform(0.1, 0.33))
        if rng.random() < 1 / 7:
            t += float(rng.uniform(0.3, 1.2))
    return _normalized(out)


def talkers(seconds: float, rng: np.random.Generator, layers: int) -> np.ndarray:
    """``layers`` people talking at once, each one line after another with 0-250 ms between.
    (A few of the game's files hold no audio; they are skipped.)"""
    from assistant.errors import AudioFormatError

    lines = sorted(VOICES_DIR.glob("*/nl/*.ogg"))
    out = np.zeros(int(seconds * RATE_HZ), np.float32)
    for _ in range(layers):
        pos = int(rng.integers(0, RATE_HZ))
        while pos < len(out):
            try:
                line = _read(lines[int(rng.integers(len(lines)))])
            except AudioFormatError:
                continue
            _add(out, line, pos)
            pos += len(line) + int(rng.integers(0, RATE_HZ // 4))
    return _normalized(out)


def _add(out: np.ndarray, clip: np.ndarray, at: int) -> None:
    end = min(len(out), at + len(clip))
    if at < end:
        out[at:end] += clip[: end - at]


def _missing() -> list[str]:
    found = {"bucklespring-data": KEYS_DIR.glob("*-0.wav"),
             "fillets-ng-data-nl": VOICES_DIR.glob("*/nl/*.ogg")}  # fmt: skip
    return [pkg for pkg in APT_PACKAGES if next(found[pkg], None) is None]


def _clips(folder: Path, rng: np.random.Generator, quick: bool) -> list[dict]:
    """Write every mixed and every noise-alone clip into ``folder``; return their entries."""
    import scripts.make_fixtures as fx
    from assistant import paths
    from assistant.speech.evaluate import COMMAND_CATEGORIES, load_manifest

    commands = [e for e in load_manifest() if e["split"] == "natural" and e["snr_db"] is None
                and e["category"] in COMMAND_CATEGORIES]  # fmt: skip
    if quick:
        commands = commands[:12]
    noises = {"typing": typing(NOISE_S, rng), "talker": talkers(NOISE_S, rng, 1),
              "chatter": talkers(NOISE_S, rng, 4)}  # fmt: skip
    entries: list[dict] = []
    for e in commands:
        clean = _read(paths.FIXTURES_DIR / e["file"])
        for kind in NOISES:
            for snr in LEVELS_DB:
                name = f"{kind}-{snr}db-{e['file']}"
                fx.write(folder / name, fx.mix_at(clean, noises[kind], snr, rng))
                entries.append({**e, "file": name, "split": kind, "snr_db": snr, "noise": kind})
    n = int(ALONE_S * RATE_HZ)
    for kind in NOISES:
        for i in range(ALONE_CLIPS // (3 if quick else 1)):
            start = int(rng.integers(0, len(noises[kind]) - n))
            name = f"{kind}-alone-{i:02d}.flac"
            fx.write(folder / name, noises[kind][start : start + n])
            entries.append({"file": name, "category": "noise", "split": kind, "snr_db": None,
                            "noise": kind, "segments": []})  # fmt: skip
    return entries


def _pipelines(parser) -> list[tuple[str, object]]:
    """(name, speech pipeline) for each engine measured."""
    from assistant.app import build_speech_pipeline

    return [(name, build_speech_pipeline(name, parser=parser)) for name in ENGINES]


def run(quick: bool = False) -> dict[str, object]:
    from assistant.language.parser import CommandParser
    from assistant.speech.evaluate import replay_manifest, summarize

    missing = _missing()
    if missing:
        return {"skipped": f"needs the recordings: sudo apt-get install {' '.join(missing)}"}
    parser = CommandParser()
    figures: dict[str, object] = {}
    with tempfile.TemporaryDirectory(prefix="realnoise-") as tmp:
        folder = Path(tmp)
        entries = _clips(folder, np.random.default_rng(SEED), quick)
        for name, pipeline in _pipelines(parser):
            with pipeline:
                results = replay_manifest(pipeline, entries, folder=folder)
            measured = summarize(results)  # accuracy per split (the noise) and level
            for kind in NOISES:
                for snr in LEVELS_DB:
                    key = f"accuracy_{kind}_{snr}db"
                    figures[f"{name}_{key}"] = measured[key]
            key = "wrong_command_executed_rate"
            figures[f"{name}_{key}"] = measured[key]
            for kind in NOISES:
                alone = [r for r in results if r.entry["split"] == kind]
                figures[f"{name}_false_accepts_{kind}"] = sum(r.false_accept for r in alone)
        commands = [e for e in entries if e["category"] != "noise"]
        figures["n_commands_per_level"] = len(commands) // (len(NOISES) * len(LEVELS_DB))
        figures.update({f"n_alone_{kind}": sum(e["category"] == "noise" and e["split"] == kind
                                               for e in entries) for kind in NOISES})  # fmt: skip
    return figures
