"""Denoiser benchmark: what RNNoise costs per second of audio, on one core, on and off.

    .venv/bin/python -m benchmarks denoise [--quick]

- ``denoise_on_rtf``: CPU seconds per audio second while the gate keeps RNNoise on (30 s of
  white noise at -30 dBFS, fed in 30 ms blocks as the microphone does), median of runs;
- ``denoise_off_rtf``: the same for a quiet room (noise at -70 dBFS), where the gate passes the
  audio through;
- ``path_10db_{denoise,nodenoise}_rtf_*``: the whole PocketSphinx pipeline (endpointer,
  RNNoise on each utterance, recognizer, decision) per second of the natural voices' 10 dB
  clips, with and without the denoiser (Whisper never uses it).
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

    from assistant.app import build_speech_pipeline
    from assistant.config import SpeechConfig
    from assistant.speech.evaluate import load_manifest, rtf_figures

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
    clips = [e for e in load_manifest() if e.get("split") == "natural" and e.get("snr_db") == 10]
    clips = clips[:: 6 if quick else 1]
    for name, denoise in (("denoise", True), ("nodenoise", False)):
        speech = SpeechConfig(engine="pocketsphinx", denoise=denoise)
        with build_speech_pipeline(speech) as pipeline:
            figures.update(rtf_figures(pipeline, clips, f"path_10db_{name}"))
    return figures
