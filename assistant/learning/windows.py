"""Phase II's sliding command windows (paper III-B) and the label each window carries.

A window of width ``w`` slides right one command at a time: ``123456`` with ``w = 2`` gives
``12 23 34 45 56``, with ``w = 3`` ``123 234 345 456``. A sequence shorter than ``w`` gives no
window. A window's label is the stage of its *last* command — the stage the arm is in when the
window's last command has just been given, which is what the intent engine must tell after each
command. (``label="majority"`` labels by the most common stage in the window instead, ties going
to the latest; kept for comparison.) Windows whose label is unknown (None) are dropped.
"""

from __future__ import annotations

from collections.abc import Sequence

LABELS: tuple[str, ...] = ("within", "last", "majority")
"""The window readings; ``within`` is the paper's."""


def sliding_windows(sequence: Sequence[str], width: int) -> list[tuple[str, ...]]:
    """Every run of ``width`` consecutive items, left to right.

    >>> sliding_windows("123456", 2)
    [('1', '2'), ('2', '3'), ('3', '4'), ('4', '5'), ('5', '6')]
    >>> sliding_windows(list("123456"), 3)[:2]
    [('1', '2', '3'), ('2', '3', '4')]
    >>> sliding_windows("12", 3)
    []
    """
    if width < 1:
        raise ValueError(f"expected a window width >= 1, actually: {width!r}")
    items = list(sequence)
    return [tuple(items[i : i + width]) for i in range(len(items) - width + 1)]


def window_label(stages: Sequence[str | None], *, label: str = "last") -> str | None:
    """The label of one window's stages (see the module docstring).

    >>> window_label(["R", "T", "T"])
    'T'
    >>> window_label(["T", "T", "G"], label="majority")
    'T'
    >>> window_label(["T", "T", "G"], label="within") is None
    True
    """
    if label == "within":
        first = stages[0]
        return first if all(s == first for s in stages) else None
    if label == "last":
        return stages[-1]
    if label == "majority":
        known = [s for s in stages if s is not None]
        if not known:
            return None
        counts = {s: known.count(s) for s in known}
        top = max(counts.values())
        return next(s for s in reversed(known) if counts[s] == top)
    raise ValueError(f"expected label in {LABELS}, actually: {label!r}")


def labelled_windows(
    commands: Sequence[str],
    stages: Sequence[str | None],
    width: int,
    *,
    label: str = "last",
) -> tuple[list[tuple[str, ...]], list[str], list[int]]:
    """Windows of one session with their labels and the index of each window's last command.

    Returns:
        (windows, labels, ends): windows with a known label only; ``ends[i]`` is the 0-based
        index, in ``commands``, of the last command of ``windows[i]``.
    """
    if len(commands) != len(stages):
        raise ValueError(
            f"expected one stage per command, actually: {len(commands)} commands and "
            f"{len(stages)} stages"
        )
    windows: list[tuple[str, ...]] = []
    labels: list[str] = []
    ends: list[int] = []
    for start, window in enumerate(sliding_windows(commands, width)):
        stage = window_label(stages[start : start + width], label=label)
        if stage is None:
            continue
        windows.append(window)
        labels.append(stage)
        ends.append(start + width - 1)
    return windows, labels, ends
