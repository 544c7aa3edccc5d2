"""Whisper benchmark: Whisper tiny.en held to the phrases, alone and as PocketSphinx's fallback.

    .venv/bin/python -m benchmarks whisper [--quick]

Needs the ``whisper`` extra (``bash scripts/install.sh --dev`` installs it). Every fixture is
replayed as in ``benchmarks speech`` (denoiser -> endpointer -> recognizer -> parser; Whisper
hears the audio from before the denoiser):

- ``fallback_*``: ``--engine pocketsphinx+whisper``, where Whisper is asked only about the
  utterances PocketSphinx rejects as out of grammar (``fallback_asked`` of ``fallback_utterances``);
- ``whisper_*``: ``--engine whisper``, Whisper alone;
- ``*_path_{clean,10db}_denoise_rtf_*``: CPU seconds per audio second of the whole path
  (denoiser, endpointer, recognizers, parser) on one core, per clip, for the clean and the 10 dB
  command clips;
- ``fallback_live_*``: end of speech -> parsed command for natural command clips played in real
  time through the microphone path, decoded early as ``run --speech`` does (``benchmarks speech``);
- ``whisper_rss_mb``: resident memory a fresh interpreter gains by loading the model.
"""

from __future__ import annotations

from benchmarks.bench_speech import _live_latency, _rss_delta_mb


def _path_rtf(rec, parser, entries, prefix: str) -> dict[str, float]:
    from assistant.speech.evaluate import path_rtf_figures

    out: dict[str, float] = {}
    for level in (None, 10):
        clips = [e for e in entries if e["category"] in ("command", "meta")
                 and e.get("snr_db") == level]  # fmt: skip
        name = "clean" if level is None else f"{level}db"
        out.update(path_rtf_figures(rec, parser, clips, f"{prefix}_path_{name}", denoise=(True,)))
    return out


def run(quick: bool = False) -> dict[str, object]:
    from assistant.language.parser import CommandParser
    from assistant.speech.engines import whisper_fallback
    from assistant.speech.evaluate import load_manifest, replay_manifest, summarize
    from assistant.speech.phrases import grammar_phrases
    from assistant.speech.pocketsphinx import PocketSphinxRecognizer
    from assistant.speech.whisper import WhisperRecognizer

    entries = load_manifest()
    if quick:
        entries = [e for e in entries if e.get("split") in ("tune", "none")][:40] + [
            e for e in entries if e.get("split") == "natural"
        ][:40]  # the live latency is measured on natural voices
    parser = CommandParser()
    phrases = grammar_phrases()
    whisper = WhisperRecognizer(phrases)
    fallback = whisper_fallback(PocketSphinxRecognizer(phrases), whisper)
    figures: dict[str, object] = {}
    results = replay_manifest(fallback, parser, entries)
    figures.update({f"fallback_{k}": v for k, v in summarize(results).items()})
    figures["fallback_asked"] = fallback.asked
    figures["fallback_utterances"] = sum(len(r.heard) for r in results)
    figures.update(_path_rtf(fallback, parser, entries, "fallback"))
    figures.update(
        {f"fallback_{k}": v for k, v in _live_latency(fallback, parser, entries, quick).items()}
    )
    alone = summarize(replay_manifest(whisper, parser, entries))
    figures.update({f"whisper_{k}": v for k, v in alone.items()})
    figures["whisper_rss_mb"] = _rss_delta_mb("whisper")
    return figures
