"""Moonshine base-en (MIT, the .ort files of the moonshine-cpp 0.1.4 wheel) in plain onnxruntime.

Runs in this folder's own venv only (never the project's venv). Greedy decoding from BOS (1)
to EOS (2) through encoder_model.ort + decoder_model_merged.ort (KV cache), single-threaded.

    venv/bin/python moonshine_ort.py jobs.json out.json

jobs.json: [{"id": ..., "path": "<wav/flac/npy(int16 16 kHz)>"}, ...]
out.json: {id: {"text", "tokens", "logprobs", "cpu_ms", "audio_s"}}
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

import numpy as np
import onnxruntime as ort
import soundfile as sf

MODEL = Path(__file__).resolve().parent / "model"
BOS, EOS = 1, 2
N_LAYERS, N_HEADS, HEAD_DIM = 8, 8, 52
TOKENS_PER_S = 6.5  # Moonshine's own cap (its transcribe scripts use ~6-6.5 tokens a second)
MIN_TOKENS = 8
PAD_TO_S = float(os.environ.get("MOONSHINE_PAD_TO_S", "0"))
"""Inputs shorter than this get trailing silence up to it (0: none, the default)."""


def _session(name: str) -> ort.InferenceSession:
    so = ort.SessionOptions()
    so.intra_op_num_threads = 1
    so.inter_op_num_threads = 1
    so.execution_mode = ort.ExecutionMode.ORT_SEQUENTIAL
    return ort.InferenceSession(str(MODEL / name), so, providers=["CPUExecutionProvider"])


def load_vocab(path: Path = MODEL / "tokenizer.bin") -> list[bytes]:
    """tokenizer.bin: for each token id, one length byte then the token's bytes (SentencePiece
    pieces, U+2581 for a space, ids 3..258 the byte fallbacks)."""
    b = path.read_bytes()
    i, out = 0, []
    while i < len(b):
        n = b[i]
        if n >= 128:
            raise ValueError("unexpected long token")
        out.append(b[i + 1 : i + 1 + n])
        i += 1 + n
    return out


class Moonshine:
    def __init__(self) -> None:
        self.enc = _session("encoder_model.ort")
        self.dec = _session("decoder_model_merged.ort")
        self.vocab = load_vocab()
        self.dec_outputs = [o.name for o in self.dec.get_outputs()]

    def detok(self, ids: list[int]) -> str:
        raw = b"".join(self.vocab[i] for i in ids if 2 < i < len(self.vocab))
        return raw.decode("utf-8", errors="replace").replace("\u2581", " ").strip()

    def transcribe(self, audio: np.ndarray) -> tuple[list[int], list[float]]:
        """audio: float32 in [-1, 1] at 16 kHz. Returns token ids and each one's log-prob
        (EOS included as the last log-prob when reached)."""
        x = np.asarray(audio, np.float32)[None, :]
        hidden = self.enc.run(None, {"input_values": x})[0]
        max_len = max(MIN_TOKENS, int(x.shape[1] / 16000 * TOKENS_PER_S))
        empty = np.zeros((1, N_HEADS, 0, HEAD_DIM), np.float32)
        past = {
            f"past_key_values.{i}.{a}.{b}": empty
            for i in range(N_LAYERS)
            for a in ("decoder", "encoder")
            for b in ("key", "value")
        }
        ids, lps, tok = [], [], BOS
        for step in range(max_len):
            feed = {
                "input_ids": np.array([[tok]], np.int64),
                "encoder_hidden_states": hidden,
                "use_cache_branch": np.array([step > 0]),
                **past,
            }
            outs = dict(zip(self.dec_outputs, self.dec.run(None, feed), strict=True))
            logits = outs["logits"][0, -1].astype(np.float64)
            m = logits.max()
            logp = logits - (m + np.log(np.exp(logits - m).sum()))
            tok = int(np.argmax(logits))
            lps.append(float(logp[tok]))
            if tok == EOS:
                break
            ids.append(tok)
            for k, v in outs.items():
                if not k.startswith("present."):
                    continue
                name = "past_key_values." + k[len("present.") :]
                if ".decoder." in k or step == 0:  # encoder K/V: computed once, then kept
                    past[name] = v
        return ids, lps


def read(path: str) -> tuple[np.ndarray, float]:
    if path.endswith(".npy"):
        x = np.load(path).astype(np.float32) / 32768.0
        return x, len(x) / 16000
    x, sr = sf.read(path, dtype="float32", always_2d=True)
    x = x.mean(axis=1)
    if sr != 16000:
        n = round(len(x) * 16000 / sr)
        x = np.interp(np.linspace(0, len(x) - 1, n), np.arange(len(x)), x).astype(np.float32)
    return x, len(x) / 16000


def main() -> None:
    jobs = json.loads(Path(sys.argv[1]).read_text())
    out_path = Path(sys.argv[2])
    m = Moonshine()
    m.transcribe(np.zeros(16000, np.float32))  # warm-up, not timed
    out = {}
    for j in jobs:
        x, secs = read(j["path"])
        t0 = time.process_time()
        if len(x) < PAD_TO_S * 16000:
            x = np.concatenate([x, np.zeros(int(PAD_TO_S * 16000) - len(x), np.float32)])
        ids, lps = m.transcribe(x) if len(x) >= 1600 else ([], [])
        cpu_ms = (time.process_time() - t0) * 1e3
        out[j["id"]] = {
            "text": m.detok(ids),
            "tokens": ids,
            "logprobs": lps,
            "cpu_ms": cpu_ms,
            "audio_s": secs,
        }
    out_path.write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
