"""The paper's usability study (section IV-B) in simulation, and a third condition beyond it.

Simulated users of the three groups grasp objects 2..5 (after the comb, for practice) through
``build_assistant``'s ``Assistant`` on the PyBullet A255, in three conditions that differ only in
the learner setting:

- ``off`` — study 1: no learner;
- ``auto`` — study 2: the learner on, its tables built from the learner-off sessions of the
  *other* users (leave one user out), with the settings asked for (``personal`` by default:
  the user's own sessions in this condition so far as their own table; ``paper``: the same
  tables at the start of every session, as the paper did not update them between experiments,
  and the engine as the paper configured it), and an announced autonomous move to the target
  endpoint when T is detected, keeping the gripper's pitch as the paper's move did
  (``SessionConfig.paper_approach``);
- ``auto_orient`` — as ``auto``, but the move turns the gripper to the orientation
  :class:`~assistant.learning.orientation.OrientationPredictor` predicts from the other users'
  learner-off grasps of the object (and with ``personal``, the user's own grasps of it first,
  offered after their first command): the wrist turns to the predicted world roll (J1 + J5),
  then the approach ends at the predicted pitch and point, at the learned height (else 2.3 cm
  above it).

In both learner-on conditions the learner makes one approach per session (the dialogue's
``approaches_per_session``), as a person's ``run`` does. Each user grasps each object
``repetitions`` times, and the objects' poses vary per session (``assumptions``).

Every session is written as a log, and every figure comes from the logs (:func:`runs_of`, then
``usability_stats``), the same way for a folder of recorded sessions of people (``--sessions``).
Times come from ``assistant.study.timing`` (whose constants were fixed from cited sources before
any learner-on run). Several seeds of users; each seed is a new roster of fifteen users with new
habits.
"""

from __future__ import annotations

import logging
import tempfile
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from assistant.study.assumptions import DEFAULT, Assumptions
from assistant.study.experiments.runs import StudyResult, run_of

_LOGGER = logging.getLogger(__name__)

CONDITIONS: tuple[str, ...] = ("off", "auto", "auto_orient")
"""The study's conditions, in order: study 1, study 2, study 2 with orientation prediction."""
DEFAULT_SEEDS: tuple[int, ...] = (2010, 2011, 2012)
"""The rosters of simulated users the study runs by default."""
TRAIN_WINDOW = 3
"""Phase II's training window, the paper's choice (III-B)."""
LEARNER_SETTINGS: tuple[str, ...] = ("paper", "unfiltered", "confident", "personal", "arm-aware")
"""The engine configurations the study can run (``assistant.learning.intent.SETTINGS``)."""
# --- running the study --------------------------------------------------------------------------


def _tables(
    user: str, off_sessions: Sequence[Any], *, pose: bool = False
) -> tuple[Any, Any, Any, Any]:
    """Pattern table, stage classifiers (the paper's; the arm-aware one with ``pose``, else
    None) and orientation history from the *other* users' sessions.

    Raises:
        ValueError: no other user's session to learn from.
    """
    from assistant.learning import PatternTable, StageClassifier, labelled_of, sequences_of
    from assistant.learning.orientation import OrientationPredictor, grasp_poses
    from assistant.learning.pose_stages import PoseStageClassifier, steps_of

    others = [s for s in off_sessions if s.user != user]
    if not others:
        raise ValueError("the learner-on conditions need at least two users (use --users)")
    table = PatternTable().fit(sequences_of(others))
    labelled = labelled_of(others)
    stages = StageClassifier(train_window=TRAIN_WINDOW).fit(labelled)
    orient = OrientationPredictor().fit(grasp_poses(others))
    arm_aware = None
    if pose:
        steps = [(steps_of(s), st) for s, (_, st) in zip(others, labelled, strict=True)]
        arm_aware = PoseStageClassifier(train_window=TRAIN_WINDOW).fit(steps)
    return table, stages, orient, arm_aware


def _learner(
    condition: str,
    user: str,
    tables: tuple[Any, Any, Any],
    settings: str = "paper",
    own_folder: Path | None = None,
):
    """The per-session learner setting of a learner-on condition (a fresh engine per session).

    With settings that weigh the person (``SETTINGS[settings]["personal"]``), the engine also
    gets the user's own history: their sessions in this condition so far (``own_folder``), as
    their own table and, in ``auto_orient``, their own grasps of the object first (the early move
    of ``habit``). Otherwise every session starts from the same tables (the paper did not update
    them between experiments).
    """
    from assistant.learning import PatternTable, sequences_of
    from assistant.learning.intent import SETTINGS, IntentEngine
    from assistant.learning.orientation import OrientationPredictor, grasp_poses
    from assistant.sessions.store import load_session

    table, stages, orient, arm_aware = tables
    options = dict(SETTINGS[settings])
    if options.get("pose"):
        options["pose_stages"] = arm_aware
    personal = bool(options.get("personal"))
    base_grasps = list(orient.poses_) if personal else []

    def setting(object_name: str, repetition: int) -> dict[str, Any]:
        own: list[Any] = []
        if personal and own_folder is not None:
            own = [load_session(p) for p in sorted(own_folder.glob(f"{user}-*.jsonl"))]
        hint = None
        if condition == "auto_orient":
            fitted = (
                OrientationPredictor().fit([*base_grasps, *grasp_poses(own)]) if own else orient
            )
            hint = fitted.predict(user, object_name)
        if personal:
            options["own"] = PatternTable().fit(sequences_of(own)) if own else None
        engine = IntentEngine(
            table.copy(),
            stages,
            mode="offline",
            orientation=hint,
            **options,  # type: ignore[arg-type]
        )
        # Study 2 is the paper's move (the pitch kept); with orientation, the predicted pose.
        return {"learner": "offline", "intent": engine, "paper_approach": condition == "auto"}

    return setting


@dataclass(frozen=True, slots=True)
class _Task:
    """One participant of one seed in one condition (a unit of work for a process)."""

    seed: int
    condition: str
    user: str
    objects: tuple[str, ...]
    root: Path
    settings: str = "paper"
    repetitions: int = 1
    assumptions: Assumptions = DEFAULT

    def folder(self, condition: str | None = None) -> Path:
        return self.root / f"seed-{self.seed}" / (condition or self.condition)


def run_task(task: _Task) -> str:
    """Run one participant (practice, then the objects) and write their logs; returns the user.

    Learner-on tasks read the seed's learner-off logs, which must already be written.
    """
    from assistant.language.grammar import load_grammar
    from assistant.language.parser import CommandParser
    from assistant.robot.pybullet_arm import PyBulletArm
    from assistant.sessions.store import load_session_folder
    from assistant.study import corpus
    from assistant.study.users import Voice

    (participant,) = [p for p in corpus.roster(task.seed) if p.user == task.user]
    out = task.folder()
    learner = None
    if task.condition != "off":
        off = load_session_folder(task.folder("off"))
        from assistant.learning.intent import SETTINGS

        tables = _tables(task.user, off, pose=bool(SETTINGS[task.settings].get("pose")))
        learner = _learner(task.condition, task.user, tables, task.settings, own_folder=out)
    grammar = load_grammar()
    parser = CommandParser(grammar)
    out.mkdir(parents=True, exist_ok=True)
    a = task.assumptions
    with PyBulletArm(
        seed=task.seed, start_jitter_m=a.jitter_m, start_jitter_deg=a.jitter_deg
    ) as arm:
        corpus.run_participant(
            participant,
            task.seed,
            arm,
            Voice(grammar, parser),
            parser,
            out,
            objects=task.objects,
            backend="assistant",
            learner=learner,
            extra_start={
                "study_condition": task.condition,
                "study_seed": task.seed,
                "study_learner_settings": task.settings if task.condition != "off" else None,
                "study_assumptions": a.to_dict(),
            },
            repetitions=task.repetitions,
            placed_height_cap=a.placed_height_cap,
        )
    return task.user


@dataclass(frozen=True, slots=True)
class StudyPlan:
    """One study to run beside others in the same processes: its model and its conditions."""

    assumptions: Assumptions = DEFAULT
    conditions: Sequence[str] = CONDITIONS
    out: Path | None = None
    """Where its logs go (``<out>/seed-<seed>/<condition>/``); None: a temporary folder."""


def run_study(
    seeds: Iterable[int] = DEFAULT_SEEDS,
    *,
    users: Iterable[str] | None = None,
    objects: Sequence[str] | None = None,
    conditions: Sequence[str] = CONDITIONS,
    out: Path | None = None,
    jobs: int | None = None,
    announce: str | None = None,
    settings: str = "personal",
    repetitions: int = 1,
    assumptions: Assumptions = DEFAULT,
) -> StudyResult:
    """Run the simulated study: every seed's roster in every condition; figures from the logs.

    Every seed's learner-off sessions run first (the tables come from them), then its
    learner-on sessions; each participant is one task, so ``jobs`` processes share the work
    evenly. A session depends only on its seed, user, object and condition, so the logs are the
    same however many jobs there are, in whatever order.

    Args:
        seeds: one roster of simulated users per seed (``corpus.roster``).
        users: only these user ids of each roster (e.g. ``["u01", "u02", "u03"]``).
        objects: which of objects 2..5 (default all four).
        conditions: a subset of ``CONDITIONS``; ``off`` always runs (the tables come from it).
        out: where the logs go (``<out>/seed-<seed>/<condition>/uNN-object.jsonl``); default a
            temporary folder, removed afterwards.
        jobs: processes (default: the CPUs).
        announce: how the time model counts announcements (``timing.ANNOUNCEMENTS``), over the
            one ``assumptions`` say.
        settings: the engine's configuration: ``paper`` (Phase II reports a stage only after a
            command Phase I predicted right with p > 0.7, test window 2), ``unfiltered`` (a
            stage after every command, test window 3, p >= 0.7: a sensitivity check) or
            ``confident`` (the paper's, a stage after every command Phase I predicted with
            p > 0.7, right or wrong: the other reading of its filter), or ``personal`` (the
            person's own history first, and the early move to their own grasp of an object).
        repetitions: how many times each user grasps each object, in turn (a learner that
            weighs the person learns from the user's earlier ones).
        assumptions: the unmeasured parts of the model (``assistant.study.assumptions``): the
            time model's, the simulated user's reaction to the arm's own move, the objects'
            pose jitter.

    Raises:
        ValueError: an unknown condition, user or object, or fewer than two users with the
            learner on.
    """
    if announce is not None:
        assumptions = replace(assumptions, announce=announce)
    (result,) = run_studies(
        seeds,
        [StudyPlan(assumptions, conditions, out)],
        users=users,
        objects=objects,
        jobs=jobs,
        settings=settings,
        repetitions=repetitions,
    )
    return result


def run_studies(
    seeds: Iterable[int],
    plans: Sequence[StudyPlan],
    *,
    users: Iterable[str] | None = None,
    objects: Sequence[str] | None = None,
    jobs: int | None = None,
    settings: str = "personal",
    repetitions: int = 1,
) -> list[StudyResult]:
    """Run several studies of the same rosters side by side (``run_study``'s arguments), e.g.
    the registered model and the conservative one: one pool of processes, and each seed's
    learner-on sessions of a plan start as soon as its learner-off ones have ended."""
    import os

    from assistant.study import corpus
    from assistant.study.timing import ANNOUNCEMENTS

    seeds = list(seeds)
    for plan in plans:
        if plan.assumptions.announce not in ANNOUNCEMENTS:
            raise ValueError(
                f"expected announce in {ANNOUNCEMENTS}, actually: {plan.assumptions.announce!r}"
            )
        unknown = [c for c in plan.conditions if c not in CONDITIONS]
        if unknown:
            raise ValueError(f"expected conditions from {CONDITIONS}, actually: {unknown!r}")
    if repetitions < 1:
        raise ValueError(f"expected repetitions >= 1, actually: {repetitions!r}")
    if settings not in LEARNER_SETTINGS:
        raise ValueError(f"expected settings in {LEARNER_SETTINGS}, actually: {settings!r}")
    objects = tuple(objects or corpus.OBJECTS)
    wrong = [o for o in objects if o not in corpus.OBJECTS]
    if wrong:
        raise ValueError(f"expected objects from {corpus.OBJECTS}, actually: {wrong!r}")
    started = time.perf_counter()
    with tempfile.TemporaryDirectory() as scratch:
        roots = [
            Path(scratch) / f"plan-{i}" if plan.out is None else Path(plan.out)
            for i, plan in enumerate(plans)
        ]
        # (plan, seed) -> its learner-off tasks, then its learner-on tasks
        stages: dict[tuple[int, int], tuple[list[_Task], list[_Task]]] = {}
        for i, plan in enumerate(plans):
            on = [c for c in CONDITIONS if c in plan.conditions and c != "off"]
            for seed in seeds:
                chosen = _users(seed, users, need_two=bool(on))
                a = plan.assumptions
                stages[i, seed] = (
                    [_Task(seed, "off", u, objects, roots[i], "paper", repetitions, a)
                     for u in chosen],
                    [_Task(seed, c, u, objects, roots[i], settings, repetitions, a)
                     for c in on for u in chosen],
                )  # fmt: skip
        n_off = sum(len(off) for off, _ in stages.values())
        jobs = max(1, min(n_off, jobs or os.cpu_count() or 1))
        _run_tasks(stages, jobs)
        results = []
        for i, plan in enumerate(plans):
            results.append(_collect(roots[i], seeds, plan, started))
            results[-1].folder = None if plan.out is None else Path(plan.out).as_posix()
    _LOGGER.info("%d seeds, %d plans in %.1f s (%d jobs)", len(seeds), len(plans),
                 time.perf_counter() - started, jobs)  # fmt: skip
    return results


def _users(seed: int, users: Iterable[str] | None, *, need_two: bool) -> list[str]:
    """The users of ``seed``'s roster the study runs (all, or those asked for)."""
    from assistant.study import corpus

    roster = [p.user for p in corpus.roster(seed)]
    wanted = None if users is None else set(users)
    chosen = roster if wanted is None else [u for u in roster if u in wanted]
    if wanted is not None and len(chosen) < len(wanted):
        missing = sorted(wanted - set(roster))
        raise ValueError(f"no such simulated users {missing!r}; use u01..u15")
    if need_two and len(chosen) < 2:
        raise ValueError("the learner-on conditions need at least two users (use --users)")
    return chosen


def _run_tasks(stages: dict[Any, tuple[list[_Task], list[_Task]]], jobs: int) -> None:
    """Run every task; a group's learner-on tasks once all its learner-off tasks have ended."""
    if jobs == 1:
        for off, on in stages.values():
            for task in [*off, *on]:
                run_task(task)
        return
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    from multiprocessing import get_context

    with ProcessPoolExecutor(jobs, mp_context=get_context("spawn")) as pool:
        waiting = {key: {pool.submit(run_task, t) for t in off} for key, (off, _) in stages.items()}
        running = set().union(*waiting.values())
        while running:
            done, running = wait(running, return_when=FIRST_COMPLETED)
            for future in done:
                future.result()  # a failed task fails the study
            for key, futures in list(waiting.items()):
                if not futures & running:
                    del waiting[key]
                    running |= {pool.submit(run_task, t) for t in stages[key][1]}


def _collect(root: Path, seeds: Sequence[int], plan: StudyPlan, started: float) -> StudyResult:
    """A plan's runs, read from its logs, timed with its assumptions."""
    from assistant.sessions.store import load_session_folder

    result = StudyResult(seeds=list(seeds), assumptions=plan.assumptions)
    on = [c for c in CONDITIONS if c in plan.conditions and c != "off"]
    for seed in seeds:
        for condition in [c for c in ("off", *on) if c in plan.conditions]:
            folder = root / f"seed-{seed}" / condition
            sessions = load_session_folder(folder)
            result.sessions += sessions
            result.runs += [run_of(s, assumptions=plan.assumptions) for s in sessions]
    result.wall_s = time.perf_counter() - started
    return result
