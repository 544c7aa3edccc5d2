"""Write ``docs/benchmarks.md`` from ``benchmarks/results/``: each area's figures of its last run.

    .venv/bin/python -m benchmarks.report [--out docs/benchmarks.md]

The page is written, not edited: each area's figures as its last run printed them, with when,
on what machine and whether it was a ``--quick`` run, so a figure quoted anywhere can be traced
to one run. ``benchmarks/results/`` is not committed, so an area this machine has not run keeps
its section of the page as it stands (a fresh clone that runs one area rewrites only that one).
Nothing here measures; ``python -m benchmarks [AREA]`` does.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"
DOC = HERE.parent / "docs" / "benchmarks.md"

AREAS: dict[str, str] = {
    "parse": "the command parser, per utterance",
    "robot": "the simulated arm against the wall clock",
    "startup": "launch to the first prompt",
    "tui": "the full-screen app: command to motion, stop to halt, frames, idle CPU",
    "speech": "speech on real people first, then synthetic voices; the CPU code paths",
    "voice": "one person's voice learnt from their own takes, and other people beside it",
    "denoise": "RNNoise before PocketSphinx",
    "realnoise": "recorded noise under people's commands",
    "corpus": "the simulated seed corpus",
    "learning": "the next-command predictors and the experiments' cost",
    "study": "the usability study with its conservative run",
}
"""What each area measures, in the order the page gives them."""


def _shown(value: object) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value).replace("|", "\\|")


def _sections(page: str) -> dict[str, str]:
    """Each area's section of a page this module wrote, by area, below its heading."""
    sections: dict[str, list[str]] = {}
    area = ""
    for line in page.splitlines():
        if line.startswith("## "):
            area = line[3:].split(":", 1)[0]
            sections[area] = []
        elif area:
            sections[area].append(line)
    return {area: "\n".join(body).strip("\n") for area, body in sections.items()}


def render(results: Path = RESULTS, previous: str = "") -> str:
    """The page's Markdown from the results folder.

    An area without results keeps its section of ``previous`` (the page as it stands), or is
    said to have none.
    """
    kept = _sections(previous)
    lines = [
        "# Benchmarks",
        "",
        "Written by `python -m benchmarks.report` from `benchmarks/results/` (the last run of each",
        "area); regenerate it after `python -m benchmarks [AREA]`. Targets are in each area's",
        "module docstring (`benchmarks/bench_<area>.py`) and in the issues.",
        "",
    ]
    for area, what in AREAS.items():
        lines += [f"## {area}: {what}", ""]
        path = results / f"{area}.json"
        if not path.exists() and area in kept:
            lines += [*kept[area].splitlines(), ""]
            continue
        if not path.exists():
            lines += [f"No results yet: `python -m benchmarks {area}`.", ""]
            continue
        record = json.loads(path.read_text())
        quick = " (`--quick`)" if record.get("quick") else ""
        lines += [
            f"Run {record.get('when')}{quick}, Python {record.get('python')}, "
            f"{record.get('cpus')} CPUs, {record.get('machine')}.",
            "",
            "| figure | value |",
            "|---|---|",
        ]
        lines += [f"| `{k}` | {_shown(v)} |" for k, v in record.get("figures", {}).items()]
        lines.append("")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.report", description=__doc__)
    parser.add_argument("--out", type=Path, default=DOC)
    args = parser.parse_args(argv)
    previous = args.out.read_text(encoding="utf-8") if args.out.exists() else ""
    args.out.write_text(render(previous=previous), encoding="utf-8")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
