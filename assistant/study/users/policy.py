"""The simulated user: a seeded policy that watches the arm and says the next command.

The user works through a plan of phases, each the paper's grasping stage it will be labelled with
(section III-B): R orient (tilt the gripper down, turn the wrist to the object's yaw), T approach
(translate until above the object), M mixed (translations and rotations interleaved), and G grasp
attempt (fine moves, open, descend, close, lift). Every command is chosen closed-loop from a noisy
``Percept`` of the true ``View``; a failed grasp (fingers closed on nothing, object not rising) is
seen, the gripper reopened, the pose corrected and the grasp retried. The label of a command is
decided when the policy chooses it, never inferred afterwards: the phase it was in, except in the
mixed phase, where a command is labelled M only while the user is in fact mixing (both a turn and
a translation still to do). Once the pose is aligned, the translations left are labelled T (and
turns left with nothing to translate, R): the paper's M is where "patterns of translation and
rotation commands are mixed" and "the robot transitions in and out of translation and rotation
stages" (III-B.2), not a run of translations that happens to follow some turns.
"""

from __future__ import annotations

import logging
import math
from dataclasses import replace

import numpy as np

from assistant.language.types import MAGNITUDE_FACTORS, Command, Magnitude
from assistant.study.users.choice import (
    FLOOR_M,
    choose_rotation,
    choose_translation,
    translation_code,
)
from assistant.study.users.grasp import GraspPhase
from assistant.study.users.habits import (
    GROUP_PARAMS,
    MAGNITUDES,
    PLANS,
    Habits,
    hold_offset_m,
)
from assistant.study.users.perception import Percept, View, perceive
from assistant.study.users.voice import Utterance, Voice

_LOGGER = logging.getLogger(__name__)

APPROACH_TOLERANCE_M = (0.012, 0.012, 0.012)
"""Per axis, how close to the hover point counts as "above the object" (end of T / M)."""

COARSE_TOLERANCE_M = (0.05, 0.05, 0.06)
"""The first, coarse approach of a T-R-T plan stops this near the hover point."""

TILTED_DEG = 20.0
"""A gripper this far from pointing down looks tilted enough to keep it high."""

TILTED_HOVER_M = 0.07
"""How high above the object a user keeps a gripper that is still tilted."""

PITCH_TOLERANCE_DEG = 4.5
"""A gripper this far from vertical looks tilted to every user (half the smallest tilt step)."""

LOW_M = 0.03
"""Below this the user suspects the arm refuses a reach because the gripper is too low."""


class SimulatedUser(GraspPhase):
    """A seeded user with stable habits who grasps objects by saying primitive commands.

    Args:
        user_id: e.g. ``"u07"``.
        group: ``"beginner"``, ``"intermediate"`` or ``"advanced"``.
        habits: the user's habits (``sample_habits``), kept for every object.
        rng: the generator for this user's choices and perception.
        voice: turns a command into the user's words from the grammar.
    """

    def __init__(
        self,
        user_id: str,
        group: str,
        habits: Habits,
        rng: np.random.Generator,
        voice: Voice,
    ) -> None:
        self.user_id = user_id
        self.group = group
        self.habits = habits
        self.rng = rng
        self.voice = voice
        self.params = GROUP_PARAMS[group]
        self._pitch_floor_deg = -180.0
        """The user has learned the wrist will not tilt down to this pitch (or below)."""
        self._pitch_ceiling_deg = 180.0
        self.placed_height_cap = True
        """Whether a gripper the arm put below this user's hover height stays there (the study's
        registered assumption, ``assumptions.Assumptions.placed_height_cap``)."""
        self._table_stop_z: float | None = None
        """Fingertip height at which the arm refused to go lower near the table (remembered from
        object to object, if the user took note of it: ``GroupParams.p_remember_table``)."""
        self.begin("")

    # --- per object -----------------------------------------------------------------------

    def begin(self, object_name: str, rng: np.random.Generator | None = None) -> None:
        """Start on a new object: choose today's plan, forget the last object's state."""
        if rng is not None:
            self.rng = rng
        self.object_name = object_name
        if self.rng.random() < self.habits.plan_loyalty:
            self.plan: tuple[str, ...] = self.habits.plan
        else:
            self.plan = PLANS[int(self.rng.integers(0, len(PLANS)))]
        self._phase = 0
        self._label = self.plan[0]
        """The stage label of the command being chosen (see the module docstring)."""
        self._grasp_step = "align"
        self._refused: set[tuple[str, Magnitude]] = set()
        self._last: Utterance | None = None
        self._last_gap: float | None = None
        self._last_roll_error: float | None = None
        self._last_tool: tuple[float, float, float] | None = None
        self._last_distance = 0.0
        self._lowest_z: float | None = None
        self._lift_first = False
        self._lifting_clear = False
        self._pitch_settled = False
        self._placed_height: float | None = None
        """The fingertip height (as judged) at which the arm's own move (an autonomous approach)
        left the gripper on this object; None before any."""
        self._grasp_height = self.habits.grasp_height_m
        if self.rng.random() < self.params.p_hasty:
            # Today this user will close before the fingers are down around the object.
            self._grasp_height += float(self.rng.uniform(0.005, 0.012))
        self._hold_offset = hold_offset_m(object_name, self.habits)
        self._opened = False
        self._nudged = False
        self._careful = False
        self.attempts = 0
        self.commands = 0
        self.overshoots = 0

    def next_command(self, view: View) -> Utterance | None:
        """The next thing the user says after seeing ``view``; None when they give up."""
        percept = perceive(view, self.params, self.rng, hold_offset_m=self._hold_offset)
        self._learn_from_last(percept)
        while self._phase < len(self.plan):
            phase = self.plan[self._phase]
            self._label = phase
            choice = self._choose(phase, percept)
            if choice is not None:
                code, magnitude = choice
                utterance = self.voice.say(
                    code, magnitude, self.habits, self.rng, stage=self._label
                )
                self._remember(utterance, percept)
                return utterance
            self._phase += 1
        _LOGGER.debug("%s: no move left to try on %s; giving up", self.user_id, self.object_name)
        return None

    # --- bookkeeping ----------------------------------------------------------------------

    def _remember(self, utterance: Utterance, percept: Percept) -> None:
        self._last = utterance
        self.commands += 1
        axis = _axis_of(utterance.command.primitive)
        self._last_gap = None if axis is None else self._target_gap(percept)[axis]
        turning = utterance.command.primitive in ("RL", "RR")
        self._last_roll_error = percept.roll_error_deg if turning else None
        self._last_tool = percept.view.tool_xyz
        self._last_distance = percept.distance_m

    def _learn_from_last(self, percept: Percept) -> None:
        """What the user takes from how the arm answered their last command (refused it, or
        moved, and how far), before choosing the next one."""
        last = self._last
        if last is None:
            return
        view = percept.view
        if not view.last_ok:
            self._learn_from_refusal(last.command, view)
            return
        self._retry_refused(last.command)
        if last.command.is_rotation:
            self._lowest_z = None
        if last.command.is_translation and not view.fingers_on_object:
            self._recalibrate(last, view)
        if view.own_tool_xyz is not None:
            # The arm moved on by itself after the command: the gap now is the move's doing, not
            # an overshoot of the command's (the same user, learner off, never meets this).
            self._placed_height = percept.height_m
            return
        self._note_turn_overshoot(last.command, percept)
        self._note_translation_overshoot(last.command, percept)

    def _learn_from_refusal(self, command: Command, view: View) -> None:
        """The arm refused ``command``: not again from here, and, by why it was refused, where
        the wrist stops, where the bottom is, or that the gripper must be lifted first."""
        self._refused.add((command.primitive, command.magnitude))
        low = view.last_reason in {"table_collision", "blocked"}
        if command.primitive in {"TD", "TU"} and view.last_reason == "joint_limit":
            self._learn_pitch_limit(command, view.pitch_deg)
        if command.primitive == "D" and low:
            if command.magnitude == Magnitude.VERY_SMALL:
                self._learn_bottom(view.tool_xyz[2])
        elif command.primitive == "U":
            # Lifting itself is what the arm refused (a pinned grip): the grasp phase sees
            # the object did not come up and reopens; lifting "first" would only repeat it.
            pass
        elif _lift_would_help(command, view, low):
            self._lift_first = True

    def _learn_pitch_limit(self, command: Command, pitch_deg: float) -> None:
        """A tilt refused at the wrist's limit: remembered from object to object, the wrist stops
        before this pitch. Memory is coarse: the tried pitch to the nearest tilt step."""
        step = (command.factor or 0.3) * 90.0
        if command.primitive == "TD":
            tried = round((pitch_deg - step) / 9.0) * 9.0
            if abs(tried + 90.0) < 1e-6:
                # Refused right at vertical: as far down as this arm will go today.
                self._pitch_settled = True
            else:
                self._pitch_floor_deg = max(self._pitch_floor_deg, tried)
        else:
            tried = round((pitch_deg + step) / 9.0) * 9.0
            self._pitch_ceiling_deg = min(self._pitch_ceiling_deg, tried)

    def _learn_bottom(self, z: float) -> None:
        """Not even a little lower: the user remembers the height ``z`` as the bottom, and some
        (``GroupParams.p_remember_table``) expect the arm to stop there next time too."""
        self._lowest_z = z
        if self.rng.random() < self.params.p_remember_table:
            self._table_stop_z = z

    def _retry_refused(self, done: Command) -> None:
        """Something moved, so what was refused may work now; but a smaller step of the same
        move going through does not make the refused bigger one any likelier. Lifting clear is
        not a fresh start: what was refused down there stays refused."""
        if not self._lifting_clear:
            self._refused = {
                (code, m)
                for code, m in self._refused
                if code == done.primitive and MAGNITUDES.index(m) > MAGNITUDES.index(done.magnitude)
            }
        self._lifting_clear = False

    def _note_turn_overshoot(self, command: Command, percept: Percept) -> None:
        """Turned past the alignment: the way back takes a smaller word, as for a translation
        (without it a user whose words seem shorter than they are turns 27 degrees left, right,
        left... around a 13-degree error)."""
        before = self._last_roll_error
        if before is None:
            return
        now = percept.roll_error_deg
        if now * before < 0 and abs(now) > self.params.tolerance_deg:
            self.overshoots += 1
            self._refused.add(("RL" if now > 0 else "RR", command.magnitude))

    def _note_translation_overshoot(self, command: Command, percept: Percept) -> None:
        """Went past the target on the command's axis: the way back takes a smaller word than
        the one that overshot (and when even "a little" overshot, this axis is as good as it
        gets)."""
        axis = _axis_of(command.primitive)
        if axis is None or self._last_gap is None:
            return
        now = self._target_gap(percept)[axis]
        if now * self._last_gap < 0 and abs(now) > APPROACH_TOLERANCE_M[axis] / 2:
            self.overshoots += 1
            back = translation_code("xyz"[axis], now)
            self._refused.add((back, command.magnitude))

    def _recalibrate(self, last: Utterance, view: View) -> None:
        """Seeing how far the gripper actually went, the user revises how far the words go.

        The step the user expected (eq. 1 as they understand it, from the distance they judged)
        is compared with the move they saw (judged with their perception noise); their
        ``calibration`` moves toward the ratio by the group's ``learn_rate``, and the lesson is
        kept for the next objects. Beginners learn slowly, so their overshoots persist longer.
        The step is the command's own (``View.own_tool_xyz``): an autonomous move after a
        translation is not the words' doing, and counting it would teach a user that "a little"
        goes decimetres.
        """
        if self._last_tool is None or self.params.learn_rate <= 0.0:
            return
        factor = MAGNITUDE_FACTORS[last.command.magnitude]
        expected = max(factor * self._last_distance, FLOOR_M)
        # The command's own step: an autonomous move after it is not what the words did.
        moved = math.dist(view.own_tool_xyz or view.tool_xyz, self._last_tool)
        if moved < 0.5 * FLOOR_M:
            return
        seen = moved * math.exp(float(self.rng.normal(0.0, self.params.noise_rel)))
        rate = self.params.learn_rate
        belief = math.log(self.habits.calibration)
        log_cal = (1.0 - rate) * belief + rate * math.log(seen / expected)
        self.habits = replace(self.habits, calibration=math.exp(log_cal))

    def _target_gap(self, percept: Percept) -> tuple[float, float, float]:
        """Gap to where the user is heading now: the hover point, or the grasp height in G."""
        gx, gy, gz = percept.gap_xyz
        phase = self.plan[min(self._phase, len(self.plan) - 1)]
        if phase != "G" and abs(percept.pitch_error_deg) > TILTED_DEG:
            # A gripper still far from pointing down is kept high: it would not fit lower.
            return gx, gy, gz + max(self.habits.hover_m, TILTED_HOVER_M)
        if phase == "G":
            # Closing in, nobody goes back up to reach the height they meant to close at.
            gz = min(self._grasp_height - percept.height_m, 0.0)
            lowest = self._lowest_z
            if gz < 0 and lowest is not None and percept.view.tool_xyz[2] <= lowest + 0.001:
                gz = 0.0
            stop = self._table_stop_z
            if gz < 0 and stop is not None and percept.height_m <= stop + 0.0005:
                # As low as the arm went last time: no use asking for lower.
                gz = 0.0
            return gx, gy, gz
        up = gz + self.habits.hover_m
        if self._placed_height is not None and self.placed_height_cap:
            # The arm brought the gripper down below the height where this user slows down
            # before the grasp: nobody raises it back to that height only to come down again;
            # the arm's height stands in for it. A user's own overshoot stays
            # an overshoot (_learn_from_last), and what they lowered themselves they may raise.
            up = min(up, self._placed_height - percept.height_m)
        return gx, gy, up

    # --- phases ---------------------------------------------------------------------------

    def _choose(self, phase: str, percept: Percept) -> tuple[str, Magnitude] | None:
        if self._lift_first:
            # Lifting clear is not a fresh start: what was refused down there stays refused.
            self._lift_first = False
            self._lifting_clear = True
            return "U", self.habits.lift_magnitude
        if phase == "R":
            return self._orient(percept, self.params.tolerance_deg)
        if phase == "T":
            coarse = self.plan == ("T", "R", "T", "G") and self._phase == 0
            return self._approach(percept, COARSE_TOLERANCE_M if coarse else APPROACH_TOLERANCE_M)
        if phase == "M":
            return self._mixed(percept)
        return self._grasp(percept)

    def _orient(self, percept: Percept, tolerance_deg: float) -> tuple[str, Magnitude] | None:
        """Tilt down and turn the wrist (in the user's habitual order) until aligned.

        Whether the gripper points straight down is judged more strictly than its turn
        (``PITCH_TOLERANCE_DEG``): a tilted gripper cannot reach down to a flat object.
        """
        # The pitch error is the tilt still needed: negative means tilt down (TD).
        tilt = (
            ("TU", "TD", percept.pitch_error_deg)
            if abs(percept.pitch_error_deg) > min(tolerance_deg, PITCH_TOLERANCE_DEG)
            and not (self._pitch_settled and percept.pitch_error_deg < 0)
            else None
        )
        roll = (
            ("RL", "RR", percept.roll_error_deg)
            if abs(percept.roll_error_deg) > tolerance_deg
            else None
        )
        order = [tilt, roll] if self.habits.tilt_first else [roll, tilt]
        for item in order:
            if item is None:
                continue
            plus, minus, error = item
            choice = choose_rotation(
                plus,
                minus,
                error,
                self.habits,
                self.params,
                self.rng,
                refused=self._refused | self._tilt_limit(plus, error, percept.view.pitch_deg),
            )
            if choice is None and plus == "RL":
                # The wrist ran into its limit one way: turn the other way round (fingers are
                # symmetric, so 180 degrees further is the same alignment).
                flipped = error - 180.0 if error > 0 else error + 180.0
                choice = choose_rotation(
                    plus, minus, flipped, self.habits, self.params, self.rng, refused=self._refused
                )
            if choice is not None:
                return choice
        return None

    def _tilt_limit(self, plus: str, error: float, pitch_deg: float) -> set[tuple[str, Magnitude]]:
        """Tilts the user knows would go past the wrist's limit from the current pitch."""
        if plus != "TU":
            return set()
        if error < 0:
            return {
                ("TD", m)
                for m in MAGNITUDES
                if pitch_deg - MAGNITUDE_FACTORS[m] * 90.0 < self._pitch_floor_deg + 0.5
            }
        return {
            ("TU", m)
            for m in MAGNITUDES
            if pitch_deg + MAGNITUDE_FACTORS[m] * 90.0 > self._pitch_ceiling_deg - 0.5
        }

    def _approach(
        self, percept: Percept, tolerance: tuple[float, float, float]
    ) -> tuple[str, Magnitude] | None:
        """Translate toward the point ``hover_m`` above the object."""
        return choose_translation(
            self._target_gap(percept),
            tolerance,
            percept.distance_m,
            self.habits,
            self.params,
            self.rng,
            refused=self._refused,
        )

    def _mixed(self, percept: Percept) -> tuple[str, Magnitude] | None:
        """Interleave turning and translating, as users do who fix the pose on the way."""
        rotation = self._orient(percept, self.params.tolerance_deg)
        translation = self._approach(percept, APPROACH_TOLERANCE_M)
        if rotation is not None and translation is not None:
            return rotation if self.rng.random() < self.habits.mix_rotation_prob else translation
        # Only one kind of move is left: the user is no longer mixing (see the module docstring).
        if rotation is not None:
            self._label = "R"
            return rotation
        self._label = "T"
        return translation


def _lift_would_help(command: Command, view: View, low: bool) -> bool:
    """Whether a refusal says to lift the gripper first: turning it this low would hit the table,
    or it pushes on something, or a translation was refused with the gripper this low."""
    return (low and (command.is_rotation or view.last_reason == "blocked")) or (
        command.is_translation
        and view.last_reason in {"joint_limit", "out_of_reach", "singular"}
        and view.tool_xyz[2] < LOW_M
    )


def _axis_of(code: str) -> int | None:
    return {"F": 0, "B": 0, "L": 1, "R": 1, "U": 2, "D": 2}.get(code)
