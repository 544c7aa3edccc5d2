"""``grasp-assistant learn``: evaluate the next-command predictors on a stream, or fit the models.

- ``learn evaluate [--json] --sequences FILE``: any command stream (one sequence per line,
  tokens separated by spaces), predicted online token by token (see
  ``assistant.learning.evaluate``): the paper's algorithm at t = 0.3..0.8, the frequency
  baseline, IPAM and the back-off predictor; ``--per-line`` learns each line on its own.
- ``learn fit [--sessions DIR] [--out DIR]``: the pattern table and the stage classifier from
  session logs, written as ``patterns.json`` and ``stages.json``, and beside them the stage
  classifier that knows the arm (``pose_stages.json``, ``assistant.learning.pose_stages``).
"""

from __future__ import annotations

import argparse
import json
import logging
from pathlib import Path

from assistant.errors import ConfigError, ModelMissing, SessionFormatError

_LOGGER = logging.getLogger(__name__)


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "learn", help="evaluate next-command predictors, or fit the learner's models"
    )
    sub = parser.add_subparsers(dest="learn_command", metavar="SUBCOMMAND", required=True)

    ev = sub.add_parser(
        "evaluate",
        help="predict each next token of a command stream, then learn it",
        description="Evaluate the predictors online on FILE: one sequence per line, tokens "
        "separated by spaces (any tokens, not only the twelve primitives): the paper's "
        "algorithm at t = 0.3..0.8, the frequency baseline, IPAM (Davison & Hirsh 1998) and "
        "the back-off predictor. By default one table is carried across the lines (each line "
        "a session of the same user or users); --per-line learns each line (a user) alone.",
    )
    ev.add_argument("--sequences", required=True, type=Path, metavar="FILE")
    ev.add_argument(
        "--per-line",
        action="store_true",
        help="learn each line (user) separately, starting empty; default: one table carried "
        "across all lines",
    )
    ev.add_argument("--json", action="store_true", help="one JSON object per line per predictor")
    ev.set_defaults(func=_evaluate)

    fit = sub.add_parser(
        "fit",
        help="build the pattern table and the stage classifier from sessions",
    )
    fit.add_argument(
        "--sessions",
        type=Path,
        action="append",
        default=None,
        metavar="DIR",
        help="session logs, searched recursively; repeat to fit several folders together (e.g. "
        "the seed corpus and ~/.local/share/grasp-assistant/sessions/you); default: the seed "
        "corpus, recordings/corpus/. A person's sessions are labelled with the stages the live "
        "engine recognised, or (learner off) with stages inferred by models/stages.json",
    )
    fit.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="DIR",
        help="where to write patterns.json, stages.json and pose_stages.json (default: models/)",
    )
    fit.add_argument(
        "--train-window",
        type=int,
        default=3,
        metavar="N",
        help="Phase II training window (default 3, the paper's recommendation)",
    )
    fit.add_argument(
        "--label",
        choices=("within", "last"),
        default="within",
        help="Phase II training windows: within (default, the paper's reading): only windows "
        "inside one stage; last: every window, labelled by its last command's stage",
    )
    fit.add_argument("--json", action="store_true", help="print what was written as JSON")
    fit.set_defaults(func=_fit)


def _evaluate(args: argparse.Namespace) -> int:
    from assistant.learning.evaluate import evaluate_all, read_sequences

    try:
        sequences = read_sequences(args.sequences)
    except FileNotFoundError as e:
        raise ConfigError(f"no such file: {str(args.sequences)!r}", key="--sequences") from e
    except IsADirectoryError as e:
        raise ConfigError(
            f"{str(args.sequences)!r} is a folder, not a file", key="--sequences"
        ) from e
    except UnicodeDecodeError as e:
        raise ConfigError(f"{str(args.sequences)!r} is not UTF-8 text", key="--sequences") from e
    if not sequences:
        raise ConfigError(f"{str(args.sequences)!r} holds no sequence", key="--sequences")
    scores = evaluate_all(sequences, per_line=args.per_line)
    if args.json:
        for score in scores:
            print(json.dumps(score.to_dict()))
        return 0
    n_tokens = scores[0].tokens
    print(
        f"{len(sequences)} sequences, {n_tokens} tokens, "
        f"{len({t for s in sequences for t in s})} distinct"
    )
    print(
        f"{'predictor':<10} {'t':>4} {'predictions':>11} {'correct':>8} {'net':>6} "
        f"{'top1':>6} {'top3':>6} {'us/token':>9}"
    )
    for s in scores:
        t = "-" if s.threshold is None else f"{s.threshold:.1f}"
        print(
            f"{s.predictor:<10} {t:>4} {s.predictions:>11} {s.correct:>8} {s.net:>6} "
            f"{s.top1:>6.3f} {s.top3:>6.3f} {s.us_per_token:>9.2f}"
        )
    return 0


def load_labelled_sessions(folder: Path | list[Path] | None):
    """Sessions from ``folder`` or folders (default the seed corpus); a clear error when there
    are none."""
    from assistant.paths import CORPUS_DIR
    from assistant.sessions.store import load_session_folder

    folders = [CORPUS_DIR] if folder is None else folder if isinstance(folder, list) else [folder]
    try:
        return [s for f in folders for s in load_session_folder(f)]
    except SessionFormatError as e:
        raise ConfigError(str(e), key="--sessions") from e


def _fit(args: argparse.Namespace) -> int:
    from assistant.learning.data import has_labels, infer_stages, labelled_of, sequences_of
    from assistant.learning.intent import PATTERNS_FILE, STAGES_FILE
    from assistant.learning.patterns import PatternTable
    from assistant.learning.pose_stages import POSE_STAGES_FILE, PoseStageClassifier, steps_of
    from assistant.learning.stages import StageClassifier
    from assistant.paths import MODELS_DIR

    sessions = load_labelled_sessions(args.sessions)
    out = MODELS_DIR if args.out is None else args.out
    table = PatternTable().fit(sequences_of(sessions))
    labelled = labelled_of(sessions)
    missing = sum(s is None for _, stages in labelled for s in stages)
    inferred = 0
    if missing:
        # Sessions run with the learner off carry no stage: label them as the live engine would.
        shared_path = MODELS_DIR / STAGES_FILE
        try:
            shared = StageClassifier.load(shared_path)
        except ModelMissing:
            shared = None
        if shared is not None:
            labelled = infer_stages(labelled, shared, shared.train_window)
            inferred = missing - sum(s is None for _, stages in labelled for s in stages)
    if not has_labels(labelled):
        raise ModelMissing(
            "the sessions carry no stage labels and there is no fitted models/stages.json to "
            "infer them; fit the seed corpus first ('grasp-assistant learn fit')"
        )
    label = args.label
    try:
        stages = StageClassifier(train_window=args.train_window, label=label).fit(labelled)
    except ValueError as e:
        if label == "last":
            raise ConfigError(str(e), key="--train-window") from e
        # A few short sessions may hold no window inside one stage: label windows by their
        # last command instead, rather than refuse to learn from them.
        label = "last"
        try:
            stages = StageClassifier(train_window=args.train_window, label=label).fit(labelled)
        except ValueError as again:
            raise ConfigError(str(again), key="--train-window") from again
    steps = [(steps_of(s), stages_of) for s, (_, stages_of) in zip(sessions, labelled, strict=True)]
    try:
        pose = PoseStageClassifier(train_window=args.train_window, label=label).fit(steps)
    except ValueError as e:
        raise ConfigError(str(e), key="--train-window") from e
    patterns_path = table.save(out / PATTERNS_FILE)
    stages_path = stages.save(out / STAGES_FILE)
    pose_path = pose.save(out / POSE_STAGES_FILE)
    summary = {
        "sessions": len(sessions),
        "commands": table.n_commands_,
        "patterns": table.n_patterns_,
        "patterns_by_length": table.length_histogram(),
        "stages": stages.classes_,
        "inferred_labels": inferred,
        "label": label,
        "patterns_file": str(patterns_path),
        "stages_file": str(stages_path),
        "pose_stages_file": str(pose_path),
    }
    if args.json:
        print(json.dumps(summary))
    else:
        print(
            f"{summary['sessions']} sessions, {summary['commands']} commands -> "
            f"{summary['patterns']} recurring patterns (length 2..12)"
        )
        if inferred:
            print(f"{inferred} commands had no stage label; inferred them with {MODELS_DIR}")
        if label != args.label:
            print(f"no window of {args.train_window} commands lies inside one stage in these "
                  "sessions; windows are labelled by their last command instead")  # fmt: skip
        print(f"wrote {patterns_path}")
        print(
            f"wrote {stages_path} (stages {', '.join(stages.classes_)}, "
            f"train window {args.train_window})"
        )
        print(f"wrote {pose_path} (stages from the commands, their magnitudes and the arm's pose)")
    return 0
