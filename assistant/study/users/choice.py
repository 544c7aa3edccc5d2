"""How a simulated user picks one command: which axis to work on, and which magnitude word.

A person does not know eq. 1; they learn roughly how far "a little" or "a lot" goes and pick the
word whose step seems to fit the gap they see, tempered by caution (``aim``), a personal
misjudgement of the step (``calibration``), and plain habit (a favourite word for a distance
band). The choice is a seeded softmax over those costs, so a user is consistent but not robotic.
"""

from __future__ import annotations

import math
from collections.abc import Collection

import numpy as np

from assistant.language.types import MAGNITUDE_FACTORS, Magnitude
from assistant.study.users.habits import MAGNITUDES, GroupParams, Habits, band_of

FLOOR_M = 0.003
"""The arm's smallest translation (eq. 1's floor), as a user comes to know it."""

AXIS_CODES: dict[str, tuple[str, str]] = {"x": ("F", "B"), "y": ("L", "R"), "z": ("U", "D")}
"""Per axis, the primitive that moves the tool toward +axis and toward −axis."""

AXIS_INDEX: dict[str, int] = {"x": 0, "y": 1, "z": 2}


def translation_code(axis: str, gap_m: float) -> str:
    """The primitive that closes a gap along an axis (gap = target minus tool)."""
    plus, minus = AXIS_CODES[axis]
    return plus if gap_m > 0 else minus


def believed_step_m(magnitude: Magnitude, distance_m: float, habits: Habits) -> float:
    """How far the user believes a translation with this descriptor will go."""
    return max(MAGNITUDE_FACTORS[magnitude] * distance_m, FLOOR_M) * habits.calibration


def choose_magnitude(
    gap: float,
    step_of: dict[Magnitude, float],
    preference: tuple[float, ...],
    habits: Habits,
    params: GroupParams,
    rng: np.random.Generator,
    *,
    excluded: Collection[Magnitude] = (),
) -> Magnitude | None:
    """Pick the descriptor whose believed step best fits ``aim × gap``, swayed by habit.

    Args:
        gap: the size of the gap to close (metres or degrees; only ratios matter).
        step_of: the believed step of each descriptor, same unit as ``gap``.
        preference: the user's preference score per descriptor (``MAGNITUDES`` order).
        habits: the user's habits (``aim``).
        params: the group's parameters (preference weight, temperature).
        rng: the user's generator (one uniform draw).
        excluded: descriptors already refused by the arm for this move; every larger one is
            excluded too (if "more" went too far, "a lot" would as well).

    Returns:
        The chosen descriptor, or None when every descriptor is excluded.
    """
    wanted = max(abs(gap) * habits.aim, 1e-6)
    if excluded:
        smallest = min(MAGNITUDES.index(m) for m in excluded)
        excluded = set(MAGNITUDES[smallest:])
    costs = []
    options = []
    for i, magnitude in enumerate(MAGNITUDES):
        if magnitude in excluded:
            continue
        step = max(step_of[magnitude], 1e-6)
        misfit = math.log(step / wanted) ** 2
        if step > abs(gap):
            # Going past the target is worse than stopping short of it (it costs a correction).
            misfit += params.overshoot_aversion * math.log(step / abs(gap))
        costs.append(misfit - params.preference_weight * preference[i])
        options.append(magnitude)
    if not options:
        return None
    logits = -np.asarray(costs) / max(params.temperature, 1e-3)
    weights = np.exp(logits - logits.max())
    weights /= weights.sum()
    pick = int(np.searchsorted(np.cumsum(weights), rng.random() * 0.999999))
    return options[min(pick, len(options) - 1)]


def choose_translation(
    gap_xyz: tuple[float, float, float],
    tolerance_xyz: tuple[float, float, float],
    distance_m: float,
    habits: Habits,
    params: GroupParams,
    rng: np.random.Generator,
    *,
    refused: Collection[tuple[str, Magnitude]] = (),
) -> tuple[str, Magnitude] | None:
    """Pick the axis to work on (habit order, deferring ones that would overshoot) and the word.

    An axis whose gap is inside its tolerance is left alone. An axis whose gap is smaller than
    even the smallest believed step is deferred to later with the group's ``defer_prob`` (an
    experienced user waits until the gripper is nearer and the steps shrink; a beginner tries it
    anyway and overshoots).

    Returns:
        ``(primitive code, descriptor)`` or None when every axis is inside tolerance or blocked.
    """
    open_axes = [
        a for a in habits.axis_order if abs(gap_xyz[AXIS_INDEX[a]]) > tolerance_xyz[AXIS_INDEX[a]]
    ]
    if not open_axes:
        return None
    smallest = believed_step_m(Magnitude.VERY_SMALL, distance_m, habits)
    chosen: list[str] = []
    deferred: list[str] = []
    for axis in open_axes:
        gap = abs(gap_xyz[AXIS_INDEX[axis]])
        if smallest > 1.5 * gap and rng.random() < params.defer_prob:
            deferred.append(axis)
        else:
            chosen.append(axis)
    for axis in chosen + deferred:
        gap = gap_xyz[AXIS_INDEX[axis]]
        code = translation_code(axis, gap)
        excluded = {m for c, m in refused if c == code}
        step_of = {m: believed_step_m(m, distance_m, habits) for m in MAGNITUDES}
        band = band_of(abs(gap))
        magnitude = choose_magnitude(
            gap,
            step_of,
            habits.magnitude_preference[band],
            habits,
            params,
            rng,
            excluded=excluded,
        )
        if magnitude is not None:
            index = MAGNITUDES.index(magnitude)
            if rng.random() < params.p_overreach and index < len(MAGNITUDES) - 1:
                # Eager to get there: one word bigger than the gap called for.
                bigger = MAGNITUDES[index + 1]
                if bigger not in excluded and not any(m in excluded for m in MAGNITUDES[:index]):
                    magnitude = bigger
            return code, magnitude
    return None


def choose_rotation(
    code_plus: str,
    code_minus: str,
    error_deg: float,
    habits: Habits,
    params: GroupParams,
    rng: np.random.Generator,
    *,
    refused: Collection[tuple[str, Magnitude]] = (),
) -> tuple[str, Magnitude] | None:
    """Pick a wrist turn or tilt and its word for an angle error (positive: ``code_plus``)."""
    code = code_plus if error_deg > 0 else code_minus
    excluded = {m for c, m in refused if c == code}
    step_of = {m: MAGNITUDE_FACTORS[m] * 90.0 * habits.calibration for m in MAGNITUDES}
    magnitude = choose_magnitude(
        error_deg, step_of, habits.rotation_preference, habits, params, rng, excluded=excluded
    )
    if magnitude is None:
        return None
    return code, magnitude
