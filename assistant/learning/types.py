"""The learner's stage-boundary types: what it tells the dialogue after each command.

The learner (``assistant.learning.intent.IntentEngine``) returns an ``Intent`` and the dialogue
(``assistant.dialogue``) reads it: the type belongs to the learner, so ``learning`` imports
nothing from ``dialogue``.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Intent:
    """What the learner believes after the latest command (paper, Phases I and II).

    The one definition: the learner (``IntentEngine.observe``) returns it and the dialogue reads it.
    """

    next_command: str | None = None
    """The predicted next primitive, when its probability reaches the threshold."""
    next_probability: float | None = None
    """P(next_command), >= the threshold when given; None without a prediction."""
    next_seen: int = 0
    """How many times the pattern behind the prediction was followed by it (0: not known)."""
    next_total: int = 0
    """How many times that pattern was followed by any command (0: not known)."""
    stage: str | None = None
    """R, T, G or M, when a window is long enough to classify."""
    stage_probability: float | None = None
    """P(stage | the last test_window commands); None without a stage."""
    approach: bool = False
    """True when the approach stage T is detected: the cue for an autonomous move."""
    pitch_deg: float | None = None
    """The pitch the autonomous approach should end in (an orientation prediction); None: the
    dialogue's own ``approach_pitch_deg``."""
    roll_deg: float | None = None
    """The world roll (J1 + J5, modulo 180°) to turn the wrist to before the approach; None
    keeps it."""
    offset_xy_m: tuple[float, float] | None = None
    """Where above the object the approach should end: x/y from its geometric centre, metres
    (where earlier grasps of it ended); None: above the centre, the paper's endpoint."""
    height_m: float | None = None
    """How high above the object's geometric centre the approach should end (where earlier
    grasps of it closed, ``OrientationPrediction.height_m``), if the arm's check of the whole
    move passes; None: the paper's 2.3 cm (``DialogueConfig.endpoint_offset_m``)."""
    habit_grasps: int = 0
    """The approach is offered early, to where this person grasped the object before (their own
    grasps of it, this many): the cue is their history, not the approach stage; 0: it is not."""

    @property
    def reason(self) -> str:
        """Why an approach is offered, as logged: ``habit`` or ``approach_stage``."""
        return "habit" if self.habit_grasps else "approach_stage"
