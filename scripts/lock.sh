#!/usr/bin/env bash
# Upgrade the pinned versions on purpose: install the ranges of pyproject.toml (with the test
# tools) into a fresh throw-away environment and write what pip chose to constraints.txt, which
# scripts/install.sh installs exactly. Run the whole test suite before committing the new file.
#
#   bash scripts/lock.sh
set -euo pipefail
cd "$(dirname "$0")/.."
python=python3.11
command -v "$python" >/dev/null 2>&1 || python=python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$python" -m venv "$tmp/venv"
"$tmp/venv/bin/python" -m pip install --quiet --disable-pip-version-check -e ".[dev]"
{
  echo "# Exact versions of every Python package Grasp Assistant installs, as CI tested them."
  echo "# Written by scripts/lock.sh from the ranges in pyproject.toml; scripts/install.sh installs"
  echo "# these (pip -c). Upgrade on purpose: run scripts/lock.sh, then the whole test suite."
  "$tmp/venv/bin/python" -m pip freeze --exclude-editable --disable-pip-version-check
} >constraints.txt
echo "lock.sh: wrote constraints.txt ($(grep -vc '^#' constraints.txt) packages)" >&2
