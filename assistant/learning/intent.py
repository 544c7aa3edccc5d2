"""The online intent engine the dialogue calls after every command: next command, stage, target.

After each primitive the user gives, :meth:`IntentEngine.observe` returns an :class:`Intent`:

- the next command Phase I predicts (paper III-A, the literal algorithm) with its probability,
  when that probability is greater than the threshold (0.7, the paper's choice);
- the grasping stage Phase II classifies from the last ``test_window`` commands (naive Bayes),
  with its probability; None until ``test_window`` commands have been given;
- ``approach``: True when that stage is T (approach/translate). The dialogue then moves the
  gripper to the target endpoint — 2.3 cm above the object's geometric centre (paper III-B.3,
  ``assistant.dialogue.approach.ENDPOINT_ABOVE_M``) — if the arm is farther than that and the
  pose is not singular; the engine never moves the arm.
- ``pitch_deg`` / ``roll_deg`` / ``offset_xy_m`` / ``height_m``: with an ``orientation`` given
  (an :class:`~assistant.learning.orientation.OrientationPrediction` for this user and object,
  beyond the paper), the orientation the autonomous move should turn the gripper to (the roll as
  a world roll, J1 + J5) and where it should end (above where earlier grasps of it closed, not
  its centre, and as high as they closed, not 2.3 cm); None otherwise.

The defaults are the paper's configuration (III-B.5: "a testing window size of two or three
commands coupled with a training window of three commands and the filtered method", the filter
passing commands "predicted with greater than 70% certainty"): ``filtered=True`` reports the
stage only after a command that Phase I had predicted right with p > 0.7 (as the experiments
read the filter), test window 2 (the classifier is fitted on windows of 3 by ``learn fit``), and
``strict=True`` (p > t, not p >= t). ``SETTINGS["unfiltered"]`` is the earlier configuration:
the stage after every command, test window 3, p >= 0.7. ``SETTINGS["confident"]`` is the other
literal reading of the filter (``filter_on="confident"``): the stage after every command Phase I
had predicted with p > 0.7, right or wrong (the Phase II experiment's ``filtered_confident``).
The text says which commands pass — those "that could be predicted with greater than 70%
certainty" — not that the prediction had to come true; on the learner-off sessions of roster
2010 it finds the approach stage in 47 of 60 sessions (median command 8, the paper's "by the
seventh"), the ``right`` reading in 15 (median 9).

Modes: ``offline`` keeps the pattern table and extends it with every observed command and every
learned session; ``online`` starts each session (``reset()``) with an empty table of the same
parameters, so only the current session is known (the paper's two tables).

Beyond the paper, the engine can weigh the person (``SETTINGS["personal"]``):

- ``own``: a pattern table of the person's own commands only, which predicts first; the shared
  table (the seed corpus, extended offline) is backed off to where the person's own history
  does not know the pattern or predicts nothing above the threshold. A habit the person showed
  twice is then predicted even where a thousand commands of the corpus say otherwise.
- ``pose_stages``: Phase II from what the arm knows, not the primitives alone
  (``pose_stages.PoseStageClassifier``: the commands' magnitudes and the arm's pose and motion,
  never the object's pose; 86 % against the paper's reading's 78 % unfiltered at test window 2,
  ``docs/learner.md``), given each command's ``CommandStep``.
- ``habit``: when the orientation prediction comes from the person's own earlier grasps of this
  object (``OrientationPrediction.source == "own"``), the approach is offered after their first
  command of the session (``Intent.habit_grasps``), to where and as they grasped it, instead of
  waiting for Phase II to find the approach stage; the dialogue checks it whole, announces it
  (or asks), and it stays stoppable and undoable. A newcomer gets the paper's trigger.
"""

from __future__ import annotations

import logging
from pathlib import Path

from assistant.config import LearnerMode
from assistant.learning.orientation import OrientationPrediction
from assistant.learning.patterns import PatternTable
from assistant.learning.pose_stages import POSE_STAGES_FILE, CommandStep, PoseStageClassifier
from assistant.learning.predictors import PaperPredictor, Prediction
from assistant.learning.stages import StageClassifier
from assistant.learning.types import Intent

_LOGGER = logging.getLogger(__name__)

MODES: tuple[str, ...] = tuple(m.value for m in LearnerMode if m is not LearnerMode.OFF)
_PERSONAL: dict[str, object] = {
    "threshold": 0.7,
    "strict": True,
    "test_window": 3,
    "filtered": False,
    "personal": True,
    "habit": True,
}
SETTINGS: dict[str, dict[str, object]] = {
    "paper": {"threshold": 0.7, "strict": True, "test_window": 2, "filtered": True},
    "unfiltered": {"threshold": 0.7, "strict": False, "test_window": 3, "filtered": False},
    "confident": {
        "threshold": 0.7,
        "strict": True,
        "test_window": 2,
        "filtered": True,
        "filter_on": "confident",
    },
    "personal": _PERSONAL,
    "arm-aware": {**_PERSONAL, "pose": True},
}
"""Named engine configurations: the paper's, the earlier unfiltered one, the paper's with the
other reading of its filter (``confident``), ``personal``: Phase II after every command, the
person's own table first, and the early move for an object they grasped before (the module
docstring), and ``arm-aware``: as ``personal`` with Phase II from what the arm knows (``pose``:
the commands' magnitudes and the arm's own pose, ``pose_stages``)."""
HABIT_AFTER_COMMANDS = 1
"""The early move to a person's own grasp of the object is offered after this many commands:
the first says they have started, and where they begin is still far from the object."""
OWN_PATTERNS_FILE = "own_patterns.json"
FILTER_ON: tuple[str, ...] = ("right", "confident")
"""Which commands the filter passes: those Phase I predicted right, or predicted at all."""
PATTERNS_FILE = "patterns.json"
STAGES_FILE = "stages.json"


def load_pose_stages(models_dir: Path) -> PoseStageClassifier:
    """The arm-aware stage classifier of ``models_dir``, else the committed one (a person's
    folder holds the tables learned from their sessions, not this classifier).

    Raises:
        ModelMissing: neither file can be read.
    """
    from assistant import paths

    own = Path(models_dir) / POSE_STAGES_FILE
    return PoseStageClassifier.load(own if own.exists() else paths.MODELS_DIR / POSE_STAGES_FILE)


class IntentEngine:
    """Phase I and Phase II together, driven one command at a time by the dialogue.

    Args:
        patterns: the Phase I pattern table (``learn fit`` writes ``models/patterns.json``).
        stages: the Phase II stage classifier (``models/stages.json``).
        threshold: Phase I's prediction threshold t.
        test_window: how many recent commands Phase II classifies (the paper's 2).
        mode: ``"offline"`` (keep and extend the table) or ``"online"`` (cleared per session).
        filtered: report the stage only after a command Phase I predicted (the paper's).
        filter_on: ``right`` (the prediction came true) or ``confident`` (a prediction was
            made, p > threshold, whatever came): see the module docstring.
        strict: predict only when p > threshold (the paper's "greater than"); else p >= it.
        orientation: the predicted grasp orientation for this session's user and object
            (``OrientationPredictor.predict``); None keeps the gripper's orientation.
        personal: keep a table of the person's own commands (``own``) and predict from it first.
        own: that table, as learned so far (an empty one when ``personal`` and None).
        habit: offer the approach early when ``orientation`` comes from the person's own
            grasps of the object (the module docstring).
        pose: classify the stage with ``pose_stages`` (``load`` reads ``pose_stages.json``).
        pose_stages: the arm-aware stage classifier; given, it replaces ``stages`` for every
            command whose step ``observe`` is told.
    """

    def __init__(
        self,
        patterns: PatternTable,
        stages: StageClassifier,
        *,
        threshold: float = 0.7,
        test_window: int = 2,
        mode: str = "offline",
        filtered: bool = True,
        strict: bool = True,
        orientation: OrientationPrediction | None = None,
        filter_on: str = "right",
        personal: bool = False,
        own: PatternTable | None = None,
        habit: bool = False,
        pose: bool = False,
        pose_stages: PoseStageClassifier | None = None,
    ):
        if filter_on not in FILTER_ON:
            raise ValueError(f"expected filter_on in {FILTER_ON}, actually: {filter_on!r}")
        if mode not in MODES:
            raise ValueError(f"expected mode in {MODES}, actually: {mode!r}")
        if test_window < 1:
            raise ValueError(f"expected test_window >= 1, actually: {test_window!r}")
        self.patterns = patterns
        self.stages = stages
        self.threshold = threshold
        self.test_window = test_window
        self.mode = mode
        self.filtered = filtered
        self.orientation = orientation
        self.strict = strict
        self.filter_on = filter_on
        self.personal = personal
        self.own = own
        self.habit = habit
        self.pose = pose
        self.pose_stages = pose_stages
        if personal and own is None:
            self.own = PatternTable(
                min_length=patterns.min_length,
                max_length=patterns.max_length,
                min_count=patterns.min_count,
            ).clear()
        self._own_predictor = None if self.own is None else self._new_predictor(self.own)
        self._table = patterns
        self._predictor = self._new_predictor(patterns)
        self._observed: list[str] = []
        self._pending: Prediction | None = None
        self.reset()

    def _new_predictor(self, table: PatternTable) -> PaperPredictor:
        return PaperPredictor(table, threshold=self.threshold, learn=True, strict=self.strict)

    @classmethod
    def load(cls, models_dir: Path | str, **options: object) -> IntentEngine:
        """An engine from ``models_dir/patterns.json`` and ``models_dir/stages.json``.

        Raises:
            ModelMissing: either file is missing or unreadable (run ``learn fit``).
        """
        models_dir = Path(models_dir)
        patterns = PatternTable.load(models_dir / PATTERNS_FILE)
        stages = StageClassifier.load(models_dir / STAGES_FILE)
        if options.get("pose") and options.get("pose_stages") is None:
            options["pose_stages"] = load_pose_stages(models_dir)
        return cls(patterns, stages, **options)  # type: ignore[arg-type]

    def save(self, models_dir: Path | str) -> None:
        """Write the (extended) offline table, the person's own and the classifier as JSON."""
        models_dir = Path(models_dir)
        self.patterns.save(models_dir / PATTERNS_FILE)
        self.stages.save(models_dir / STAGES_FILE)
        if self.own is not None:
            self.own.save(models_dir / OWN_PATTERNS_FILE)

    @property
    def table(self) -> PatternTable:
        """The table predictions come from now (a per-session one in online mode)."""
        return self._table

    def reset(self) -> None:
        """A new session starts: clear the context (and, online, the table)."""
        if self.mode == "online":
            self._table = PatternTable(
                min_length=self.patterns.min_length,
                max_length=self.patterns.max_length,
                min_count=self.patterns.min_count,
            ).clear()
            self._predictor = self._new_predictor(self._table)
        self._predictor.reset()
        if self._own_predictor is not None:
            self._own_predictor.reset()
        self._observed = []
        self._steps: list[CommandStep] = []
        self._pending = None

    def _predict(self) -> tuple[Prediction | None, PatternTable, tuple[str, ...]]:
        """The next command from the person's own table, else the shared one: the prediction,
        the table it came from and the pattern it was looked up with."""
        own = self._own_predictor
        if own is not None:
            guess = own.predict()
            if guess is not None:
                return guess, own.table, own.pattern
        return self._predictor.predict(), self._table, self._predictor.pattern

    @property
    def habit_move(self) -> bool:
        """Whether this session's approach is offered early: the orientation prediction comes
        from the person's own grasps of the object."""
        hint = self.orientation
        return self.habit and hint is not None and hint.source == "own"

    def _stage(self) -> tuple[str | None, float | None]:
        """Phase II on the last ``test_window`` commands: from the arm-aware classifier when
        it is given and every step of the window is known, else from the primitives."""
        window = self.test_window
        steps = self._steps[-window:]
        if self.pose_stages is not None and all(s.after is not None for s in steps):
            found = self.pose_stages.classify_recent(self._steps, window=window)
            if found is not None:
                return found
        return self.stages.classify(self._observed[-window:])

    def observe(self, primitive: str, step: CommandStep | None = None) -> Intent:
        """The user gave ``primitive``: learn it, then say what comes next and where we are.

        ``step``: the command as the arm carried it out (its magnitude and the arm's pose
        before and after), for the arm-aware Phase II; None: the primitive alone.
        """
        was_predicted = self._pending is not None and (
            self.filter_on == "confident" or self._pending.command == primitive
        )
        self._predictor.observe(primitive)
        if self._own_predictor is not None:
            self._own_predictor.observe(primitive)
        self._observed.append(primitive)
        self._steps.append(step if step is not None else CommandStep(primitive))
        self._pending, table, pattern = self._predict()
        stage: str | None = None
        stage_probability: float | None = None
        if len(self._observed) >= self.test_window and (not self.filtered or was_predicted):
            stage, stage_probability = self._stage()
        pending = self._pending
        early = self.habit_move and len(self._observed) == HABIT_AFTER_COMMANDS
        approach = stage == "T" or early
        hint = self.orientation if approach else None
        counts = {} if pending is None else table.next_counts(pattern)
        intent = Intent(
            next_command=None if pending is None else pending.command,
            next_probability=None if pending is None else pending.probability,
            stage=stage,
            stage_probability=stage_probability,
            approach=approach,
            pitch_deg=None if hint is None else hint.pitch_deg,
            roll_deg=None if hint is None else hint.roll_deg,
            offset_xy_m=None if hint is None else hint.offset_xy_m,
            height_m=None if hint is None else hint.height_m,
            next_seen=0 if pending is None else counts.get(pending.command, 0),
            next_total=sum(counts.values()),
            habit_grasps=hint.grasps if early and hint is not None else 0,
        )
        _LOGGER.debug("observed %s -> %s", primitive, intent)
        return intent

    def learn(self, primitives: list[str]) -> bool:
        """Extend the table with a finished session; returns whether anything was added.

        ``observe`` learns every command as it comes, so the session observed since the last
        ``reset()`` is already in the table: while it has observed commands, ``learn`` adds
        nothing (even if ``primitives`` also holds commands the engine was not shown, such as
        refused ones — counting the session twice would be worse). Call it for a session the
        engine did not observe (a recorded one), e.g. right after ``reset()``.
        """
        primitives = list(primitives)
        if self._observed:
            if primitives != self._observed:
                _LOGGER.info(
                    "learn(): this session was learned command by command (%d commands); "
                    "the %d given are not added again",
                    len(self._observed),
                    len(primitives),
                )
            return False
        self._table.partial_fit(primitives)
        return True
