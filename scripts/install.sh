#!/usr/bin/env bash
# Install Grasp Assistant into ./.venv on a fresh machine: the system libraries first (apt), then
# the Python package and its dependencies (pip, from wheels). Safe to run again: it only installs
# what is missing.
#
#   bash scripts/install.sh          # to run the assistant
#   bash scripts/install.sh --dev    # also the test tools and the fixture-making tools
set -euo pipefail
cd "$(dirname "$0")/.."

dev=0
[ "${1:-}" = "--dev" ] && dev=1

# System packages: PortAudio for the microphone (sounddevice) and espeak-ng for the spoken
# replies (run --voice-out); for --dev, flite,
# festival (with two US English voices) and sox, which scripts/make_fixtures.py uses to
# synthesise the test recordings, and pocketsphinx-testdata, whose recordings of people it adds;
# and recorded noise for the tests and `benchmarks realnoise`: a keyboard's key presses
# (bucklespring-data) and people talking (fillets-ng-data, fillets-ng-data-nl); and, for
# `benchmarks speech`, people naming things in 25 languages (ktuberling-data).
apt_packages="libportaudio2 espeak-ng"
[ "$dev" = 1 ] && apt_packages="$apt_packages sox flite festival festvox-kallpc16k festvox-kdlpc16k festvox-us-slt-hts pocketsphinx-testdata bucklespring-data fillets-ng-data fillets-ng-data-nl ktuberling-data"
if command -v apt-get >/dev/null 2>&1 && command -v dpkg >/dev/null 2>&1; then
  missing=""
  for pkg in $apt_packages; do
    dpkg -s "$pkg" >/dev/null 2>&1 || missing="$missing $pkg"
  done
  if [ -n "$missing" ]; then
    sudo=""
    [ "$(id -u)" -ne 0 ] && sudo="sudo"
    echo "install.sh: installing system packages:$missing (apt; this can take a minute)" >&2
    $sudo apt-get update -q >/dev/null
    $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q $missing >/dev/null
  fi
else
  echo "install.sh: no apt-get here; install PortAudio yourself for the microphone ($apt_packages)" >&2
fi

# Python 3.11 exactly (the wheels of pybullet and pocketsphinx are built for it).
python=""
for candidate in python3.11 python3 python; do
  if command -v "$candidate" >/dev/null 2>&1 &&
    "$candidate" -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))' 2>/dev/null; then
    python="$candidate"
    break
  fi
done
if [ -z "$python" ]; then
  echo "install.sh: Python 3.11 is needed (python3.11 not found)" >&2
  exit 1
fi

if [ ! -x .venv/bin/python ]; then
  echo "install.sh: creating the virtual environment .venv" >&2
  "$python" -m venv .venv
fi
extra=""
[ "$dev" = 1 ] && extra="[dev]"
log=$(mktemp)
# pip is quiet for about a minute on a fresh machine: say so, and show that it is still working.
echo "install.sh: installing Grasp Assistant and its Python packages into .venv (about a minute the first time)" >&2
start=$SECONDS
# The exact versions CI tested (constraints.txt, written by scripts/lock.sh), not whatever the
# ranges of pyproject.toml admit on the day: the same install on every machine.
.venv/bin/python -m pip install --quiet --disable-pip-version-check -c constraints.txt \
  -e ".$extra" >"$log" 2>&1 &
pip_pid=$!
while kill -0 "$pip_pid" 2>/dev/null; do
  sleep 1
  elapsed=$((SECONDS - start))
  if [ $((elapsed % 15)) -eq 0 ] && kill -0 "$pip_pid" 2>/dev/null; then
    echo "install.sh: still installing (${elapsed} s)" >&2
  fi
done
if ! wait "$pip_pid"; then
  grep -v -e "^WARNING: Location" "$log" >&2 || true
  echo "install.sh: pip install failed (see above)" >&2
  exit 1
fi
rm -f "$log"
echo "install.sh: done in $((SECONDS - start)) s; start a session with .venv/bin/grasp-assistant run" >&2
