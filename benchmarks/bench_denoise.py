"""Denoiser benchmark: what RNNoise costs per second of audio, on one core, on and off.

    .venv/bin/python -m benchmarks denoise [--quick]

- ``denoise_on_rtf``: CPU seconds per audio second while the gate keeps RNNoise on (30 s of
  white noise at -30 dBFS, fed in 30 ms blocks as the microphone does), median of runs;
- ``denoise_off_rtf``: the same for a quiet room (noise at -70 dBFS), where the gate passes the
  audio through;
- ``path_10db_rtf_*``: the whole path (denoiser, endpointer, PocketSphinx, parser) per second of
  the natural voices' 10 dB clips, with and without the denoiser: the worst case for the budget,
  since RNNoise is on for the whole clip there.
"""

from __future__ import annotations

import statistics
import time


def _rtf_of_stream(samples, runs: int) -> float:
    from assistant.speech.denoise import Denoiser
    from assistant.speech.sources import blocks_of

    ratios = []
    for _ in range(runs):
        d = Denoiser()
        t0 = time.process_time()
        for block in blocks_of(samples):
            d.process(block.samples)
        d.flush()
        ratios.append((time.process_time() - t0) / (len(samples) / 16_000))
    return statistics.median(ratios)


def run(quick: bool = False) -> dict[str, object]:
    import numpy as np

    from assistant.language.parser import CommandParser
    from assistant.speech.evaluate import load_manifest, path_rtf_figures
    from assistant.speech.phrases import grammar_phrases
    from assistant.speech.pocketsphinx import PocketSphinxRecognizer

    rng = np.random.default_rng(0)
    seconds = 10 if quick else 30
    noise = rng.standard_normal(seconds * 16_000)
    runs = 1 if quick else 5
    figures: dict[str, object] = {
        "denoise_on_rtf": _rtf_of_stream((noise * 32768 * 10 ** (-30 / 20)).astype(np.int16), runs),
        "denoise_off_rtf": _rtf_of_stream(
            (noise * 32768 * 10 ** (-70 / 20)).astype(np.int16), runs
        ),
    }
    rec, parser = PocketSphinxRecognizer(grammar_phrases()), CommandParser()
    clips = [e for e in load_manifest() if e.get("split") == "natural" and e.get("snr_db") == 10]
    clips = clips[:: 6 if quick else 1]
    figures.update(path_rtf_figures(rec, parser, clips, "path_10db"))
    return figures
