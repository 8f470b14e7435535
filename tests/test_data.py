"""``ttcbench data``: a registry served by a local HTTP server (no network), and prepare."""

from __future__ import annotations

import hashlib
import http.server
import io
import os
import re
import threading
import zipfile
from pathlib import Path

import pytest
import yaml

from ttcbench._sources import FolderSource, SyntheticSource
from ttcbench._synth import write_sequence

from .conftest import run_cli, short_scene


def _zip() -> bytes:
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as zf:
        zf.writestr("day/drive_sync/a.txt", "alpha")
        zf.writestr("day/calib.txt", "P: 1 2 3")
    return buf.getvalue()


ARCHIVE = _zip()
SHA = hashlib.sha256(ARCHIVE).hexdigest()


def _bomb() -> bytes:
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as zf:
        zf.writestr("zeros.bin", b"\0" * (8 << 20))  # 8 MB that deflate to a few KB
    return buf.getvalue()


BOMB = _bomb()


class _Handler(http.server.BaseHTTPRequestHandler):
    hits: list[str] = []

    def do_GET(self) -> None:
        _Handler.hits.append(self.path)
        if self.path.startswith("/missing"):
            self.send_error(404)
            return
        body = BOMB if self.path.startswith("/bomb") else ARCHIVE
        self.send_response(200)
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        # /truncated: the connection drops after half the promised bytes
        self.wfile.write(body[: len(body) // 2] if self.path.startswith("/truncated") else body)

    def log_message(self, *args: object) -> None:
        pass


@pytest.fixture(scope="module")
def server():
    srv = http.server.ThreadingHTTPServer(("127.0.0.1", 0), _Handler)
    thread = threading.Thread(target=srv.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{srv.server_address[1]}"
    srv.shutdown()


@pytest.fixture
def registry(tmp_path, server, monkeypatch):
    reg = {
        "good": {"description": "a fixture", "path": "day/drive_sync",
                 "files": [{"url": f"{server}/good/data.zip", "sha256": SHA, "unpack": "zip"}]},
        "badsum": {"files": [{"url": f"{server}/badsum/data.zip", "sha256": "0" * 64,
                              "unpack": "zip"}]},
        "cut": {"files": [{"url": f"{server}/truncated/data.zip", "unpack": "zip"}]},
        "gone": {"files": [{"url": f"{server}/missing/data.zip"}]},
        "bomb": {"files": [{"url": f"{server}/bomb/data.zip", "unpack": "zip"}]},
        "nopath": {"path": "not/there", "files": [{"url": f"{server}/nopath/data.zip",
                                                   "unpack": "zip"}]},
        "unpinned": {"path": "day", "files": [{"url": f"{server}/unpinned/data.zip",
                                               "unpack": "zip"}]},
    }
    path = tmp_path / "registry.yaml"
    path.write_text(yaml.safe_dump(reg))
    cache = tmp_path / "cache"
    monkeypatch.setenv("TTCBENCH_REGISTRY", str(path))
    monkeypatch.setenv("TTCBENCH_DATA_CACHE", str(cache))
    return cache


def _leftovers(cache: Path) -> list[str]:
    return sorted(p.name for p in cache.iterdir()) if cache.exists() else []


def test_fetch_unpacks_verifies_and_then_serves_from_the_cache(registry):
    assert re.search(r"^good +- ", run_cli("data", "list").stdout, re.M)
    assert run_cli("data", "path", "good").returncode == 2
    res = run_cli("data", "fetch", "good")
    assert res.returncode == 0, res.stderr
    folder = registry / "good" / "day" / "drive_sync"
    assert (folder / "a.txt").read_text() == "alpha" and str(folder) in res.stdout
    assert not (registry / "good" / "data.zip").exists()  # the archive is not kept
    hits = len(_Handler.hits)
    again = run_cli("data", "fetch", "good")
    assert again.returncode == 0 and "in the cache" in again.stdout
    assert len(_Handler.hits) == hits  # no request: served from the cache
    assert run_cli("data", "path", "good").stdout.strip() == str(folder)
    assert re.search(r"^good +\d+ MB +\? +a fixture", run_cli("data", "list").stdout, re.M)


@pytest.mark.parametrize("name, message", [
    ("badsum", "checksum mismatch for http://127.0.0.1:"),
    ("cut", "download of http://127.0.0.1:.*/truncated/data.zip failed"),
    ("gone", "download of .* failed \\(HTTPError: 404.*Without a network: download "
             "http://127.0.0.1:.*/missing/data.zip by hand into .*/downloads/ and rerun "
             "'ttcbench data fetch gone'"),
    ("nosuch", "unknown dataset 'nosuch'.*ttcbench data list"),
    ("bomb", "'data.zip' would unpack .* to 8388608: more than 100 times its size"),
    ("nopath", "dataset 'nopath': its files hold no folder 'not/there' .*they hold: day")])
def test_a_failed_fetch_is_one_line_exit_2_and_leaves_no_trace(registry, name, message):
    res = run_cli("data", "fetch", name)
    assert res.returncode == 2, res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and re.search(message, lines[0]), res.stderr
    assert [p for p in _leftovers(registry) if p != "pins.json"] == []


def test_offline_a_file_put_in_downloads_by_hand_is_used_and_checked(registry):
    drop = registry / "downloads"
    drop.mkdir(parents=True)
    (drop / "data.zip").write_bytes(ARCHIVE)  # what the hint says to do
    hits = len(_Handler.hits)
    res = run_cli("data", "fetch", "good")
    assert res.returncode == 0, res.stderr
    assert f"using {drop / 'data.zip'}" in res.stdout and len(_Handler.hits) == hits
    assert (registry / "good" / "day" / "drive_sync" / "a.txt").read_text() == "alpha"


def test_a_file_put_by_hand_with_another_checksum_is_named_and_kept(registry):
    """It was silently replaced by a download; offline the error blamed the network."""
    drop = registry / "downloads"
    drop.mkdir(parents=True)
    (drop / "data.zip").write_bytes(ARCHIVE + b"x")
    hits = len(_Handler.hits)
    res = run_cli("data", "fetch", "good")
    assert res.returncode == 2 and len(_Handler.hits) == hits, res.stderr
    assert f"checksum mismatch: '{drop / 'data.zip'}' (put there by hand) has sha256" in \
        res.stderr and "remove it" in res.stderr
    assert (drop / "data.zip").read_bytes() == ARCHIVE + b"x"  # the user's file stays


@pytest.mark.parametrize("kind", ["folder", "device link"])
def test_what_is_not_a_file_where_the_download_goes_is_one_line(registry, kind):
    """A folder there was an internal error; a link to /dev/zero was hashed forever."""
    drop = registry / "downloads"
    drop.mkdir(parents=True)
    if kind == "folder":
        (drop / "data.zip").mkdir()
    else:
        (drop / "data.zip").symlink_to("/dev/zero")
    res = run_cli("data", "fetch", "unpinned")
    assert res.returncode == 2, res.stderr
    assert "is not a regular file" in res.stderr and len(res.stderr.strip().splitlines()) == 1


def test_list_shows_licences_and_a_non_commercial_fetch_says_so(registry, tmp_path,
                                                                  monkeypatch, server):
    reg = yaml.safe_load(Path(os.environ["TTCBENCH_REGISTRY"]).read_text())
    reg["good"]["licence"] = "CC BY-NC-SA 3.0 (KITTI)"
    Path(os.environ["TTCBENCH_REGISTRY"]).write_text(yaml.safe_dump(reg))
    listed = run_cli("data", "list").stdout
    assert re.search(r"^good +- +CC BY-NC-SA 3.0 \(KITTI\) +a fixture", listed, re.M), listed
    res = run_cli("data", "fetch", "good")
    assert res.returncode == 0, res.stderr
    assert "note: good is licensed CC BY-NC-SA 3.0 (KITTI): non-commercial use only" in \
        res.stdout


def test_a_file_without_checksum_is_pinned_at_its_first_fetch(registry):
    res = run_cli("data", "fetch", "unpinned")
    assert res.returncode == 0 and f"recorded sha256 {SHA}" in res.stdout
    pins = yaml.safe_load((registry / "pins.json").read_text())
    assert list(pins.values()) == [SHA]


def test_prepare_writes_a_folder_sequence_that_reads_back(tmp_path):
    src = SyntheticSource(**short_scene(frames=6))
    write_sequence(src, tmp_path / "seq")
    res = run_cli("data", "prepare", "folder", str(tmp_path / "seq"), "--out",
                  str(tmp_path / "out"), "--param", "pattern=frame_*.png",
                  "--param", "camera_file=" + str(tmp_path / "seq" / "camera.yaml"),
                  "--param", "ground_truth=" + str(tmp_path / "seq" / "gt.csv"))
    assert res.returncode == 0, res.stderr
    back = FolderSource(base_dir=tmp_path / "out", path=".", pattern="frame_*.png",
                        camera_file="camera.yaml", ground_truth="gt.csv")
    assert len(back) == 6 and back.camera == src.camera and back.target == src.target
    assert res.stdout.strip().endswith("(6 frames, camera.yaml, gt.csv)")
    bare = run_cli("data", "prepare", "folder", str(tmp_path / "seq"), "--out",
                   str(tmp_path / "bare"), "--param", "pattern=frame_*.png",
                   "--param", "focal_px=500", "--param", "fps=30")
    assert bare.returncode == 0, bare.stderr  # no ground truth: it says only what it wrote
    assert bare.stdout.strip().endswith("(6 frames, camera.yaml)")
    assert not (tmp_path / "bare" / "gt.csv").exists()
    again = run_cli("data", "prepare", "folder", str(tmp_path / "seq"), "--out",
                    str(tmp_path / "out"), "--param", "pattern=frame_*.png",
                    "--param", "focal_px=500", "--param", "fps=30")
    assert again.returncode == 2 and "not an empty folder" in again.stderr


@pytest.mark.parametrize("args, message", [
    (("data", "prepare", "nosuch", "x", "--out", "o"), "unknown source 'nosuch'"),
    (("data", "prepare", "synthetic", "x", "--out", "o"), "reads no path"),
    (("data", "prepare", "folder", ".", "--out", "o", "--param", "oops"), "KEY=VALUE"),
    (("data", "prepare", "folder", ".", "--out", "o", "--param", "fps=-1"),
     "'fps' must be > 0")])
def test_prepare_errors(tmp_path, args, message):
    res = run_cli(*args, cwd=tmp_path)
    assert res.returncode == 2 and message in res.stderr, res.stderr
    assert not (tmp_path / "o").exists()


_BOMB = "a: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{c}: &{c} [*{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}]\n"
    for p, c in zip("abcdef", "bcdefg", strict=True))


@pytest.mark.parametrize("content", [_BOMB.encode(), b"\x00\xff\xfe binary", b"a: [1, 2"])
def test_a_bad_registry_file_is_one_short_line_exit_2(tmp_path, monkeypatch, content):
    path = tmp_path / "registry.yaml"
    path.write_bytes(content)
    monkeypatch.setenv("TTCBENCH_REGISTRY", str(path))
    res = run_cli("data", "list")
    assert res.returncode == 2, res.stderr
    assert res.stderr.count("\n") == 1 and len(res.stderr) < 400
    assert str(path) in res.stderr


def test_a_camera_file_alias_bomb_is_one_short_line(tmp_path):
    from ttcbench.errors import DataError

    (tmp_path / "camera.yaml").write_text(_BOMB)
    write_sequence(SyntheticSource(frames=2, width=32, height=24), tmp_path / "imgs")
    with pytest.raises(DataError, match="expands to more than") as err:
        FolderSource(tmp_path, path="imgs", camera_file="camera.yaml")
    assert len(str(err.value)) < 400


def test_a_killed_fetch_leaves_nothing_the_next_list_does_not_remove(registry, tmp_path):
    import subprocess
    import sys

    registry.mkdir(parents=True, exist_ok=True)
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True).stdout.strip()
    stale = registry / ".good.abc123.partial"
    (stale / "downloads").mkdir(parents=True)
    (stale / "pid").write_text(dead)
    running = registry / ".good.def456.partial"
    running.mkdir()
    (running / "pid").write_text(str(__import__("os").getpid()))  # this process: alive
    assert run_cli("data", "list").returncode == 0
    assert not stale.exists() and running.exists()


def test_a_damaged_pins_file_is_refused_not_dropped(registry):
    registry.mkdir(parents=True, exist_ok=True)
    (registry / "pins.json").write_text("{not json")
    res = run_cli("data", "fetch", "unpinned")
    assert res.returncode == 2 and "pins.json" in res.stderr and "damaged" in res.stderr
    assert res.stderr.count("\n") == 1
    assert not (registry / "unpinned").exists()


@pytest.mark.parametrize(("entry", "says"), [
    ({"kitti-2011_09_26_drive_0001": {"files": [{"url": "https://example.org/a.zip"}]}},
     "'kitti-2011_09_26_drive_0001' is a built-in dataset; give yours another name"),
    ({"downloads": {"files": [{"url": "https://example.org/a.zip"}]}},
     "'downloads' names a folder of the cache itself"),
    ({"up": {"path": "../../elsewhere", "files": [{"url": "https://example.org/a.zip"}]}},
     "dataset 'up': 'path': must be a folder inside the dataset's own"),
    ({"abs": {"path": "/etc", "files": [{"url": "https://example.org/a.zip"}]}},
     "dataset 'abs': 'path': must be a folder inside the dataset's own"),
    ({"dots": {"files": [{"url": "https://example.org/a/.."}]}},
     "must end with a file name (it ends with '..')"),
    ({"mine": {"name": "kitti-2011_09_26_drive_0001",
               "files": [{"url": "https://example.org/a.zip"}]}},
     "dataset 'mine': 'name: kitti-2011_09_26_drive_0001' differs from its key")])
def test_a_registry_entry_cannot_reach_another_datasets_folder(tmp_path, monkeypatch, entry,
                                                                 says):
    path = tmp_path / "reg.yaml"
    path.write_text(yaml.safe_dump(entry))
    monkeypatch.setenv("TTCBENCH_REGISTRY", str(path))
    res = run_cli("data", "list")
    assert res.returncode == 2 and says in res.stderr, res.stderr
    assert len(res.stderr.strip().splitlines()) == 1


def test_a_download_past_the_bound_is_stopped(registry, monkeypatch):
    from ttcbench._data import fetch as fetch_mod
    from ttcbench._data.registry import load_registry
    from ttcbench.errors import DataError

    monkeypatch.setattr(fetch_mod, "MAX_DOWNLOAD_BYTES", 100)
    with pytest.raises(DataError, match=r"download of .*/good/data.zip stopped at \d+ bytes"):
        fetch_mod.fetch(load_registry()["good"], registry, say=lambda _: None)
    assert [p for p in _leftovers(registry) if p != "pins.json"] == []


def test_a_cache_path_that_is_a_file_is_one_line_exit_2(registry, tmp_path, monkeypatch):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    monkeypatch.setenv("TTCBENCH_DATA_CACHE", str(blocker))
    res = run_cli("data", "fetch", "good")
    assert res.returncode == 2, res.stderr
    assert f"cannot write the dataset cache '{blocker}'" in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1
