"""What the simulated usability study assumes and did not measure, in one place.

Every figure of ``experiment study`` rests on a model of a person (``timing``: how long they think,
speak, read; ``users.policy``: how they react to the arm's own move) and of the scene (how much the
objects' poses vary between sessions). None of these is measured on people here: each value is
from a cited source or a judgement, and ``docs/study.md`` says which, registered before the runs
judged on them. ``CONSERVATIVE`` sets each at its least favourable plausible value for the learner
and adds a pause for the person to look after each autonomous move; the study reports each
assumption on its own too (``ASSUMPTION_NAMES``).
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from typing import Any


@dataclass(frozen=True, slots=True)
class Assumptions:
    """The unmeasured parts of the study's model (``docs/study.md``, "Registered for issue 30")."""

    think_s: float = 1.35
    """Thinking before each utterance, seconds (KLM's mental operator M)."""
    speaking_wps: float = 150.0 / 60.0
    """Words spoken per second (150 a minute, conversational US English)."""
    announce: str = "shown"
    """An autonomous move's sentence is read while the arm moves (``shown``, 238 words a minute)
    or said aloud before it starts (``spoken``, at the speaking rate, as the paper's operator)."""
    look_s: float = 0.0
    """A pause after each autonomous move for the person to see where the arm went, seconds."""
    placed_height_cap: bool = True
    """A simulated user does not raise a gripper the arm put below their hover height."""
    jitter_m: float = 0.01
    """Each object's start x and y vary by up to this between sessions, metres."""
    jitter_deg: float = 15.0
    """Each object's start yaw varies by up to this between sessions, degrees."""

    def to_dict(self) -> dict[str, Any]:
        return {f.name: getattr(self, f.name) for f in fields(self)}

    @property
    def time_only(self) -> bool:
        """Whether these differ from the defaults only in the time model, so that the default
        run's logs can be re-read with them instead of running the sessions again."""
        return (self.placed_height_cap, self.jitter_m, self.jitter_deg) == (
            DEFAULT.placed_height_cap,
            DEFAULT.jitter_m,
            DEFAULT.jitter_deg,
        )


DEFAULT = Assumptions()
"""The study's model as registered."""
CONSERVATIVE = Assumptions(
    think_s=0.9,
    speaking_wps=180.0 / 60.0,
    announce="spoken",
    look_s=2.0,
    placed_height_cap=False,
    jitter_m=0.02,
    jitter_deg=30.0,
)
"""Each assumption at its least favourable plausible value for the learner (commands cheaper,
the announcement said before the move, a look after it, users who raise a gripper the arm put
low, objects that move twice as far), and a 2 s look after each autonomous move."""
ASSUMPTION_NAMES: tuple[str, ...] = tuple(f.name for f in fields(Assumptions))
"""Each assumption, as it is reported on and off."""


def one_conservative(name: str) -> Assumptions:
    """The defaults with only ``name`` at its conservative value (the jitter's two together).

    >>> one_conservative("look_s").look_s, one_conservative("look_s").think_s
    (2.0, 1.35)
    """
    if name not in ASSUMPTION_NAMES:
        raise ValueError(f"expected an assumption from {ASSUMPTION_NAMES}, actually: {name!r}")
    names = ("jitter_m", "jitter_deg") if name.startswith("jitter") else (name,)
    return replace(DEFAULT, **{n: getattr(CONSERVATIVE, n) for n in names})
