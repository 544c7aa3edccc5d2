"""Score a recognizer on the fixture manifest: command accuracy per noise level, false accepts.

Used by ``benchmarks/bench_speech.py``, which reports the rates (tests check behaviours on
a few clips each). A command clip counts as right when exactly one utterance is accepted and its
parse has the expected kind, primitives and magnitudes (or meta name); a non-command or noise
clip is a false accept when any of its utterances is accepted.
"""

from __future__ import annotations

import json
import statistics
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from assistant import paths
from assistant.language.types import ParseKind
from assistant.speech.hear import meaning
from assistant.speech.pipeline import SpeechPipeline
from assistant.speech.types import Heard

COMMAND_CATEGORIES = ("command", "meta")
REJECT_CATEGORIES = ("noncommand", "noise")


def load_manifest(folder: Path = paths.FIXTURES_DIR) -> list[dict[str, Any]]:
    """The manifest's file entries."""
    return json.loads((folder / "manifest.json").read_text())["files"]


def expectation(parse_dict: dict[str, Any]) -> tuple:
    """What must match: kind, (primitive, magnitude) pairs, meta name."""
    return (
        parse_dict["kind"],
        tuple((c["primitive"], c["magnitude"]) for c in parse_dict.get("commands", [])),
        parse_dict.get("meta"),
    )


def heard_key(heard: Heard) -> tuple:
    """What ``heard`` asks for, in the form of ``expectation`` (``hear.meaning``)."""
    return meaning(heard.parse) or ("rejected", (), None)


@dataclass(frozen=True, slots=True)
class ClipResult:
    """One fixture replayed."""

    entry: dict[str, Any]
    heard: tuple[Heard, ...]

    @property
    def accepted(self) -> tuple[Heard, ...]:
        """What would be acted on without asking first."""
        return tuple(h for h in self.heard if h.parse.kind is not ParseKind.REJECTED and not h.ask)

    @property
    def expected(self) -> list[tuple]:
        """What was said, segment by segment, in the form of ``expectation``."""
        return [expectation(s) for s in self.entry["segments"]]

    @property
    def correct(self) -> bool:
        """For a command clip: exactly the expected command(s) were accepted."""
        return [heard_key(h) for h in self.accepted] == self.expected

    @property
    def wrong_motion(self) -> bool:
        """A motion was carried out that was not said (a halt, a question or a stray "no" beside
        the command said is none)."""
        want = self.expected
        return any(
            h.parse.kind is ParseKind.COMMAND and heard_key(h) not in want for h in self.accepted
        )

    @property
    def false_accept(self) -> bool:
        return bool(self.accepted) and self.entry["category"] in REJECT_CATEGORIES


def replay_manifest(
    pipeline: SpeechPipeline,
    entries: Iterable[dict[str, Any]],
    folder: Path = paths.FIXTURES_DIR,
) -> list[ClipResult]:
    """Replay every entry's file through the speech pipeline, as from a microphone."""
    return [ClipResult(e, tuple(pipeline.hear_file(folder / e["file"]))) for e in entries]


def path_cpu_ratios(
    pipeline: SpeechPipeline,
    entries: Iterable[dict[str, Any]],
    folder: Path = paths.FIXTURES_DIR,
) -> list[float]:
    """CPU seconds per audio second of each entry's whole path (endpointer, denoiser when on,
    recognizer, decision), on every thread of this process: the pipeline's real-time factor."""
    import time

    from assistant.speech.sources import read_audio

    ratios = []
    for e in entries:
        path = folder / e["file"]
        seconds = len(read_audio(path)) / 16_000
        t0 = time.process_time()
        pipeline.hear_file(path)
        ratios.append((time.process_time() - t0) / seconds)
    return ratios


def rtf_figures(pipeline: SpeechPipeline, entries: list[dict[str, Any]], prefix: str) -> dict:
    """``path_cpu_ratios`` summarized: ``{prefix}_rtf_median``, ``_rtf_p95``, ``_clips``."""
    ratios = sorted(path_cpu_ratios(pipeline, entries))
    return {
        f"{prefix}_rtf_median": statistics.median(ratios),
        f"{prefix}_rtf_p95": ratios[int(0.95 * (len(ratios) - 1))],
        f"{prefix}_clips": len(entries),
    }


def _level(e: dict[str, Any]) -> str:
    return "clean" if e.get("snr_db") is None else f"{e['snr_db']}db"


def summarize(results: list[ClipResult]) -> dict[str, Any]:
    """Accuracy per split and noise level, false accepts, latency and RTF figures."""
    acc: dict[str, list[int]] = {}
    for r in results:
        if r.entry["category"] not in COMMAND_CATEGORIES:
            continue
        for key in (
            f"accuracy_{_level(r.entry)}",
            f"accuracy_{r.entry['split']}_{_level(r.entry)}",
        ):
            acc.setdefault(key, []).append(int(r.correct))
    figures: dict[str, Any] = {k: sum(v) / len(v) for k, v in sorted(acc.items())}
    figures.update({f"n_{k.removeprefix('accuracy_')}": len(v) for k, v in sorted(acc.items())})
    rejects = [r for r in results if r.entry["category"] in REJECT_CATEGORIES]
    figures["false_accept_rate"] = sum(r.false_accept for r in rejects) / max(1, len(rejects))
    figures["false_accepts"] = sum(r.false_accept for r in rejects)
    figures["n_reject_clips"] = len(rejects)
    for split in sorted({r.entry["split"] for r in rejects if r.entry["category"] == "noncommand"}):
        said = [r for r in rejects if r.entry["split"] == split]
        figures[f"false_accepts_{split}"] = sum(r.false_accept for r in said)
        figures[f"n_reject_clips_{split}"] = len(said)
    commands = [r for r in results if r.entry["category"] in COMMAND_CATEGORIES]
    wrong = [r for r in commands if r.accepted and not r.correct]
    figures["wrong_command_executed_rate"] = len(wrong) / max(1, len(commands))
    halted = [r for r in wrong if all(heard_key(h)[2] == "stop" for h in r.accepted)]
    figures["halted_instead_rate"] = len(halted) / max(1, len(commands))
    # (a stop taken where a command was said is safe, a halt, but the command is not done)
    figures["wrong_motion_rate"] = sum(r.wrong_motion for r in commands) / max(1, len(commands))
    for level in sorted({_level(r.entry) for r in commands}):
        said = [r for r in commands if _level(r.entry) == level]
        figures[f"wrong_motion_rate_{level}"] = sum(r.wrong_motion for r in said) / len(said)
    lat = [h.latency_ms for r in results for h in r.heard]
    rtf = [h.transcript.rtf for r in results for h in r.heard]
    if lat:
        figures["latency_median_ms"] = statistics.median(lat)
        figures["latency_p95_ms"] = sorted(lat)[int(0.95 * (len(lat) - 1))]
        figures["rtf_median"] = statistics.median(rtf)
        figures["rtf_p95"] = sorted(rtf)[int(0.95 * (len(rtf) - 1))]
    return figures
