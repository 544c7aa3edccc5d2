"""Download, verify and unpack a Vosk model atomically: ``grasp-assistant models fetch NAME``.

The archive streams to a hidden partial file beside the destination while its SHA-256 is computed;
a short transfer, a checksum mismatch, a full disk or an archive that holds no Vosk model leaves
nothing behind but a clear error. Unpacking goes to a hidden folder on the same file system and is
renamed into place in one step, so ``models/vosk/<name>/`` is either complete or absent.
"""

from __future__ import annotations

import errno
import hashlib
import logging
import os
import shutil
import tarfile
import tempfile
import urllib.error
import urllib.request
import zipfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import BinaryIO

from assistant.errors import AssistantError
from assistant.speech.engines import VOSK_DIR
from assistant.speech.vosk import is_vosk_model

_LOGGER = logging.getLogger(__name__)

CHUNK_BYTES = 64 * 1024
TIMEOUT_S = 30.0
"""Seconds a stalled connection may stay silent before the download fails."""


class FetchError(AssistantError):
    """A model download that failed (network, checksum, disk, or not a model)."""


@dataclass(frozen=True, slots=True)
class KnownModel:
    """A model ``models fetch`` knows by name."""

    name: str
    url: str
    sha256: str | None
    size_mb: float
    """Approximate download size, for the message before it starts."""
    language: str


KNOWN_MODELS: dict[str, KnownModel] = {
    "vosk-small-en-us": KnownModel(
        name="vosk-small-en-us",
        url="https://alphacephei.com/vosk/models/vosk-model-small-en-us-0.15.zip",
        sha256="30f26242c4eb449f948e42cb302dd7a686cb29a3423a8367f99ff41780942498",
        size_mb=40.0,
        language="en-us",
    ),
}
"""The small US-English model (Apache 2.0); the checksum is the published archive's."""

Progress = Callable[[int, int | None], None]
"""``progress(bytes_done, bytes_total_or_None)``, called after each chunk."""


def fetch_model(
    name: str,
    *,
    url: str | None = None,
    sha256: str | None = None,
    dest: Path = VOSK_DIR,
    progress: Progress | None = None,
    timeout_s: float = TIMEOUT_S,
    opener: Callable[[Path], BinaryIO] | None = None,
) -> Path:
    """Download model ``name`` into ``dest/name`` and return that folder.

    Args:
        name: a key of ``KNOWN_MODELS``, or any folder name when ``url`` is given.
        url: where to download from (overrides the known URL).
        sha256: expected hex digest (overrides the known one; None with an unknown URL skips it).
        dest: the models folder (``models/vosk``).
        progress: called as bytes arrive.
        timeout_s: socket timeout.
        opener: opens the partial file for writing (tests inject a failing one for "disk full").

    Raises:
        FetchError: unknown name, already installed, network failure, short transfer, checksum
            mismatch, no space, or an archive without a Vosk model. Nothing is left behind.
    """
    known = KNOWN_MODELS.get(name)
    if known is None and url is None:
        raise FetchError(f"unknown model {name!r}; known: {sorted(KNOWN_MODELS)} (or give --url)")
    if not name or "/" in name or name.startswith("."):
        raise FetchError(f"{name!r} is not a usable folder name")
    url = url or known.url  # type: ignore[union-attr]
    if sha256 is None and known is not None and url == known.url:
        sha256 = known.sha256
    target = dest / name
    if target.exists():
        raise FetchError(f"{str(target)!r} already exists; remove it first to fetch again")
    dest.mkdir(parents=True, exist_ok=True)
    suffix = ".tar.gz" if url.endswith((".tar.gz", ".tgz")) else ".zip"
    fd, partial_name = tempfile.mkstemp(prefix=f".partial-{name}-", suffix=suffix, dir=dest)
    os.close(fd)
    partial = Path(partial_name)
    try:
        digest = _download(url, partial, progress, timeout_s, opener or (lambda p: open(p, "wb")))  # noqa: SIM115
        if sha256 is not None and digest != sha256.lower():
            raise FetchError(
                f"checksum mismatch for {url}: expected sha256 {sha256.lower()}, got {digest}; "
                "the download is corrupt or not the expected file (nothing was installed)"
            )
        _unpack(partial, target)
    finally:
        partial.unlink(missing_ok=True)
    _LOGGER.info("installed %s from %s", target, url)
    return target


def _download(
    url: str,
    partial: Path,
    progress: Progress | None,
    timeout_s: float,
    opener: Callable[[Path], BinaryIO],
) -> str:
    sha = hashlib.sha256()
    done = 0
    try:
        with urllib.request.urlopen(url, timeout=timeout_s) as response:
            length = response.headers.get("Content-Length")
            total = int(length) if length and length.isdigit() else None
            with opener(partial) as out:
                while True:
                    chunk = response.read(CHUNK_BYTES)
                    if not chunk:
                        break
                    out.write(chunk)
                    sha.update(chunk)
                    done += len(chunk)
                    if progress is not None:
                        progress(done, total)
    except OSError as e:
        if getattr(e, "errno", None) == errno.ENOSPC:
            raise FetchError(
                f"no space left on the device holding {str(partial.parent)!r} after {done} bytes; "
                "free some space and fetch again"
            ) from e
        if isinstance(e, urllib.error.HTTPError):
            raise FetchError(f"the server refused {url}: HTTP {e.code} {e.reason}") from e
        if isinstance(e, urllib.error.URLError):
            raise FetchError(f"cannot reach {url}: {e.reason} (no internet here?)") from e
        raise FetchError(f"the download of {url} broke off after {done} bytes: {e}") from e
    except Exception as e:  # http.client.IncompleteRead is not an OSError
        raise FetchError(f"the download of {url} broke off after {done} bytes: {e}") from e
    if total is not None and done != total:
        raise FetchError(f"the download of {url} broke off: {done} of {total} bytes arrived")
    return sha.hexdigest()


def _unpack(archive: Path, target: Path) -> None:
    """Extract ``archive`` beside ``target`` and rename the model folder into place."""
    work = Path(tempfile.mkdtemp(prefix=f".unpack-{target.name}-", dir=target.parent))
    try:
        try:
            if zipfile.is_zipfile(archive):
                with zipfile.ZipFile(archive) as z:
                    bad = z.testzip()
                    if bad is not None:
                        raise FetchError(f"the archive is corrupt (member {bad!r} fails its CRC)")
                    for member in z.namelist():
                        _check_member(member)
                    z.extractall(work)
            elif tarfile.is_tarfile(archive):
                with tarfile.open(archive) as t:
                    t.extractall(work, filter="data")
            else:
                raise FetchError("the download is neither a zip nor a tar archive")
        except (zipfile.BadZipFile, tarfile.TarError, EOFError) as e:
            raise FetchError(f"the archive is corrupt: {e}") from e
        except OSError as e:
            if e.errno == errno.ENOSPC:
                raise FetchError("no space left on the device while unpacking the model") from e
            raise
        root = _model_root(work)
        if root is None:
            raise FetchError(
                "the archive holds no Vosk model (no am/final.mdl with a conf/ beside it)"
            )
        os.replace(root, target)
    finally:
        shutil.rmtree(work, ignore_errors=True)


def _check_member(member: str) -> None:
    parts = Path(member).parts
    if member.startswith(("/", "\\")) or ".." in parts:
        raise FetchError(f"the archive has an unsafe path {member!r}; refused")


def _model_root(work: Path) -> Path | None:
    if is_vosk_model(work):
        # The archive's files sit at its top level: move them under one folder first.
        inner = work / ".model"
        inner.mkdir()
        for p in list(work.iterdir()):
            if p != inner:
                p.rename(inner / p.name)
        return inner
    for p in sorted(work.iterdir()):
        if is_vosk_model(p):
            return p
    return None


def list_models(dest: Path = VOSK_DIR) -> list[tuple[str, str]]:
    """(name, status) for every known model and every model folder installed under ``dest``."""
    rows = []
    for name, known in KNOWN_MODELS.items():
        installed = is_vosk_model(dest / name)
        rows.append(
            (
                name,
                "installed"
                if installed
                else f"not installed (~{known.size_mb:.0f} MB, {known.language})",
            )
        )
    if dest.is_dir():
        for p in sorted(dest.iterdir()):
            if p.name not in KNOWN_MODELS and not p.name.startswith(".") and is_vosk_model(p):
                rows.append((p.name, "installed"))
    return rows
