"""Fakes for unit tests of one stage only; every path is also tested with the real parts."""

from __future__ import annotations

import math
import time
from collections.abc import Iterable, Sequence
from dataclasses import replace

import numpy as np

from assistant.learning.types import Intent
from assistant.robot import kinematics as kin
from assistant.robot.types import ActionResult, RobotAction, RobotState, Vec3
from assistant.speech.types import SAMPLE_RATE_HZ, AudioBlock, Hypothesis, Transcript, Utterance

_SHOULDER_XYZ: Vec3 = (0.0, 0.0, kin.SHOULDER_HEIGHT_M)
_REACH_M = kin.UPPER_ARM_M + kin.FOREARM_M + kin.TOOL_LENGTH_M
"""The farthest the A255's tool gets from its shoulder, arm and wrist stretched out, metres."""


class FakeRobot:
    """A kinematic point arm that records actions and can be told to refuse or to grasp.

    ``refuse`` maps an action kind to a reason code returned instead of moving. Like the arm, a
    move to a point farther from the shoulder than the stretched-out A255 reaches is refused as
    ``out_of_reach`` and moves nothing. Closing within ``grasp_radius_m`` of the object, then
    moving up, counts as holding it.
    """

    def __init__(self, *, object_xyz: Vec3 = (0.35, 0.0, 0.005), object_name: str = "spoon"):
        self.object_xyz = object_xyz
        self.object_name = object_name
        self.actions: list[RobotAction] = []
        self.refuse: dict[str, str] = {}
        self.stops = 0
        self.grasp_radius_m = 0.02
        self._closed_on_object = False
        self._state = self._home()

    @staticmethod
    def _home() -> RobotState:
        return RobotState((0.0, 60.0, -30.0, -30.0, 0.0), (0.30, 0.0, 0.25), -30.0, 0.0, 0.06)

    def reset(self, *, seed: int | None = None, object_name: str | None = None) -> RobotState:
        self.object_name = object_name or self.object_name
        self._state = self._home()
        self._closed_on_object = False
        self.actions.clear()
        return self._state

    def state(self) -> RobotState:
        return self._state

    def object_position(self, name: str | None = None) -> Vec3:
        return self.object_xyz

    def stop(self) -> None:
        self.stops += 1

    def close(self) -> None:
        pass

    def check(self, action: RobotAction, *, after: Sequence[RobotAction] = ()) -> ActionResult:
        refused = [
            self.refuse.get(a.kind) or self._beyond_reach(a)
            for a in (*after, action)
            if a.kind in self.refuse or self._beyond_reach(a)
        ]
        reason = refused[0] if refused else None
        return ActionResult(ok=reason is None, before=self._state, after=self._state, reason=reason)

    def execute(self, action: RobotAction) -> ActionResult:
        self.actions.append(action)
        before = self._state
        reason = self.refuse.get(action.kind) or self._beyond_reach(action)
        if reason is not None:
            return ActionResult(ok=False, before=before, after=before, reason=reason)
        s = before
        if action.kind == "translate":
            s = replace(
                s, tool_xyz=tuple(a + d for a, d in zip(s.tool_xyz, action.delta_xyz, strict=True))
            )
        elif action.kind == "move_to" and action.target_xyz is not None:
            s = replace(s, tool_xyz=action.target_xyz)
            if action.pitch_deg is not None:
                s = replace(s, pitch_deg=action.pitch_deg)
        elif action.kind == "rotate":
            if action.joint == "roll":
                s = replace(s, roll_deg=s.roll_deg + action.delta_deg)
            else:
                s = replace(s, pitch_deg=s.pitch_deg + action.delta_deg)
        elif action.kind == "open":
            s = replace(s, opening_m=0.06, holding=None)
            self._closed_on_object = False
        elif action.kind == "close":
            near = math.dist(s.tool_xyz, self.object_xyz) <= self.grasp_radius_m
            self._closed_on_object = near
            s = replace(s, opening_m=0.004 if near else 0.0)
        if (
            self._closed_on_object
            and action.kind == "translate"
            and action.delta_xyz[2] > 0
            and s.tool_xyz[2] > self.object_xyz[2] + 0.01
        ):
            s = replace(s, holding=self.object_name)
        self._state = s
        return ActionResult(ok=True, before=before, after=s, duration_s=0.5)

    def _beyond_reach(self, action: RobotAction) -> str | None:
        """``out_of_reach`` when the move ends (or passes) beyond the arm's reach, else None."""
        tool = self._state.tool_xyz
        if action.kind == "translate":
            points = [tuple(a + d for a, d in zip(tool, action.delta_xyz, strict=True))]
        elif action.kind == "move_to":
            points = [p for p in (action.via_xyz, action.target_xyz) if p is not None]
        else:
            return None
        far = any(math.dist(p, _SHOULDER_XYZ) > _REACH_M for p in points)
        return "out_of_reach" if far else None


class ScriptedIntent:
    """An intent source that returns the given intents in turn (then empty ones)."""

    def __init__(self, intents: list[Intent]):
        self.intents = list(intents)
        self.observed: list[str] = []
        self.resets = 0

    def reset(self) -> None:
        self.resets += 1

    def observe(self, primitive: str, step: object = None) -> Intent:
        self.observed.append(primitive)
        return self.intents.pop(0) if self.intents else Intent()


Scripted = str | Sequence[tuple[str, float]]
"""What a ``ScriptedRecognizer`` hears in one utterance: the text (confidence 1.0; "" for
nothing), or an n-best of ``(text, confidence)`` pairs, best first."""


class ScriptedRecognizer:
    """A ``Recognizer`` that hears its script, one transcript per utterance, in order.

    ``ScriptedRecognizer(["move down a little"])`` hears "move down a little" in the first
    utterance. As the real engines do, it hears nothing (``no_speech``, the script kept) when no
    audio or only digital silence was fed; once it has phrases (``phrases=``, ``set_phrases``)
    it is held to them: a hypothesis outside them is dropped, and an utterance left with none is
    ``out_of_grammar``. A decode of an utterance that extends the one decoded last (a draft the
    speaker went on from) is that utterance again, not the next one. Running out of script raises
    ``LookupError``: the test decoded more utterances than it meant to.
    """

    name = "scripted"

    def __init__(self, script: Iterable[Scripted], *, phrases: Iterable[str] | None = None):
        self.script: list[tuple[Hypothesis, ...]] = [_hypotheses(s) for s in script]
        self.phrases: list[str] | None = None if phrases is None else list(phrases)
        self.transcripts: list[Transcript] = []
        """What it heard, in order (a repeated decode of a draft not counted)."""
        self._blocks: list[np.ndarray] = []
        self._last: tuple[Utterance, Transcript] | None = None

    def reset(self) -> None:
        self._blocks = []

    def accept(self, block: AudioBlock) -> None:
        if block.sample_rate_hz != SAMPLE_RATE_HZ:
            raise ValueError(f"expected {SAMPLE_RATE_HZ} Hz, actually: {block.sample_rate_hz}")
        self._blocks.append(np.asarray(block.samples, np.int16))

    def result(self, *, end_of_speech_at: float | None = None) -> Transcript:
        samples = np.concatenate(self._blocks) if self._blocks else np.zeros(0, np.int16)
        self.reset()
        return self._heard(samples, end_of_speech_at)

    def transcribe(self, utterance: Utterance) -> Transcript:
        last, self._last = self._last, None
        if last is not None and _extends(utterance, last[0]):
            transcript = last[1]
        else:
            transcript = self._heard(utterance.samples, utterance.end_of_speech_at or None)
        self._last = (utterance, transcript)
        return transcript

    def set_phrases(self, phrases: Iterable[str]) -> None:
        self.phrases = list(phrases)

    def _heard(self, samples: np.ndarray, end_of_speech_at: float | None) -> Transcript:
        latency = 0.0 if end_of_speech_at is None else (time.monotonic() - end_of_speech_at) * 1e3
        if not np.any(samples):
            return Transcript("", 0.0, (), self.name, latency, 0.0, "no_speech")
        if not self.script:
            raise LookupError(
                f"the script ran out after {len(self.transcripts)} utterances: "
                f"{[t.text for t in self.transcripts]!r}"
            )
        nbest = self.script.pop(0)
        known = None if self.phrases is None else set(self.phrases)
        kept = tuple(h for h in nbest if known is None or h.text in known)
        if not nbest:
            transcript = Transcript("", 0.0, (), self.name, latency, 0.0, "no_speech")
        elif not kept:
            text = nbest[0].text
            transcript = Transcript(
                text, 0.0, (Hypothesis(text, 0.0),), self.name, latency, 0.0, "out_of_grammar"
            )
        else:
            transcript = Transcript(kept[0].text, kept[0].confidence, kept, self.name, latency, 0.0)
        self.transcripts.append(transcript)
        return transcript


def _hypotheses(scripted: Scripted) -> tuple[Hypothesis, ...]:
    if isinstance(scripted, str):
        return (Hypothesis(scripted, 1.0),) if scripted else ()
    return tuple(Hypothesis(text, confidence) for text, confidence in scripted)


def _extends(utterance: Utterance, earlier: Utterance) -> bool:
    """``utterance`` is ``earlier`` gone on: the same start, its samples and more after them."""
    n = len(earlier.samples)
    return (
        utterance.start_s == earlier.start_s
        and len(utterance.samples) > n
        and np.array_equal(utterance.samples[:n], earlier.samples)
    )
