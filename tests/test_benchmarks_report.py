"""docs/benchmarks.md is written from benchmarks/results/, figure by figure (issue 31)."""

from __future__ import annotations

import json

from benchmarks import report


def test_the_page_gives_each_areas_last_figures_and_says_which_have_none(tmp_path):
    figures = {"parse_median_ms": 0.0512}
    record = {"area": "parse", "when": "2026-12-22T00:00:00Z", "python": "3.11.7", "cpus": 2,
              "machine": "x86_64", "quick": True, "figures": figures}  # fmt: skip
    (tmp_path / "parse.json").write_text(json.dumps(record))
    page = report.render(tmp_path)
    assert "Run 2026-12-22T00:00:00Z (`--quick`), Python 3.11.7, 2 CPUs, x86_64." in page
    assert "| `parse_median_ms` | 0.0512 |" in page
    assert "No results yet: `python -m benchmarks study`." in page


def test_an_area_not_run_here_keeps_its_section_of_the_page_as_it_stands(tmp_path):
    earlier = "# Benchmarks\n\n## study: x\n\nRun 2026-01-01T00:00:00Z.\n\n| `study_n` | 7 |\n"
    record = {"area": "parse", "when": "2026-12-22T00:00:00Z", "figures": {"parse_median_ms": 1}}
    (tmp_path / "parse.json").write_text(json.dumps(record))
    page = report.render(tmp_path, previous=earlier)
    study = page[page.index("## study:") :]
    assert study.startswith("## study: the usability study")
    assert "Run 2026-01-01T00:00:00Z.\n\n| `study_n` | 7 |" in study
    assert "| `parse_median_ms` | 1 |" in page
    assert "No results yet: `python -m benchmarks learning`." in page
    assert report.render(tmp_path, previous=page) == page
