#!/usr/bin/env bash
# Install Grasp Assistant into ./.venv on a fresh machine: the system libraries first (apt), then
# the Python package and its dependencies (pip, from wheels). Safe to run again: it only installs
# what is missing.
#
#   bash scripts/install.sh          # to run the assistant
#   bash scripts/install.sh --dev    # also the test tools, the fixture-making tools and the
#                                    # Whisper engine (the tests run it)
#   bash scripts/install.sh --whisper  # the assistant and the Whisper engine
set -euo pipefail
cd "$(dirname "$0")/.."

dev=0
whisper=0
[ "${1:-}" = "--dev" ] && dev=1 && whisper=1
[ "${1:-}" = "--whisper" ] && whisper=1

# System packages: PortAudio for the microphone (sounddevice) and espeak-ng for the spoken
# replies (run --voice-out); for --dev, flite,
# festival (with two US English voices) and sox, which scripts/make_fixtures.py uses to
# synthesise the test recordings, and pocketsphinx-testdata, whose recordings of people it adds;
# and recorded noise for the tests and `benchmarks realnoise`: a keyboard's key presses
# (bucklespring-data) and people talking (fillets-ng-data-nl).
apt_packages="libportaudio2 espeak-ng"
[ "$dev" = 1 ] && apt_packages="$apt_packages sox flite festival festvox-kallpc16k festvox-kdlpc16k festvox-us-slt-hts pocketsphinx-testdata bucklespring-data fillets-ng-data-nl"
if command -v apt-get >/dev/null 2>&1 && command -v dpkg >/dev/null 2>&1; then
  missing=""
  for pkg in $apt_packages; do
    dpkg -s "$pkg" >/dev/null 2>&1 || missing="$missing $pkg"
  done
  if [ -n "$missing" ]; then
    sudo=""
    [ "$(id -u)" -ne 0 ] && sudo="sudo"
    echo "install.sh: installing system packages:$missing" >&2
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

[ -x .venv/bin/python ] || "$python" -m venv .venv
extra=""
[ "$whisper" = 1 ] && extra="[whisper]"
[ "$dev" = 1 ] && extra="[dev,whisper]"
log=$(mktemp)
if ! .venv/bin/python -m pip install --quiet --disable-pip-version-check -e ".$extra" >"$log" 2>&1; then
  grep -v -e "^WARNING: Location" "$log" >&2 || true
  echo "install.sh: pip install failed (see above)" >&2
  exit 1
fi
rm -f "$log"
