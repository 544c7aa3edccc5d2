"""Next-command predictors behind one small protocol: the paper's algorithm, back-off, frequency.

Every predictor is driven the same way, one sequence (session) at a time::

    p.reset()                      # a new sequence starts (the context is cleared, knowledge kept)
    for command in sequence:
        guess = p.predict()        # Prediction | None, before the command is known
        p.observe(command)         # the actual command: score elsewhere, then update

``forget()`` drops everything learned (the *online* table, cleared between objects/users); not
calling it keeps and extends the knowledge (the *offline* table). With ``learn=False`` a
predictor only looks up what it was given (a frozen table).

- :class:`PaperPredictor` is section III-A literally: the prediction pattern C starts with the
  first two commands; after each command C is extended with it (right or wrong); C is cleared when
  it is not in the table or grows past ``max_length``, and the *next* command starts a new C,
  which is looked up only once it again holds ``min_length`` commands. It predicts the most
  probable next command of C when that probability is at least the threshold.
- :class:`BackoffPredictor` (beyond the paper, PPM-style): predicts from the longest suffix of
  the history, ``max_length`` down to ``min_length``, that is in the table; it never clears.
- :class:`FrequencyPredictor`: the paper's "Other findings" baseline, the most frequent command
  learned so far, with its relative frequency as the probability.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

from assistant.learning.patterns import PatternTable, TableStream

_LOGGER = logging.getLogger(__name__)

PREDICTOR_NAMES: tuple[str, ...] = ("paper", "backoff", "frequency")


@dataclass(frozen=True, slots=True)
class Prediction:
    """A predicted next command."""

    command: str
    probability: float
    """P(command | context) from the learned counts, 0..1."""
    pattern_length: int | None = None
    """Length of the pattern the prediction came from; None for the frequency baseline."""


@runtime_checkable
class Predictor(Protocol):
    """What ``learn evaluate``, the experiments and the intent engine drive."""

    name: str
    threshold: float | None

    def reset(self) -> None:
        """Start a new sequence: clear the context, keep the knowledge."""

    def forget(self) -> None:
        """Drop all learned knowledge (the online table's clear)."""

    def predict(self) -> Prediction | None:
        """The next command if the predictor is confident enough (``p >= threshold``)."""

    def ranked(self, k: int = 3) -> list[tuple[str, float]]:
        """Up to ``k`` candidates for the next command, best first, ignoring the threshold."""

    def observe(self, command: str) -> None:
        """The command the user actually gave: update the context (and learn, if learning)."""


class _TablePredictor:
    """Shared plumbing of the two pattern-table predictors."""

    name = "table"

    def __init__(
        self,
        table: PatternTable | None = None,
        *,
        threshold: float | None = 0.7,
        learn: bool = True,
        strict: bool = False,
    ):
        self.table = PatternTable() if table is None else table
        self.threshold = threshold
        self.learn = learn
        self.strict = strict
        self._stream: TableStream = self.table.stream(learn=learn)

    def reset(self) -> None:
        self._stream = self.table.stream(learn=self.learn)

    def forget(self) -> None:
        self.table.clear()
        self.reset()

    def _length(self) -> int:
        """Length of the pattern to predict from; 0 when there is none."""
        raise NotImplementedError

    def predict(self) -> Prediction | None:
        length = self._length()
        if length == 0:
            return None
        best = self._stream.best(length)
        if best is None:
            return None
        command, probability = best
        t = self.threshold
        if t is not None and (probability <= t if self.strict else probability < t):
            return None
        return Prediction(command, probability, length)

    def ranked(self, k: int = 3) -> list[tuple[str, float]]:
        length = self._length()
        return self._stream.ranked(length, k) if length else []


class PaperPredictor(_TablePredictor):
    """The prediction algorithm of paper III-A, literally (see the module docstring).

    Args:
        table: the pattern table to look up (and extend, when ``learn``); a new empty one if None.
        threshold: the paper's t (0.3..0.8); None predicts whenever C has a distribution.
        learn: extend the table with every observed command (the paper's incremental tables).
        strict: predict only when p > t (the paper's Phase II filter: "greater than 70%");
            by default p >= t.

    ``pattern`` is the current prediction pattern C.
    """

    name = "paper"

    def __init__(
        self,
        table: PatternTable | None = None,
        *,
        threshold: float | None = 0.7,
        learn: bool = True,
        strict: bool = False,
    ):
        super().__init__(table, threshold=threshold, learn=learn, strict=strict)
        self._c = 0

    def reset(self) -> None:
        super().reset()
        self._c = 0

    @property
    def pattern_length(self) -> int:
        """Length of C (0 when cleared)."""
        return self._c

    @property
    def pattern(self) -> tuple[str, ...]:
        """The current prediction pattern C, oldest command first."""
        if self._c == 0:
            return ()
        return self.table._decode(self._stream.keys[self._c - 1])

    def observe(self, command: str) -> None:
        self._stream.push(command)
        table = self.table
        c = self._c + 1
        if c > table.max_length or (c >= table.min_length and not self._stream.in_table(c)):
            c = 0  # cleared: the next command starts a new C
        self._c = c

    def _length(self) -> int:
        return self._c if self._c >= self.table.min_length else 0


class BackoffPredictor(_TablePredictor):
    """Predicts from the longest suffix of the history that is in the table; never clears."""

    name = "backoff"

    def observe(self, command: str) -> None:
        self._stream.push(command)

    def _length(self) -> int:
        stream = self._stream
        for length in range(len(stream.keys), self.table.min_length - 1, -1):
            if stream.in_table(length) and stream.best(length) is not None:
                return length
        return 0


class FrequencyPredictor:
    """The frequency baseline: the most frequent command so far, P = its relative frequency."""

    name = "frequency"

    def __init__(self, *, threshold: float | None = None, learn: bool = True):
        self.threshold = threshold
        self.learn = learn
        self.counts_: dict[str, int] = {}
        self._total = 0

    def reset(self) -> None:
        """A new sequence changes nothing: frequencies are context-free."""

    def forget(self) -> None:
        self.counts_ = {}
        self._total = 0

    def fit(self, sequences: Iterable[Sequence[str]]) -> FrequencyPredictor:
        self.forget()
        for sequence in sequences:
            for command in sequence:
                self.counts_[command] = self.counts_.get(command, 0) + 1
                self._total += 1
        return self

    def predict(self) -> Prediction | None:
        if not self._total:
            return None
        command = max(self.counts_, key=self.counts_.__getitem__)
        probability = self.counts_[command] / self._total
        if self.threshold is not None and probability < self.threshold:
            return None
        return Prediction(command, probability, None)

    def ranked(self, k: int = 3) -> list[tuple[str, float]]:
        if not self._total:
            return []
        top = sorted(self.counts_.items(), key=lambda kv: -kv[1])[:k]
        return [(command, n / self._total) for command, n in top]

    def observe(self, command: str) -> None:
        if self.learn:
            self.counts_[command] = self.counts_.get(command, 0) + 1
            self._total += 1


def make_predictor(
    name: str,
    *,
    threshold: float | None = None,
    table: PatternTable | None = None,
    learn: bool = True,
) -> Predictor:
    """Build a predictor by name (``paper``, ``backoff``, ``frequency``)."""
    if name == "paper":
        return PaperPredictor(table, threshold=threshold, learn=learn)
    if name == "backoff":
        return BackoffPredictor(table, threshold=threshold, learn=learn)
    if name == "frequency":
        return FrequencyPredictor(threshold=threshold, learn=learn)
    raise ValueError(f"expected one of {PREDICTOR_NAMES}, actually: {name!r}")
