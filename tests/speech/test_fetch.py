"""The model downloader against a local HTTP server on loopback: good, broken, bad, full disk."""

from __future__ import annotations

import errno
import hashlib
import http.server
import io
import threading
import zipfile
from pathlib import Path

import pytest

from assistant.speech.fetch import FetchError, fetch_model, list_models
from assistant.speech.vosk import is_vosk_model


def _model_zip(top: str = "vosk-model-tiny-0.1") -> bytes:
    """A zip laid out like a Vosk model archive (a top folder holding am/, conf/, graph/)."""
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr(f"{top}/am/final.mdl", b"\0" * 5000)
        z.writestr(f"{top}/conf/model.conf", "--sample-frequency=16000\n")
        z.writestr(f"{top}/graph/phones.txt", "SIL 1\n")
        z.writestr(f"{top}/README", "tiny test model\n")
    return buf.getvalue()


GOOD = _model_zip()


class _Handler(http.server.BaseHTTPRequestHandler):
    def log_message(self, *args: object) -> None:  # keep the test output clean
        pass

    def do_GET(self) -> None:
        if self.path == "/good.zip":
            self._send(GOOD)
        elif self.path == "/broken.zip":  # promises the whole archive, sends a third, hangs up
            self.send_response(200)
            self.send_header("Content-Length", str(len(GOOD)))
            self.end_headers()
            self.wfile.write(GOOD[: len(GOOD) // 3])
            self.wfile.flush()
            self.close_connection = True
        elif self.path == "/notzip.zip":
            self._send(b"<html>not found, but served with 200</html>")
        elif self.path == "/nomodel.zip":
            buf = io.BytesIO()
            with zipfile.ZipFile(buf, "w") as z:
                z.writestr("readme.txt", "no model here")
            self._send(buf.getvalue())
        elif self.path == "/evil.zip":
            buf = io.BytesIO()
            with zipfile.ZipFile(buf, "w") as z:
                z.writestr("../../escape.txt", "gotcha")
            self._send(buf.getvalue())
        else:
            self.send_error(404)

    def _send(self, body: bytes) -> None:
        self.send_response(200)
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        self.wfile.write(body)


@pytest.fixture(scope="module")
def server():
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), _Handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}"
    httpd.shutdown()
    httpd.server_close()


def _leftovers(dest: Path) -> list[str]:
    return sorted(p.name for p in dest.iterdir()) if dest.exists() else []


def test_a_good_archive_is_verified_and_installed(server, tmp_path):
    seen: list[tuple[int, int | None]] = []
    sha = hashlib.sha256(GOOD).hexdigest()
    path = fetch_model("tiny", url=f"{server}/good.zip", sha256=sha, dest=tmp_path,
                       progress=lambda done, total: seen.append((done, total)))  # fmt: skip
    assert path == tmp_path / "tiny"
    assert is_vosk_model(path)
    assert (path / "README").read_text() == "tiny test model\n"
    assert seen[-1] == (len(GOOD), len(GOOD))
    assert _leftovers(tmp_path) == ["tiny"], "no partial or unpack folder left behind"
    assert ("tiny", "installed") in list_models(tmp_path)
    with pytest.raises(FetchError, match="already exists"):
        fetch_model("tiny", url=f"{server}/good.zip", dest=tmp_path)


def test_a_broken_transfer_leaves_nothing(server, tmp_path):
    with pytest.raises(FetchError, match="broke off"):
        fetch_model("tiny", url=f"{server}/broken.zip", dest=tmp_path, timeout_s=5)
    assert _leftovers(tmp_path) == []


def test_a_bad_checksum_leaves_nothing(server, tmp_path):
    with pytest.raises(FetchError, match="checksum mismatch"):
        fetch_model("tiny", url=f"{server}/good.zip", sha256="0" * 64, dest=tmp_path)
    assert _leftovers(tmp_path) == []


def test_no_space_left_leaves_nothing(server, tmp_path):
    """A destination whose writes fail with ENOSPC after 100 bytes, as a full disk does."""

    class FullDisk(io.FileIO):
        written = 0

        def write(self, data) -> int:  # type: ignore[override]
            if FullDisk.written + len(data) > 100:
                raise OSError(errno.ENOSPC, "No space left on device")
            FullDisk.written += len(data)
            return super().write(data)

    with pytest.raises(FetchError, match="no space left"):
        fetch_model("tiny", url=f"{server}/good.zip", dest=tmp_path,
                    opener=lambda p: FullDisk(p, "wb"))  # fmt: skip
    assert _leftovers(tmp_path) == []


@pytest.mark.parametrize(
    ("url", "match"),
    [("/notzip.zip", "neither a zip nor a tar"), ("/nomodel.zip", "holds no Vosk model"),
     ("/evil.zip", "unsafe path"), ("/missing.zip", "HTTP 404")],
)  # fmt: skip
def test_archives_that_are_not_models(server, tmp_path, url, match):
    with pytest.raises(FetchError, match=match):
        fetch_model("tiny", url=f"{server}{url}", dest=tmp_path)
    assert _leftovers(tmp_path) == []
    assert not (tmp_path.parent / "escape.txt").exists()


def test_unknown_name_and_unreachable_host(tmp_path):
    with pytest.raises(FetchError, match="unknown model 'whisper'"):
        fetch_model("whisper", dest=tmp_path)
    # Port 9 on loopback (discard) is closed here: a refused connection, reported plainly.
    with pytest.raises(FetchError, match=r"cannot reach|broke off"):
        fetch_model("tiny", url="http://127.0.0.1:9/x.zip", dest=tmp_path, timeout_s=2)


def test_the_known_english_model_has_a_pinned_checksum():
    from assistant.speech.fetch import KNOWN_MODELS

    known = KNOWN_MODELS["vosk-small-en-us"]
    assert known.url.endswith("vosk-model-small-en-us-0.15.zip")
    assert len(known.sha256 or "") == 64
