"""``grasp-assistant corpus generate|stats``: make the seed corpus, and describe any corpus.

``generate`` runs the simulated users on the simulated arm and writes one session log per (user,
object) plus ``manifest.json``; ``stats`` prints the figures of a folder of sessions beside the
paper's (``--json`` for one machine-readable object).
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from typing import Any

from assistant import arguments, paths

_LOGGER = logging.getLogger(__name__)


def register(subparsers: Any) -> None:
    """Add ``corpus`` with its ``generate`` and ``stats`` sub-commands."""
    corpus = subparsers.add_parser(
        "corpus",
        help="generate the simulated seed corpus, or show a corpus' statistics",
        description="generate: simulated users grasp objects 2..5 on the simulated arm and "
        "write one session log per (user, object) plus manifest.json. stats: the figures of a "
        "folder of sessions beside the paper's.",
    )
    sub = corpus.add_subparsers(dest="corpus_command", metavar="ACTION")
    corpus.set_defaults(func=lambda args: _no_action(corpus))

    gen = sub.add_parser(
        "generate",
        help="simulate 15 users grasping objects 2..5 and write their sessions",
        description="Simulated users (5 beginner, 5 intermediate, 5 advanced) grasp the comb "
        "(practice, not written), then the spoon, tweezers, key and clip on the simulated arm; "
        "one session log per (user, object) and a manifest.json. The same seed gives the same "
        "bytes.",
    )
    gen.add_argument("--seed", type=arguments.seed, default=None, help="corpus seed (default 2010)")
    gen.add_argument(
        "--out",
        default=str(paths.CORPUS_DIR),
        help="output folder (default recordings/corpus)",
    )
    gen.add_argument(
        "--users",
        default=None,
        help="only these users, comma-separated (e.g. u01,u02); default all fifteen",
    )
    gen.add_argument(
        "--objects",
        default=None,
        help="only these objects, comma-separated, from spoon,tweezers,key,clip",
    )
    gen.add_argument(
        "--backend",
        choices=("auto", "assistant", "direct"),
        default="auto",
        help="assistant: through the real dialogue (default when available); direct: fallback",
    )
    gen.add_argument("--force", action="store_true", help="replace a corpus already in --out")
    gen.add_argument("--json", action="store_true", help="print the manifest's counts as JSON")
    gen.set_defaults(func=_generate)

    stats = sub.add_parser(
        "stats",
        help="figures of a folder of sessions beside the paper's",
        description="Sessions, commands per group and object, stage shares and recurring "
        "patterns (length 2..12, occurring at least twice) of a folder of session logs.",
    )
    stats.add_argument(
        "folder",
        nargs="?",
        default=str(paths.CORPUS_DIR),
        metavar="DIR",
        help="folder of session logs (default recordings/corpus)",
    )
    stats.add_argument("--json", action="store_true", help="print one JSON object")
    stats.set_defaults(func=_stats)


def _no_action(parser: argparse.ArgumentParser) -> int:
    parser.print_help()
    return 2


def _split(value: str | None) -> list[str] | None:
    if value is None:
        return None
    return [v.strip() for v in value.split(",") if v.strip()]


def _generate(args: argparse.Namespace) -> int:
    from pathlib import Path

    from assistant.study.corpus import DEFAULT_SEED, OBJECTS, generate_corpus

    seed = DEFAULT_SEED if args.seed is None else args.seed
    objects = _split(args.objects) or list(OBJECTS)
    unknown = [o for o in objects if o not in OBJECTS]
    if unknown:
        print(
            f"grasp-assistant corpus generate: unknown objects {unknown!r}; "
            f"choose from {','.join(OBJECTS)}",
            file=sys.stderr,
        )
        return 2
    out = Path(args.out)
    command = f"grasp-assistant corpus generate --seed {seed} --out {_shown(out)}"
    result = generate_corpus(
        seed,
        out,
        users=_split(args.users),
        objects=objects,
        backend=args.backend,
        force=args.force,
        created_with=command,
    )
    manifest = result.manifest
    if args.json:
        figures = {
            **manifest["counts"],
            "mean_commands_per_group": manifest["mean_commands_per_group"],
            "mean_commands_per_object": manifest["mean_commands_per_object"],
            "wall_s": round(result.wall_s, 2),
        }
        print(json.dumps(figures))
        return 0
    counts = manifest["counts"]
    means = manifest["mean_commands_per_group"]
    print(
        f"wrote {counts['sessions']} sessions ({counts['commands']} commands, "
        f"{counts['grasped']} grasped, {counts['gave_up']} gave up) to {_shown(out)} "
        f"in {result.wall_s:.1f} s"
    )
    print(
        "mean commands per object: "
        + ", ".join(f"{g} {v if v is not None else '-'}" for g, v in means.items())
    )
    return 0


def _shown(path: Any) -> str:
    """A path relative to the repository when inside it (stable in the manifest)."""
    from pathlib import Path

    resolved = Path(path).resolve()
    try:
        return resolved.relative_to(paths.REPO_ROOT).as_posix()
    except ValueError:
        return Path(path).as_posix()


def _stats(args: argparse.Namespace) -> int:
    from assistant.study.stats import corpus_stats

    stats = corpus_stats(args.folder)
    stats.folder = _shown(args.folder)
    if args.json:
        print(json.dumps(stats.to_dict()))
        return 0
    _render(stats)
    return 0


def _render(stats: Any) -> None:
    """Print the figures as rich tables (plain text when stdout is not a terminal)."""
    from rich.console import Console
    from rich.table import Table

    from assistant.study.stats import PAPER_FIGURES

    console = Console(highlight=False)
    kind = {True: "simulated", False: "recorded", None: "mixed"}[stats.simulated]
    head = Table(title=f"Corpus {stats.folder} ({kind})", title_justify="left")
    head.add_column("figure")
    head.add_column("this corpus", justify="right")
    head.add_column("paper", justify="right")
    paper_means = PAPER_FIGURES["mean_commands_per_group"]
    rows = [
        ("users", stats.users, PAPER_FIGURES["users"]),
        ("sessions", stats.sessions, PAPER_FIGURES["sessions"]),
        ("commands", stats.commands, PAPER_FIGURES["commands"]),
        ("  refused by the arm", stats.refused, "-"),
        ("sessions ending in a grasp", stats.grasped, "-"),
        ("sessions given up", stats.gave_up, "-"),
        ("recurring patterns (2..12)", stats.patterns, PAPER_FIGURES["patterns"]),
        ("  of length 12", stats.patterns_by_length.get(12, 0), 3),
    ]
    for group, paper in paper_means.items():
        mean = stats.mean_commands_per_group.get(group)
        sd = stats.sd_commands_per_group.get(group)
        shown = "-" if mean is None else f"{mean:.1f}" + ("" if sd is None else f" ± {sd:.1f}")
        rows.append((f"commands per object, {group}", shown, f"~{paper}"))
    for name, ours, paper in rows:
        head.add_row(name, str(ours), str(paper))
    console.print(head)

    objects = list(stats.mean_commands_per_object)
    grid = Table(title="Mean commands per session, group x object", title_justify="left")
    grid.add_column("group")
    for o in objects:
        grid.add_column(o, justify="right")
    grid.add_column("all", justify="right")
    for group, per_object in stats.commands_per_group_object.items():
        mean = stats.mean_commands_per_group.get(group)
        grid.add_row(
            group,
            *(_fmt(per_object.get(o)) for o in objects),
            _fmt(mean),
        )
    grid.add_row("all", *(_fmt(stats.mean_commands_per_object[o]) for o in objects), "")
    console.print(grid)

    shares = Table(title="Stage shares and pattern lengths", title_justify="left")
    shares.add_column("stage")
    shares.add_column("share", justify="right")
    shares.add_column("length", justify="right")
    shares.add_column("patterns", justify="right")
    names = {"R": "R orient", "T": "T approach", "G": "G grasp", "M": "M mixed"}
    stage_rows = [(names[k], f"{v:.1%}") for k, v in stats.stage_share.items()]
    if stats.unlabelled:
        stage_rows.append(("unlabelled", str(stats.unlabelled)))
    length_rows = [(str(k), str(v)) for k, v in sorted(stats.patterns_by_length.items())]
    for i in range(max(len(stage_rows), len(length_rows))):
        left = stage_rows[i] if i < len(stage_rows) else ("", "")
        right = length_rows[i] if i < len(length_rows) else ("", "")
        shares.add_row(*left, *right)
    console.print(shares)


def _fmt(value: float | None) -> str:
    return "-" if value is None else f"{value:.1f}"
