"""The grasp attempt (stage G) of a simulated user: fine alignment, open, descend, close, lift.

A failed grasp happens physically (fingers closed on nothing, or the object slipping out as the
gripper rises); the user sees it, reopens, corrects the pose and retries, and gives up after
``MAX_ATTEMPTS``. Kept apart from ``policy`` (the phases and the user's memory) so each module
stays small; ``GraspPhase`` is a mixin of ``SimulatedUser`` and uses its state.
"""

from __future__ import annotations

import logging
from typing import TYPE_CHECKING

import numpy as np

from assistant.language.types import Magnitude
from assistant.study.users.choice import choose_translation

if TYPE_CHECKING:
    from assistant.study.users.perception import Percept

_LOGGER = logging.getLogger(__name__)

GRASP_Z_TOLERANCE_M = 0.002
"""How close to the intended fingertip height a user descends before closing."""

RISE_SEEN_M = 0.0015
"""An object pinched between the fingers that rose this much is seen to come up with them."""

MAX_ATTEMPTS = 5
"""After this many failed grasps on one object a user gives up, whatever the command cap."""

RETRY_TOLERANCE_M = 0.0035
"""The finest centring a user attempts (the arm's smallest step is 3 mm)."""

OPEN_ENOUGH_M = 0.035
"""A gripper opened less than this looks too narrow to a user about to grasp."""


class GraspPhase:
    """Stage G of ``SimulatedUser`` (which provides the state these methods read and write)."""

    def _grasp(self, percept: Percept) -> tuple[str, Magnitude] | None:
        """Fine alignment, open, descend, close, lift; on a failed grasp reopen and retry."""
        view = percept.view
        step = self._grasp_step
        if step == "closed":
            if not view.fingers_on_object:
                # Closed on air: the user judges they were too high and will go right down.
                self._table_stop_z = None
                usual = min(self._grasp_height, self.habits.grasp_height_m)
                self._grasp_height = max(0.0, usual - 0.0015)
                self._grasp_step = "reopen"
                return "O", Magnitude.DEFAULT
            self._grasp_step = "lifting"
            return "U", self.habits.lift_magnitude
        if step == "lifting":
            rose = view.object_xyz[2] - view.object_rest_z_m > RISE_SEEN_M
            if view.fingers_on_object and (rose or view.lifted):
                return "U", self.habits.lift_magnitude
            # It slipped out: next time lower still, where the fingers hold more of it.
            self._grasp_height = max(0.0, self._grasp_height - 0.001)
            self._careful = True
            self._grasp_step = "reopen"
            return "O", Magnitude.DEFAULT
        if step == "reopen":
            self._grasp_step = "align"
            self._nudged = False
            self.attempts += 1
            if self.attempts >= MAX_ATTEMPTS:
                _LOGGER.debug("%s: %d failed grasps; giving up", self.user_id, self.attempts)
                return None
            if self.attempts >= 2:
                # Failed twice: lift clear, look again, and come down afresh.
                self._careful = True
                self._lowest_z = None
                return "U", Magnitude.MORE
        return self._align_and_close(percept)

    def _align_and_close(self, percept: Percept) -> tuple[str, Magnitude] | None:
        view = percept.view
        # After a grasp that slipped, or a second failure, the user centres more carefully; a
        # close on air above the object only sends them lower.
        retry = self._careful
        tol_deg = self.params.tolerance_deg * (1.0 if retry else 1.5)
        rotation = self._orient(percept, tol_deg)
        if rotation is not None:
            return rotation
        if view.opening_m < OPEN_ENOUGH_M:
            self._opened = True
            return "O", Magnitude.DEFAULT
        if not self._opened:
            self._opened = True
            if self.rng.random() < self.habits.open_before_close:
                return "O", Magnitude.DEFAULT
        tol_xy = self.params.tolerance_xy_m
        if retry:
            # After a failed grasp the user centres the gripper more carefully.
            tol_xy = max(tol_xy * 0.6, 1.5 * self.params.noise_abs_m, RETRY_TOLERANCE_M)
        move = choose_translation(
            self._target_gap(percept),
            (tol_xy, tol_xy, GRASP_Z_TOLERANCE_M),
            percept.distance_m,
            self.habits,
            self.params,
            self.rng,
            refused=self._refused,
        )
        if move is not None:
            return move
        if not self._nudged and (retry or self.rng.random() < self.params.p_extra_check):
            self._nudged = True
            gap = self._target_gap(percept)
            axis = int(np.argmax(np.abs(gap[:2])))
            code = ("F", "B")[gap[0] < 0] if axis == 0 else ("L", "R")[gap[1] < 0]
            return code, Magnitude.VERY_SMALL
        self._grasp_step = "closed"
        return "C", Magnitude.DEFAULT
