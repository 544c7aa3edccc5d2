"""Online evaluation of next-command predictors on any command stream: predict, score, learn.

Each sequence is walked command by command: the predictor is asked for its guess (and its top-3
candidates) before the command is revealed, the guess is scored, then the predictor observes the
command and learns it. Knowledge is kept from one sequence to the next (the offline table); the
context is reset at every sequence start; with ``per_line`` the predictor instead forgets
everything at every sequence start, so each line (a user, in shell traces) is learned on its own.
Figures per predictor:

- ``predictions``: commands for which a confident guess (``p >= threshold``) was made;
  ``correct`` of them right; ``net`` = correct − wrong (the paper's +1/−1 score).
- ``top1``/``top3``: the fraction of *all* commands whose actual value was the predictor's first /
  among its first three candidates, ignoring the threshold (so they do not vary with it).
- ``us_per_token``: mean microseconds of ``predict`` + ``observe`` (the update) per command.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from assistant.learning.predictors import Predictor, make_predictor

_LOGGER = logging.getLogger(__name__)

THRESHOLDS: tuple[float, ...] = (0.3, 0.4, 0.5, 0.6, 0.7, 0.8)
"""The paper's thresholds t."""


@dataclass(frozen=True, slots=True)
class Score:
    """One predictor's figures on one stream."""

    predictor: str
    threshold: float | None
    tokens: int
    predictions: int
    correct: int
    net: int
    top1: float
    top3: float
    us_per_token: float

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


@dataclass(slots=True)
class Tally:
    """Running +1/−1 counts, for callers that score session by session."""

    tokens: int = 0
    predictions: int = 0
    correct: int = 0
    top1: int = 0
    top3: int = 0

    @property
    def net(self) -> int:
        return 2 * self.correct - self.predictions

    def add(self, other: Tally) -> None:
        self.tokens += other.tokens
        self.predictions += other.predictions
        self.correct += other.correct
        self.top1 += other.top1
        self.top3 += other.top3


def run_sequence(predictor: Predictor, sequence: Sequence[str], *, rank: bool = False) -> Tally:
    """Reset the context, then predict-score-observe each command of ``sequence``."""
    tally = Tally()
    predictor.reset()
    for command in sequence:
        if rank:
            candidates = [c for c, _ in predictor.ranked(3)]
            if candidates:
                tally.top1 += candidates[0] == command
                tally.top3 += command in candidates
        guess = predictor.predict()
        if guess is not None:
            tally.predictions += 1
            tally.correct += guess.command == command
        predictor.observe(command)
        tally.tokens += 1
    return tally


def evaluate(
    predictor: Predictor, sequences: Sequence[Sequence[str]], *, per_line: bool = False
) -> Score:
    """Score ``predictor`` online over ``sequences``, knowledge kept across them (unless
    ``per_line``: forgotten at each sequence start)."""
    return _walk(predictor, sequences, per_line, [predictor.threshold], own_threshold=True)[0]


def evaluate_thresholds(
    predictor: Predictor,
    sequences: Sequence[Sequence[str]],
    thresholds: Sequence[float | None],
    *,
    per_line: bool = False,
) -> list[Score]:
    """One walk scored at every threshold (a guess counts at t when p >= t).

    For a predictor whose context and learning do not depend on its threshold (the paper's:
    C, its clearing and the table never do), this equals one :func:`evaluate` per threshold.
    ``predictor`` must have no threshold of its own.
    """
    if predictor.threshold is not None:
        raise ValueError(f"expected a predictor without a threshold, actually: {predictor!r}")
    return _walk(predictor, sequences, per_line, list(thresholds), own_threshold=False)


def _walk(
    predictor: Predictor,
    sequences: Sequence[Sequence[str]],
    per_line: bool,
    thresholds: list[float | None],
    *,
    own_threshold: bool,
) -> list[Score]:
    tallies = [Tally() for _ in thresholds]
    tokens = top1 = top3 = 0
    elapsed_ns = 0
    for sequence in sequences:
        if per_line:
            predictor.forget()
        predictor.reset()
        for command in sequence:
            candidates = [c for c, _ in predictor.ranked(3)]
            if candidates:
                top1 += candidates[0] == command
                top3 += command in candidates
            t0 = time.perf_counter_ns()
            guess = predictor.predict()
            predictor.observe(command)
            elapsed_ns += time.perf_counter_ns() - t0
            tokens += 1
            if guess is None:
                continue
            right = guess.command == command
            for tally, t in zip(tallies, thresholds, strict=True):
                if own_threshold or t is None or guess.probability >= t:
                    tally.predictions += 1
                    tally.correct += right
    n = max(tokens, 1)
    return [
        Score(
            predictor=predictor.name,
            threshold=t,
            tokens=tokens,
            predictions=tally.predictions,
            correct=tally.correct,
            net=tally.net,
            top1=top1 / n,
            top3=top3 / n,
            us_per_token=elapsed_ns / n / 1000.0,
        )
        for tally, t in zip(tallies, thresholds, strict=True)
    ]


def evaluate_all(
    sequences: Sequence[Sequence[str]],
    *,
    thresholds: Iterable[float] = THRESHOLDS,
    per_line: bool = False,
) -> list[Score]:
    """The paper's algorithm at each threshold (one walk, scored at each), then the frequency
    baseline, IPAM and back-off."""
    paper = make_predictor("paper", threshold=None)
    scores = evaluate_thresholds(paper, sequences, list(thresholds), per_line=per_line)
    for name in ("frequency", "ipam", "backoff"):
        scores.append(evaluate(make_predictor(name, threshold=None), sequences, per_line=per_line))
    return scores


def read_sequences(path: Path | str) -> list[list[str]]:
    """One sequence per line, tokens separated by white space; blank lines and ``#`` lines skipped.

    Raises:
        FileNotFoundError, UnicodeDecodeError: passed on for the CLI to word.
    """
    sequences: list[list[str]] = []
    with open(path, encoding="utf-8") as f:
        for line in f:
            stripped = line.strip()
            if stripped and not stripped.startswith("#"):
                sequences.append(stripped.split())
    return sequences
