"""IPAM (Davison & Hirsh, "Predicting sequences of user actions", 1998): the usual baseline.

A first-order table of next-command probabilities that forgets at a constant rate: on observing
B after A, every ``P(x | A)`` is multiplied by ``alpha`` and ``P(B | A)`` gains ``1 - alpha``.
A row not seen before starts as a copy of the *default* row, the overall command frequencies,
which is updated the same way with every command. The prediction is the most probable command
of the previous command's row (the default row at a sequence's start).

Each row is kept scaled: ``P(x | A) = scale * raw[x]``, so the decay is one multiplication of
``scale`` instead of one per entry, and the row's three best commands are kept as it changes
(raw values only grow between the rare renormalisations, which keep their order), so predict
and update cost the same whatever the vocabulary.
"""

from __future__ import annotations

import logging

from assistant.learning.predictors import Prediction

_LOGGER = logging.getLogger(__name__)

ALPHA = 0.8
"""Davison & Hirsh's decay: the weight the past keeps at every new command."""
_RENORMALISE_BELOW = 1e-150
"""A row's scale is folded back into its values when it decays below this (no underflow)."""
_TOP = 3
"""How many best commands each row keeps at hand (``ranked`` asks for three)."""


class _Row:
    __slots__ = ("raw", "scale", "top")

    def __init__(self, raw: dict[str, float], scale: float, top: list[str]):
        self.raw = raw
        self.scale = scale
        self.top = top
        """The row's best commands, most probable first (ties: the one already there)."""

    def copy(self) -> _Row:
        return _Row(dict(self.raw), self.scale, list(self.top))

    def update(self, command: str, alpha: float) -> None:
        scale = self.scale * alpha
        raw = self.raw
        if scale < _RENORMALISE_BELOW:
            self.raw = raw = {x: v * scale for x, v in raw.items()}
            scale = 1.0
        self.scale = scale
        value = raw.get(command, 0.0) + (1.0 - alpha) / scale
        raw[command] = value
        top = self.top
        if command in top:
            top.remove(command)
        elif len(top) >= _TOP and value <= raw[top[-1]]:
            return
        i = 0
        while i < len(top) and raw[top[i]] >= value:
            i += 1
        top.insert(i, command)
        del top[_TOP:]

    def p(self, command: str) -> float:
        return self.scale * self.raw.get(command, 0.0)


class IpamPredictor:
    """Davison & Hirsh's IPAM behind the :class:`~assistant.learning.predictors.Predictor` protocol.

    Args:
        alpha: the decay (0 < alpha < 1; their 0.8).
        threshold: predict only when P >= threshold; None predicts whenever a row has a command.
        learn: update the table with every observed command.
    """

    name = "ipam"

    def __init__(self, *, alpha: float = ALPHA, threshold: float | None = None, learn: bool = True):
        if not 0.0 < alpha < 1.0:
            raise ValueError(f"expected 0 < alpha < 1, actually: {alpha!r}")
        self.alpha = alpha
        self.threshold = threshold
        self.learn = learn
        self.forget()

    def reset(self) -> None:
        """A new sequence: no previous command (the default row predicts first)."""
        self._previous: str | None = None

    def forget(self) -> None:
        self.rows_: dict[str, _Row] = {}
        self.default_ = _Row({}, 1.0, [])
        self.reset()

    def _row(self) -> _Row:
        if self._previous is None:
            return self.default_
        return self.rows_.get(self._previous, self.default_)

    def probability(self, command: str) -> float:
        """P(command | the previous command) as the table holds it now."""
        return self._row().p(command)

    def predict(self) -> Prediction | None:
        row = self._row()
        if not row.top:
            return None
        command = row.top[0]
        probability = row.p(command)
        if self.threshold is not None and probability < self.threshold:
            return None
        return Prediction(command, probability, 1 if row is not self.default_ else 0)

    def ranked(self, k: int = 3) -> list[tuple[str, float]]:
        row = self._row()
        return [(c, row.p(c)) for c in row.top[:k]]

    def observe(self, command: str) -> None:
        if self.learn:
            alpha = self.alpha
            previous = self._previous
            if previous is not None:
                row = self.rows_.get(previous)
                if row is None:
                    row = self.rows_[previous] = self.default_.copy()
                row.update(command, alpha)
            self.default_.update(command, alpha)
            if command not in self.rows_:
                self.rows_[command] = self.default_.copy()
        self._previous = command
