"""The person's voice: their own takes of the phrases they said, to hear them as they say them.

Whisper was trained on many people and hears some of them badly, for ever, the same way: one
person's "three" is "sorry" to it, their "five" is "right". What it cannot learn, their own
takes can tell: an utterance is compared with the person's examples of each phrase, the takes
they confirmed ("yes" to "Did you say 'three'?") or did not take back (a command carried out and
not undone or stopped).

An example is Whisper's encoder output over the utterance (its frames, 20 ms each, pooled in
pairs), and two takes are compared by dynamic time warping of their frames (cosine distance,
normalised by the path length): the same word said twice by one person lies closer than two
words, whatever the pace. ``VoiceMemory.match`` says which phrase the person's takes put an
utterance nearest to, and how sure that is, from the geometry of their own takes alone, no
threshold fitted to recordings:

- ``agrees``: the nearest take is of phrase X and the utterance is nearer to it than that take
  is to any take of another phrase (X's own margin);
- ``close``: nearer still, within half that margin: nearer to X's take than the midpoint to the
  nearest other phrase's.

``hear.decide`` weighs it (one step up the ladder, never to a motion on a match alone): the
memory needs takes of two phrases at least, so that a margin exists; it holds commands only,
never "stop". Kept in ``<user folder>/voice.npz`` (arrays, no pickle), the last
``TAKES_PER_PHRASE`` takes of each phrase.
"""

from __future__ import annotations

import logging
import os
import tempfile
import threading
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from assistant.errors import ModelMissing

_LOGGER = logging.getLogger(__name__)

TAKES_PER_PHRASE = 4
"""Takes kept of each phrase (the newest): a voice changes with the day, the room, the mood."""
FILE_NAME = "voice.npz"
"""The person's takes, in their data folder beside their phrases."""
_FORMAT = 1


@dataclass(frozen=True, slots=True)
class VoiceMatch:
    """Which of the person's phrases an utterance sounds like, by their own takes."""

    phrase: str
    distance: float
    """To the nearest take of ``phrase``."""
    margin: float
    """From that take to the nearest take of any other phrase."""

    @property
    def agrees(self) -> bool:
        """Nearer to the person's take of ``phrase`` than that take is to any other phrase's."""
        return self.distance < self.margin

    @property
    def close(self) -> bool:
        """Within half that margin: on ``phrase``'s side of the midpoint to every other."""
        return self.distance < self.margin / 2


def frames_of(encoded: np.ndarray, n_samples: int, hop: int = 320) -> np.ndarray:
    """The encoder frames of the speech in ``encoded`` (time, dims), pooled in pairs, as float32.

    ``hop``: input samples per encoder frame (Whisper: 20 ms at 16 kHz)."""
    n = max(2, min(len(encoded), -(-n_samples // hop)))
    x = np.asarray(encoded[: n - n % 2], np.float32)
    return x.reshape(-1, 2, x.shape[-1]).mean(axis=1)


def distance(a: np.ndarray, b: np.ndarray) -> float:
    """Dynamic time warping distance of two frame sequences: mean cosine distance on the best
    monotone alignment (per step of the path's length).

    >>> x = np.eye(3, dtype=np.float32)
    >>> distance(x, x), round(distance(x, x[::-1]), 3)
    (0.0, 0.333)
    """
    a = np.asarray(a, np.float64)
    b = np.asarray(b, np.float64)
    a = a / np.maximum(np.linalg.norm(a, axis=1, keepdims=True), 1e-12)
    b = b / np.maximum(np.linalg.norm(b, axis=1, keepdims=True), 1e-12)
    cost = 1.0 - a @ b.T
    previous = np.concatenate([[0.0], np.full(len(b), np.inf)])
    for row in cost:
        # D[i, j] = c[j] + min(D[i-1, j], D[i-1, j-1], D[i, j-1]); the last term is a running
        # minimum once the row's cumulative cost is taken out.
        reached = row + np.minimum(previous[1:], previous[:-1])
        cumulative = np.cumsum(row)
        current = np.minimum.accumulate(reached - cumulative) + cumulative
        previous = np.concatenate([[np.inf], current])
    return float(max(previous[-1], 0.0) / (len(a) + len(b)))


class VoiceMemory:
    """One person's takes of the phrases they said (module docstring).

    Args:
        path: where they are kept (None: not kept, this session only).
        takes: phrase → its takes, oldest first.
    """

    def __init__(self, path: Path | None = None, takes: dict[str, list[np.ndarray]] | None = None):
        self.path = path
        self.takes: dict[str, list[np.ndarray]] = {p: list(t) for p, t in (takes or {}).items()}
        self._lock = threading.Lock()  # the dialogue adds takes while the pipeline matches
        self._version = 0
        self._margins: dict[tuple[str, int], float] = {}
        """Each take's margin, which only a change to the takes changes (``_version``)."""

    @classmethod
    def load(cls, path: Path) -> VoiceMemory:
        """The takes kept at ``path`` (none if there is no file yet).

        Raises:
            ModelMissing: the file is damaged (the caller keeps it aside and starts afresh).
        """
        if not path.exists():
            return cls(path)
        if not zipfile.is_zipfile(path):
            raise ModelMissing(f"the voice examples in {str(path)!r} are damaged: not an .npz file")
        try:
            with np.load(path, allow_pickle=False) as data:
                if int(data["format"]) != _FORMAT:
                    raise ValueError(f"format {int(data['format'])}, expected {_FORMAT}")
                phrases = [str(p) for p in data["phrases"]]
                takes: dict[str, list[np.ndarray]] = {}
                for i, phrase in enumerate(phrases):
                    takes[phrase] = [data[f"take_{i}_{j}"].astype(np.float32)
                                     for j in range(int(data["counts"][i]))]  # fmt: skip
        except (OSError, EOFError, ValueError, KeyError, IndexError, zipfile.BadZipFile) as e:
            raise ModelMissing(f"the voice examples in {str(path)!r} are damaged: {e}") from None
        return cls(path, takes)

    def save(self) -> None:
        """Write the takes (atomically: the old file or the new one, never half)."""
        if self.path is None:
            return
        with self._lock:
            kept = {p: list(t) for p, t in self.takes.items()}
        arrays: dict[str, np.ndarray] = {
            "format": np.array(_FORMAT),
            "phrases": np.array(list(kept), dtype=str),
            "counts": np.array([len(t) for t in kept.values()], dtype=np.int64),
        }
        for i, takes in enumerate(kept.values()):
            for j, take in enumerate(takes):
                arrays[f"take_{i}_{j}"] = take.astype(np.float16)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=self.path.parent, prefix=".voice-", suffix=".npz")
        try:
            with os.fdopen(fd, "wb") as f:
                np.savez(f, **arrays)
            os.replace(tmp, self.path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise

    def add(self, phrase: str, frames: np.ndarray) -> None:
        """Keep a take of ``phrase`` (the oldest goes past ``TAKES_PER_PHRASE``)."""
        with self._lock:
            takes = self.takes.setdefault(phrase, [])
            takes.append(np.asarray(frames, np.float16).astype(np.float32))
            del takes[:-TAKES_PER_PHRASE]
            self._changed()

    def forget(self, phrase: str | None = None) -> int:
        """Forget the takes of ``phrase`` (None: all of them); returns how many went."""
        with self._lock:
            if phrase is None:
                gone = sum(len(t) for t in self.takes.values())
                self.takes.clear()
            else:
                gone = len(self.takes.pop(phrase, []))
            self._changed()
        return gone

    def _changed(self) -> None:
        """The takes changed (under the lock): the margins are measured anew."""
        self._version += 1
        self._margins.clear()

    def summary(self) -> dict[str, int]:
        """Phrase → number of takes kept."""
        return {p: len(t) for p, t in sorted(self.takes.items())}

    def match(self, frames: np.ndarray) -> VoiceMatch | None:
        """The phrase the person's takes put ``frames`` nearest to, with its margin; None
        with takes of fewer than two phrases (no margin to measure)."""
        with self._lock:
            takes = {p: list(t) for p, t in self.takes.items()}
            version = self._version
        if len(takes) < 2:
            return None
        d, phrase, i = min((distance(frames, t), p, i) for p, own in takes.items()
                           for i, t in enumerate(own))  # fmt: skip
        with self._lock:
            margin = self._margins.get((phrase, i)) if version == self._version else None
        if margin is None:
            take = takes[phrase][i]
            margin = min(distance(take, t) for p, ts in takes.items() if p != phrase for t in ts)
            with self._lock:
                if version == self._version:
                    self._margins[(phrase, i)] = margin
        return VoiceMatch(phrase, d, margin)
