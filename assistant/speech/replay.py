"""Replay audio files through the live path: the same ``SpeechPipeline`` the microphone feeds.

Each file is read (any rate/channels), split into utterances by the same endpointer the
microphone uses, recognized and decided; ``replay_file`` yields one ``ReplayResult`` per utterance
(or one saying ``no_speech`` when the file holds none), and a file that is not audio yields one
result with its error instead of stopping the others.
"""

from __future__ import annotations

import logging
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from assistant.errors import AudioFormatError
from assistant.language.types import ParseKind, ParseResult
from assistant.speech.pipeline import SpeechPipeline
from assistant.speech.sources import file_blocks, file_utterances, pcm_blocks
from assistant.speech.types import Heard

_LOGGER = logging.getLogger(__name__)


@dataclass(frozen=True, slots=True)
class ReplayResult:
    """One utterance of a replayed file (or the file's error)."""

    file: str
    engine: str
    index: int
    """0-based utterance number within the file."""
    heard: Heard | None
    """None when the file failed or held no speech."""
    error: str | None = None
    """What was wrong with the file (``AudioFormatError`` text), else None."""

    @property
    def parse(self) -> ParseResult:
        if self.heard is not None:
            return self.heard.parse
        return ParseResult(
            text="", kind=ParseKind.REJECTED, reason="bad_audio" if self.error else "no_speech"
        )

    def to_dict(self) -> dict[str, Any]:
        """The ``replay --json`` object: file, engine, heard, nbest, confidence, kind, commands."""
        parse = self.parse.to_dict()
        h = self.heard
        return {
            "file": self.file,
            "engine": self.engine,
            "heard": h.transcript.text if h else "",
            "nbest": [x.to_dict() for x in h.transcript.nbest] if h else [],
            "confidence": round(h.transcript.confidence, 4) if h else 0.0,
            "kind": parse["kind"],
            "commands": parse["commands"],
            "latency_ms": round(h.latency_ms, 2) if h else None,
            "meta": parse["meta"],
            "reason": parse["reason"],
            "utterance": self.index,
            "start_s": round(h.utterance.start_s, 3) if h else None,
            "end_s": round(h.utterance.end_s, 3) if h else None,
            "rtf": round(h.transcript.rtf, 4) if h else None,
            "snr_db": (
                round(h.utterance.snr_db, 1) if h and h.utterance.snr_db is not None else None
            ),
            "ask": bool(h and h.ask),
            "error": self.error,
        }


def replay_file(
    path: Path | str,
    pipeline: SpeechPipeline,
    *,
    whole: bool = False,
    pcm_rate_hz: int = 16_000,
    pcm_channels: int = 1,
) -> Iterator[ReplayResult]:
    """Hear every utterance of one file, or of raw s16le PCM on stdin when ``path`` is "-"."""
    name = str(path)
    engine = pipeline.name
    try:
        if name == "-":
            import sys

            blocks = pcm_blocks(sys.stdin.buffer, rate_hz=pcm_rate_hz, channels=pcm_channels)
            heard = pipeline.heard(blocks, source="stdin")
        elif whole:
            heard = (pipeline.hear(u) for u in file_utterances(path, whole=True))
        else:
            heard = pipeline.heard(file_blocks(path), source="file", path=name)  # reads now
    except AudioFormatError as e:
        _LOGGER.debug("replay: %s", e)
        yield ReplayResult(name, engine, 0, None, error=str(e))
        return
    count = 0
    # Each utterance is recognized as soon as the endpointer closes it, as from a microphone,
    # so its latency runs from that moment.
    for i, h in enumerate(heard):
        count += 1
        yield ReplayResult(name, engine, i, h)
    if count == 0:
        yield ReplayResult(name, engine, 0, None)


def describe(result: ReplayResult) -> str:
    """A human line for one result (the CLI's plain output)."""
    d = result.to_dict()
    if result.error:
        return f"{d['file']}: {result.error}"
    head = f"{d['file']}#{d['utterance']}" if d["utterance"] else d["file"]
    if result.heard is None:
        return f"{head}: no speech found"
    nbest = ", ".join(f"{x['text']!r} {x['confidence']:.2f}" for x in d["nbest"][:3]) or "-"
    if d["kind"] == "command":
        what = " + ".join(f"{c['primitive']}/{c['magnitude']}" for c in d["commands"])
    elif d["kind"] == "meta":
        what = f"meta {d['meta']}"
    else:
        what = f"rejected ({d['reason']})"
    if d["ask"]:
        what += ", would ask first"
    snr = "" if d["snr_db"] is None else f", {d['snr_db']:.0f} dB over the background"
    return (
        f"{head}: heard {d['heard']!r} conf {d['confidence']:.2f} -> {what}  "
        f"[{d['latency_ms']:.0f} ms, rtf {d['rtf']:.3f}{snr}; n-best: {nbest}]"
    )
