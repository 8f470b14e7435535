"""Fetching a dataset into the cache with ``pooch``: checksums, unpacking, all or nothing.

Layout of the cache::

    CACHE/NAME/...             the unpacked dataset, complete (it has .ttcbench-fetched)
    CACHE/pins.json            SHA-256 recorded at the first fetch of files without one
    CACHE/downloads/FILE       a file being downloaded; one put there by hand (offline) is
                               used instead of the network, checksummed as a download
    CACHE/.NAME.*.partial/     a fetch in progress (removed when it ends; one that was killed
                               is removed by the next fetch or `data list`: its pid is gone)

A dataset folder is renamed into place only once every file has been downloaded, verified and
unpacked, so a checksum mismatch, a truncated transfer or an interrupt leaves the cache as it
was. A second fetch of a complete dataset touches no network.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import shutil
import sys
import tarfile
import tempfile
import time
import zipfile
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

from ttcbench._data.registry import DataFile, Dataset
from ttcbench._files import atomic_write_text
from ttcbench._yaml import clip
from ttcbench.errors import DataError

__all__ = ["DOWNLOADS", "MARKER", "clean_stale_partials", "disk_bytes", "fetch", "fetched_path"]

MARKER = ".ttcbench-fetched"
#: the cache's folder of downloads (and of files downloaded by hand)
DOWNLOADS = "downloads"
#: bounds of one file: its download, its unpacked size, and that size over the archive's
#: (images and scans compress by a few times at most; a zip bomb by thousands)
MAX_DOWNLOAD_BYTES = 64 << 30
MAX_UNPACK_BYTES = 256 << 30
MAX_UNPACK_RATIO = 100


def fetched_path(ds: Dataset, cache: Path) -> Path | None:
    """The folder a config reads, if the dataset is complete in the cache."""
    root = cache / ds.name
    return (root / ds.path).resolve() if (root / MARKER).is_file() else None


class _TooLargeError(Exception):
    """A download past :data:`MAX_DOWNLOAD_BYTES` (raised from pooch's progress callback)."""


class _Progress:
    """pooch's progress-bar protocol on stderr (a line per 10 %; nothing when not a TTY).

    It also bounds the download: past :data:`MAX_DOWNLOAD_BYTES` it stops the transfer.
    """

    def __init__(self, label: str) -> None:
        self.label, self.total, self.n, self.shown = label, 0, 0, -1
        self.live = sys.stderr.isatty()

    def update(self, k: int) -> None:
        self.n += k
        if max(self.n, self.total or 0) > MAX_DOWNLOAD_BYTES:
            raise _TooLargeError(max(self.n, self.total or 0))
        step = int(10 * self.n / self.total) if self.total else 0
        if self.live and step != self.shown:
            self.shown = step
            print(f"\r  {self.label}: {self.n / 1e6:.1f} of {self.total / 1e6:.1f} MB",
                  end="", file=sys.stderr, flush=True)

    def reset(self) -> None:
        self.n = 0

    def close(self) -> None:
        if self.live:
            print(file=sys.stderr)


def _sha256(path: Path) -> str:
    """The file's SHA-256, read at most :data:`MAX_DOWNLOAD_BYTES` far."""
    h, read = hashlib.sha256(), 0
    with path.open("rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
            read += len(block)
            if read > MAX_DOWNLOAD_BYTES:
                raise DataError(f"'{path}' is larger than {MAX_DOWNLOAD_BYTES >> 30} GiB: no "
                                "dataset file is that large")
    return h.hexdigest()


def _placed_by_hand(here: Path) -> bool:
    """Whether a regular file waits at ``here``; anything else there is refused.

    A folder, a device or a pipe (a link to /dev/zero hashed forever) where the download goes
    is one line naming it.
    """
    if not here.exists() and not here.is_symlink():
        return False
    if not here.is_file():
        raise DataError(f"'{here}' is not a regular file (a folder, a device, a pipe or a "
                        "broken link where the dataset's file goes): remove it and fetch again")
    return True


def _safe_members(names: list[str], dest: Path) -> None:
    root = dest.resolve()
    for name in names:
        target = (dest / name).resolve()
        if target != root and root not in target.parents:
            raise DataError(f"archive member '{name}' would unpack outside the dataset folder")


def _bounded(archive: Path, sizes: list[int]) -> None:
    """Refuse an archive that would unpack past the bounds (a zip bomb, a wrong file)."""
    total, packed = sum(sizes), max(archive.stat().st_size, 1)
    if total > MAX_UNPACK_BYTES or total > MAX_UNPACK_RATIO * packed + (1 << 20):
        raise DataError(f"'{archive.name}' would unpack {packed} bytes to {total}: more than "
                        f"{MAX_UNPACK_RATIO} times its size or {MAX_UNPACK_BYTES >> 30} GiB; "
                        "refusing it (a damaged or hostile archive)")


def _unpack(archive: Path, kind: str, dest: Path) -> None:
    try:
        if kind == "zip":
            with zipfile.ZipFile(archive) as zf:
                _safe_members(zf.namelist(), dest)
                _bounded(archive, [i.file_size for i in zf.infolist()])
                zf.extractall(dest)
        elif kind == "tar":
            with tarfile.open(archive) as tf:
                _safe_members(tf.getnames(), dest)
                _bounded(archive, [m.size for m in tf.getmembers()])
                tf.extractall(dest, filter="data")
        else:
            shutil.move(str(archive), dest / archive.name)
    except (zipfile.BadZipFile, tarfile.TarError, EOFError) as exc:
        raise DataError(f"'{archive.name}' is not a valid {kind} archive: {exc}") from None


def _download(f: DataFile, want: str | None, folder: Path, by_hand: str) -> Path:
    import pooch
    import requests

    pooch.get_logger().setLevel("WARNING")  # ttcbench says what it fetches itself
    bar = _Progress(f.filename)
    try:
        path = pooch.retrieve(f.url, known_hash=f"sha256:{want}" if want else None,
                              fname=f.filename, path=folder, progressbar=bar,
                              downloader=pooch.HTTPDownloader(progressbar=bar, timeout=60))
    except _TooLargeError as exc:
        raise DataError(f"download of {f.url} stopped at {exc.args[0]} bytes: more than "
                        f"{MAX_DOWNLOAD_BYTES >> 30} GiB, no dataset file is that large"
                        ) from None
    except ValueError as exc:  # pooch: the hash does not match
        raise DataError(f"checksum mismatch for {f.url}: {str(exc).splitlines()[0]}") from None
    except (requests.RequestException, OSError) as exc:
        detail = str(exc).splitlines()[0] if str(exc) else "no detail"
        raise DataError(f"download of {f.url} failed ({type(exc).__name__}: {clip(detail, 200)})"
                        f". {by_hand}") from None
    return Path(path)


def _read_pins(cache: Path) -> dict[str, str]:
    """The recorded checksums; a damaged ``pins.json`` is refused, never silently dropped."""
    path = cache / "pins.json"
    if not path.exists():
        return {}
    try:
        pins = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise DataError(f"'{path}' is damaged ({type(exc).__name__}); it holds the checksums "
                        "of earlier fetches: restore it, or delete it to pin anew") from None
    if not isinstance(pins, dict) or not all(isinstance(k, str) and isinstance(v, str)
                                             for k, v in pins.items()):
        raise DataError(f"'{path}' is not a mapping of URLs to SHA-256 checksums; restore it, "
                        "or delete it to pin anew")
    return pins


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process: alive
        return True
    return True


def clean_stale_partials(cache: Path) -> int:
    """Remove the ``.*.partial`` folders of fetches whose process is gone; return the count.

    A fetch ended by SIGKILL (or SIGTERM, whose default handler runs no ``finally``) leaves
    its folder; each holds the pid of its fetch (``pid``), so the next fetch or ``data
    list`` removes it once that process is gone, and never a fetch still running.
    """
    removed = 0
    if not cache.is_dir():
        return 0
    for folder in cache.glob(".*.partial"):
        try:
            pid = int((folder / "pid").read_text().strip())
        except (OSError, ValueError):
            pid = -1  # no pid yet: written right after the folder; older than a minute is dead
            with contextlib.suppress(OSError):
                if time.time() - folder.stat().st_mtime < 60:
                    continue
        if pid > 0 and _alive(pid):
            continue
        with contextlib.suppress(OSError):
            shutil.rmtree(folder)
            removed += 1
    return removed


def _non_commercial(licence: str) -> bool:
    """Whether a licence text forbids commercial use (Creative Commons ``NC`` terms)."""
    text = licence.upper()
    return "-NC" in text or "NON-COMMERCIAL" in text or "NONCOMMERCIAL" in text


def disk_bytes(path: Path) -> int:
    """The bytes of the files under ``path`` (links not followed)."""
    return sum(p.lstat().st_size for p in path.rglob("*") if p.is_file() and not p.is_symlink())


def fetch(ds: Dataset, cache: Path, say: Any = print) -> tuple[Path, bool]:
    """Fetch ``ds`` into ``cache``; return its config folder and whether it was downloaded."""
    done = fetched_path(ds, cache)
    if done is not None:
        return done, False
    try:
        cache.mkdir(parents=True, exist_ok=True)
        clean_stale_partials(cache)
        work = Path(tempfile.mkdtemp(prefix=f".{ds.name}.", suffix=".partial", dir=cache))
    except OSError as exc:  # a file in its place, a read-only folder, a full disk
        raise DataError(f"cannot write the dataset cache '{cache}': {exc.strerror or exc} "
                        "(choose another with --cache-dir or TTCBENCH_DATA_CACHE)") from None
    (work / "pid").write_text(str(os.getpid()))
    downloaded: list[Path] = []
    try:
        pins, record = _read_pins(cache), []
        tree = work / "tree"
        tree.mkdir()
        if _non_commercial(ds.licence):
            say(f"note: {ds.name} is licensed {ds.licence}: non-commercial use only")
        # a file found in DOWNLOADS (put there by hand, offline) is used as it is, checksummed
        drop = cache / DOWNLOADS
        by_hand = (f"Without a network: download {' and '.join(x.url for x in ds.files)} by "
                   f"hand into {drop}/ and rerun 'ttcbench data fetch {ds.name}'")
        for f in ds.files:
            want = f.sha256 or pins.get(f.url)
            here = drop / f.filename
            by_user = _placed_by_hand(here)
            say(f"using {here}" if by_user else f"fetching {f.url}")
            if by_user:  # used as it is: never replaced by a download behind the user's back
                path = here
            else:
                downloaded.append(here)  # removed if the fetch fails: a file put there by hand
                path = _download(f, want, drop, by_hand)
            got = _sha256(path)
            if want and got != want:  # pooch checked a download already: a second defence
                whose = (f"'{here}' (put there by hand)" if by_user else f"the download of "
                         f"{f.url}")
                raise DataError(f"checksum mismatch: {whose} has sha256 {got}, the registry "
                                f"gives {want}" + ("; remove it or download it again"
                                                   if by_user else ""))
            if not want:
                say(f"  recorded sha256 {got} (the registry gives none)")
            _unpack(path, f.unpack, tree)
            path.unlink(missing_ok=True)
            record.append({"url": f.url, "sha256": got})
            pins[f.url] = got
        if not (tree / ds.path).is_dir():
            found = ", ".join(sorted(p.name for p in tree.iterdir())[:10]) or "nothing"
            raise DataError(f"dataset '{ds.name}': its files hold no folder '{ds.path}' (the "
                            f"registry's 'path'; they hold: {found})")
        atomic_write_text(tree / MARKER, json.dumps({
            "name": ds.name, "files": record,
            "fetched": datetime.now(timezone.utc).isoformat(timespec="seconds")}, indent=1))
        root = cache / ds.name
        if root.exists():  # an incomplete folder of an older version: replaced
            shutil.rmtree(root)
        tree.rename(root)
        atomic_write_text(cache / "pins.json", json.dumps(pins, indent=1, sort_keys=True))
    finally:
        with contextlib.suppress(OSError):
            shutil.rmtree(work)
        for path in downloaded:  # after a success they are unpacked and gone already
            path.unlink(missing_ok=True)
        with contextlib.suppress(OSError):
            (cache / DOWNLOADS).rmdir()  # only when empty: a file put there by hand stays
    out = fetched_path(ds, cache)
    assert out is not None
    return out, True
