"""A simulated user's stable habits and the parameters that make the three groups differ.

The paper (section II) reports about 20 / 18 / 15 commands per object for beginner / intermediate
/ advanced users, and its knowledge-transfer scenarios assume command patterns recur from object
to object for a user and partly within a group. Both come from here: ``GroupParams`` hold what a
group has in common (caution, perception noise, how readily its members defer an axis whose step
would overshoot), and ``Habits`` are drawn once per user from a group *prototype* plus personal
variation, so users of one group share some habits (axis order, plan, magnitude preferences) and
every user keeps theirs for all objects.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from assistant.config import Group
from assistant.language.types import Magnitude

GROUPS: tuple[str, ...] = tuple(g.value for g in Group)

AXES: tuple[str, ...] = ("x", "y", "z")

MAGNITUDES: tuple[Magnitude, ...] = (
    Magnitude.VERY_SMALL,
    Magnitude.DEFAULT,
    Magnitude.MORE,
    Magnitude.A_LOT,
)
"""The paper's four descriptors, in increasing order of their factor."""

BANDS: tuple[str, ...] = ("near", "mid", "far")
"""Distance bands a user's magnitude preference depends on (see ``band_of``)."""

PLANS: tuple[tuple[str, ...], ...] = (
    ("R", "T", "G"),
    ("T", "R", "T", "G"),
    ("M", "T", "G"),
    ("R", "M", "G"),
)
"""Phase plans: orient first; approach, orient, approach; mixed then approach; orient then mixed."""


OBJECT_GRIPS: dict[str, tuple[float, int, float]] = {
    "comb": (0.075, 0, 0.5),
    "spoon": (0.075, -1, 0.5),
    "tweezers": (0.055, 0, 0.6),
    "key": (0.030, -1, 1.0),
    "clip": (0.0175, 0, 0.3),
}
"""Where people hold each object, as a person sees it (sizes from sim/README.md): half its
length, metres; which end is the handle along its long axis (−1: toward −x of the object, the
spoon's handle and the key's bow; 0: either end); and how far toward that end a user would hold
it at most, as a fraction of the half-length. An object not listed is held at its middle."""


def hold_offset_m(object_name: str, habits: Habits) -> float:
    """Where along its long axis this user holds this object, metres from its geometric centre.

    >>> h = Habits.__new__(Habits)
    >>> object.__setattr__(h, "hold_fraction", 0.5); object.__setattr__(h, "hold_side", 1)
    >>> hold_offset_m("spoon", h), hold_offset_m("fork", h)
    (-0.01875, 0.0)
    """
    grip = OBJECT_GRIPS.get(object_name)
    if grip is None:
        return 0.0
    half, handle, reach = grip
    side = handle if handle != 0 else habits.hold_side
    return round(side * habits.hold_fraction * reach * half, 6)


def band_of(distance_m: float) -> str:
    """The distance band of a gap: near (< 4 cm), mid (< 12 cm) or far."""
    if distance_m < 0.04:
        return "near"
    if distance_m < 0.12:
        return "mid"
    return "far"


@dataclass(frozen=True, slots=True)
class GroupParams:
    """What the members of one group have in common."""

    aim_range: tuple[float, float]
    """Fraction of a perceived gap a user tries to close with one command (caution)."""
    noise_rel: float
    """Perception noise: standard deviation as a fraction of the true gap."""
    noise_abs_m: float
    """Perception noise floor, metres (a person cannot see a millimetre at arm's length)."""
    noise_deg: float
    """Perception noise of angles, degrees."""
    calibration_sd: float
    """Spread of a user's misjudgement of how far a descriptor moves (log-normal sigma)."""
    defer_prob: float
    """Probability of leaving an axis for later when even "a little" would overshoot it."""
    tolerance_xy_m: float
    """Horizontal error a user accepts before descending onto the object."""
    tolerance_deg: float
    """Orientation error a user accepts (pitch and gripper yaw)."""
    preference_weight: float
    """How strongly personal magnitude preferences pull against the best-fitting descriptor."""
    temperature: float
    """Softmax temperature of the magnitude choice (more = more erratic)."""
    p_extra_check: float
    """Probability of a small corrective nudge when a gap is already inside tolerance."""
    p_overreach: float
    """Probability of saying one magnitude word bigger than the gap called for (an overshoot,
    then a correction)."""
    p_hasty: float
    """Probability of closing too early on an object: the first attempt is made with the
    fingertips still well above the table (a failed grasp, then a retry lower down)."""
    plan_weights: tuple[float, ...]
    """Weights over ``PLANS`` for the group prototype."""
    learn_rate: float = 0.0
    """How much one observed step revises the user's ``calibration`` (0: never, 1: at once)."""
    overshoot_aversion: float = 0.0
    """Extra cost of a descriptor whose believed step goes past the whole gap (not just the
    aimed-for part): experienced users avoid steps that will need a correction."""
    p_remember_table: float = 0.0
    """Probability of remembering, for the next objects, the height where the table stopped
    the arm."""
    hover_range_m: tuple[float, float] = (0.01, 0.025)
    """Range of the height above the object a user of the group comes down to before the grasp
    (experienced users come closer before they slow down)."""


GROUP_PARAMS: dict[str, GroupParams] = {
    "beginner": GroupParams(
        aim_range=(0.7, 0.85),
        noise_rel=0.13,
        noise_abs_m=0.003,
        noise_deg=3.0,
        calibration_sd=0.25,
        defer_prob=0.55,
        tolerance_xy_m=0.009,
        tolerance_deg=9.0,
        preference_weight=0.3,
        temperature=0.14,
        p_extra_check=0.1,
        p_overreach=0.1,
        p_hasty=0.12,
        plan_weights=(0.25, 0.35, 0.25, 0.15),
        learn_rate=0.3,
        p_remember_table=0.6,
        overshoot_aversion=0.8,
        hover_range_m=(0.01, 0.025),
    ),
    "intermediate": GroupParams(
        aim_range=(0.8, 0.92),
        noise_rel=0.09,
        noise_abs_m=0.003,
        noise_deg=2.5,
        calibration_sd=0.15,
        defer_prob=0.7,
        tolerance_xy_m=0.01,
        tolerance_deg=9.0,
        preference_weight=0.25,
        temperature=0.14,
        p_extra_check=0.08,
        p_overreach=0.05,
        p_hasty=0.07,
        plan_weights=(0.35, 0.25, 0.2, 0.2),
        learn_rate=0.4,
        p_remember_table=0.85,
        overshoot_aversion=1.0,
        hover_range_m=(0.01, 0.025),
    ),
    "advanced": GroupParams(
        aim_range=(0.9, 1.0),
        noise_rel=0.06,
        noise_abs_m=0.002,
        noise_deg=2.0,
        calibration_sd=0.1,
        defer_prob=0.9,
        tolerance_xy_m=0.012,
        tolerance_deg=12.0,
        preference_weight=0.2,
        temperature=0.1,
        p_extra_check=0.03,
        p_overreach=0.03,
        p_hasty=0.03,
        plan_weights=(0.55, 0.05, 0.2, 0.2),
        learn_rate=0.5,
        p_remember_table=1.0,
        overshoot_aversion=1.0,
        hover_range_m=(0.008, 0.016),
    ),
}


@dataclass(frozen=True, slots=True)
class Habits:
    """One user's stable way of working, drawn once from the seed and kept for every object."""

    axis_order: tuple[str, ...]
    """The order in which the user closes the x, y and z gaps (e.g. ``("z", "x", "y")``)."""
    plan: tuple[str, ...]
    """The usual phase plan, one of ``PLANS``."""
    plan_loyalty: float
    """Probability of following ``plan`` on an object (else another plan is drawn)."""
    tilt_first: bool
    """In an orient phase, tilt before turning the wrist (else the reverse)."""
    aim: float
    """Fraction of a perceived gap aimed at per command (below 1 = cautious)."""
    calibration: float
    """Multiplier on how far the user believes a descriptor moves (< 1 = underestimates)."""
    magnitude_preference: dict[str, tuple[float, ...]]
    """Per distance band, a preference score per descriptor in ``MAGNITUDES`` order."""
    rotation_preference: tuple[float, ...]
    """Preference score per descriptor for rotations."""
    hover_m: float
    """Height above the object the user approaches before descending to grasp."""
    grasp_height_m: float
    """How high above the table the user wants the fingertips before closing, metres."""
    hold_fraction: float
    """How far from the middle toward an end (0..1 of the reachable part) the user holds long
    objects: some hold everything in the middle, others by the handle (``OBJECT_GRIPS``)."""
    hold_side: int
    """Which end (+1 or −1 along the long axis) the user takes when both ends are alike."""
    mix_rotation_prob: float
    """In a mixed phase, probability of turning/tilting next when orientation is still off."""
    open_before_close: float
    """Probability of saying "open" before the first close even if the gripper is open."""
    lift_magnitude: Magnitude
    """The descriptor used to lift a grasped object."""
    phrase_loyalty: float
    """Probability of using the favourite phrasing (else a random grammar phrasing)."""
    favourite_phrase: dict[str, int]
    """Per primitive code, an index into the grammar's phrasings (taken modulo their count)."""
    favourite_magnitude_phrase: dict[str, int]
    """Per descriptor, an index into the grammar's magnitude phrasings."""

    def to_dict(self) -> dict[str, Any]:
        return {
            "axis_order": list(self.axis_order),
            "plan": "".join(self.plan),
            "plan_loyalty": round(self.plan_loyalty, 4),
            "tilt_first": self.tilt_first,
            "aim": round(self.aim, 4),
            "calibration": round(self.calibration, 4),
            "magnitude_preference": {
                b: [round(v, 3) for v in p] for b, p in sorted(self.magnitude_preference.items())
            },
            "rotation_preference": [round(v, 3) for v in self.rotation_preference],
            "hover_m": round(self.hover_m, 4),
            "grasp_height_m": round(self.grasp_height_m, 4),
            "hold_fraction": round(self.hold_fraction, 4),
            "hold_side": self.hold_side,
            "mix_rotation_prob": round(self.mix_rotation_prob, 4),
            "open_before_close": round(self.open_before_close, 4),
            "lift_magnitude": self.lift_magnitude.value,
            "phrase_loyalty": round(self.phrase_loyalty, 4),
        }


@dataclass(frozen=True, slots=True)
class GroupPrototype:
    """Habits members of one group tend to share (drawn once per group from the seed)."""

    axis_order: tuple[str, ...]
    plan: tuple[str, ...]
    magnitude_preference: dict[str, tuple[float, ...]]


def _preference(rng: np.random.Generator, centre: int, spread: float) -> tuple[float, ...]:
    """A preference score per descriptor peaked at index ``centre`` with random wobble."""
    scores = [-abs(i - centre) * spread + float(rng.normal(0.0, 0.3)) for i in range(4)]
    top = max(scores)
    return tuple(s - top for s in scores)


def sample_prototype(group: str, rng: np.random.Generator) -> GroupPrototype:
    """Draw what a group's members tend to share."""
    params = GROUP_PARAMS[group]
    order = tuple(AXES[i] for i in rng.permutation(3))
    plan = PLANS[int(rng.choice(len(PLANS), p=_normalised(params.plan_weights)))]
    # Beginners favour small descriptors, advanced users larger ones, far gaps larger ones.
    base = {"beginner": 0, "intermediate": 1, "advanced": 1}[group]
    prefs = {
        "near": _preference(rng, base, 0.6),
        "mid": _preference(rng, min(base + 1, 3), 0.6),
        "far": _preference(rng, min(base + 2, 3), 0.6),
    }
    return GroupPrototype(axis_order=order, plan=plan, magnitude_preference=prefs)


def sample_habits(group: str, prototype: GroupPrototype, rng: np.random.Generator) -> Habits:
    """Draw one user's habits: the group prototype's with probability, else personal ones."""
    if group not in GROUP_PARAMS:
        raise ValueError(f"expected one of {GROUPS}, actually: {group!r}")
    params = GROUP_PARAMS[group]
    order = (
        prototype.axis_order if rng.random() < 0.55 else tuple(AXES[i] for i in rng.permutation(3))
    )
    plan = (
        prototype.plan
        if rng.random() < 0.5
        else PLANS[int(rng.choice(len(PLANS), p=_normalised(params.plan_weights)))]
    )
    prefs = {}
    for band in BANDS:
        shared = np.asarray(prototype.magnitude_preference[band])
        own = shared + rng.normal(0.0, 0.35, size=4)
        prefs[band] = tuple(float(v) for v in own - own.max())
    rot_centre = int(rng.choice(4, p=[0.15, 0.45, 0.3, 0.1] if group == "beginner" else None))
    return Habits(
        axis_order=order,
        plan=plan,
        plan_loyalty=float(rng.uniform(0.7, 0.95)),
        tilt_first=bool(rng.random() < 0.7),
        aim=float(rng.uniform(*params.aim_range)),
        calibration=float(np.exp(rng.normal(0.0, params.calibration_sd))),
        magnitude_preference=prefs,
        rotation_preference=_preference(rng, rot_centre, 0.5),
        hover_m=float(rng.uniform(*params.hover_range_m)),
        grasp_height_m=float(rng.uniform(0.0015, 0.0035)),
        hold_fraction=0.0 if rng.random() < 0.25 else float(rng.uniform(0.3, 1.0)),
        hold_side=1 if rng.random() < 0.5 else -1,
        mix_rotation_prob=float(rng.uniform(0.3, 0.6)),
        open_before_close=float(rng.uniform(0.0, 0.6)),
        lift_magnitude=MAGNITUDES[int(rng.choice(4, p=[0.05, 0.45, 0.3, 0.2]))],
        phrase_loyalty=float(rng.uniform(0.8, 0.95)),
        # Favourites lean to the grammar's first (most common) phrasings: most people say
        # "move left a little", fewer "slide left a wee bit".
        favourite_phrase={
            code: int(rng.geometric(0.4)) - 1
            for code in ("L", "R", "F", "B", "U", "D", "RL", "RR", "TU", "TD", "O", "C")
        },
        favourite_magnitude_phrase={m.value: int(rng.geometric(0.45)) - 1 for m in MAGNITUDES},
    )


def after_practice(habits: Habits, overshoots: int, commands: int) -> Habits:
    """The practice object teaches a user how far the descriptors move: calibration nears 1.

    A user who overshot a lot on the comb becomes a little more cautious; every user's
    misjudgement of the descriptors halves (the paper's users had a practice object for this).
    """
    calibration = float(np.exp(0.5 * np.log(habits.calibration)))
    aim = habits.aim
    if commands and overshoots / commands > 0.15:
        aim = max(0.35, aim * 0.93)
    return replace(habits, calibration=calibration, aim=aim)


def _normalised(weights: tuple[float, ...]) -> list[float]:
    total = float(sum(weights))
    return [w / total for w in weights]
