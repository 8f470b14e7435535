"""``ttcbench bench``: speed ratios measured in one run on this machine.

Absolute times move on shared machines, so every figure is a ratio of two timings taken in the
same run (or a rate next to its target):

1. framework overhead: per-frame cost through the runner's pipeline vs calling the same
   segmenter and model directly on the same decoded frames (target <= 1.15x);
2. frames per second of each segmenter x model on 640x480 frames on one core, with JPEG decode
   (target >= 30) and without (Kalman pairs: target >= 300);
3. segment-once vs segment-per-model time of a grid (every model on one sequence);
4. ARIMA incremental vs refit-every-frame: per-frame cost (target >= 20x) and RTE difference
   (target < 5 % relative);
5. process pool with 2 workers vs 1 (target >= 1.7x on 2 cores), Dask local cluster vs pool;
6. rerun with cached measurements and ``--resume`` vs a cold run (target <= 0.1x).

Items 5 and 6 time whole ``ttcbench run`` processes of the paper grid, as a user starts them.
"""

from __future__ import annotations

import importlib.util
import math
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import yaml
from numpy.typing import NDArray

from ttcbench._api.host import PluginHost
from ttcbench._api.interfaces import Source
from ttcbench._api.values import Camera, Measurement
from ttcbench._files import write_csv
from ttcbench._run.config import parse_config
from ttcbench._run.jobs import jobs_of, run_job
from ttcbench._run.pipeline import run_model, segment_sequence
from ttcbench._score.metrics import cell_frame_errors
from ttcbench._sources import FolderSource, SyntheticSource

__all__ = ["BenchRow", "format_row", "run_bench"]

_SCENE: dict[str, Any] = {
    "frames": 210, "obstacle": {"shape": "cylinder", "color": "red", "radius_m": 0.08,
                                "height_m": 0.30, "distance_m": 2.8},
    "motion": {"speed_mps": 0.35},
    "noise": {"sensor_std": 4.0, "light_flicker": 0.04, "bob_m": 0.004, "pitch_deg": 0.4},
}
_KALMAN = ("scalar-kalman", "cv-kalman", "inverse-kalman")


@dataclass
class BenchRow:
    """One measured figure."""

    item: str
    case: str
    value: float
    unit: str
    target: str = ""
    ok: bool | None = None


class _Frames(Source):
    """Decoded frames held in memory (benchmark only, not registered)."""

    name = "frames"

    def __init__(self, frames: list[NDArray[np.uint8]], camera: Camera) -> None:
        super().__init__()
        self._frames, self._camera = frames, camera

    @property
    def camera(self) -> Camera:
        """The frames' camera."""
        return self._camera

    def __len__(self) -> int:
        return len(self._frames)

    def frames(self) -> Iterator[NDArray[np.uint8] | None]:
        """The frames, in order."""
        yield from self._frames


def _best(fn: Callable[[], Any], repeat: int = 3) -> float:
    """Least wall time of ``repeat`` calls (the least disturbed by other load)."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def _direct(seg_cls: type, model_cls: type, frames: list[NDArray[np.uint8]], target: Any,
            camera: Camera) -> None:
    seg, model = seg_cls(target=target), model_cls(camera)
    for frame in frames:
        det = seg.segment(frame)
        model.update(None if det is None else Measurement(size=det.size,
                                                          touches_border=det.touches_border))


def _pipeline(seg_cls: type, model_cls: type, source: Source, target: Any, camera: Camera,
              horizon: int) -> None:
    series = segment_sequence(source, [seg_cls(target=target)])[0]
    run_model(series, model_cls(camera), horizon)


def _pairs(host: PluginHost) -> list[tuple[str, str]]:
    return [(s, m) for s in host.names("segmenter") for m in host.names("model")]


def _pair_rows(case: str, seg_cls: type, model_cls: type, frames: list[NDArray[np.uint8]],
               mem: Source, folder: Source, src: SyntheticSource, kalman: bool) -> list[BenchRow]:
    camera, target, n = src.camera, src.target, len(frames)
    direct = _best(lambda: _direct(seg_cls, model_cls, frames, target, camera))
    framework = _best(lambda: _pipeline(seg_cls, model_cls, mem, target, camera, 300))
    decode = _best(lambda: _pipeline(seg_cls, model_cls, folder, target, camera, 300), 2)
    fps = n / framework
    return [
        BenchRow("1 framework overhead", case, framework / direct, "x", "<= 1.15",
                 framework / direct <= 1.15),
        BenchRow("2 fps without decode", case, fps, "fps", ">= 300" if kalman else "",
                 (fps >= 300) if kalman else None),
        BenchRow("2 fps with JPEG decode", case, n / decode, "fps", ">= 30", n / decode >= 30),
    ]


def _per_pair(host: PluginHost, frames: list[NDArray[np.uint8]], jpeg_dir: Path,
              src: SyntheticSource) -> list[BenchRow]:
    mem = _Frames(frames, src.camera)
    folder = FolderSource(base_dir=jpeg_dir, path=".", pattern="*.jpg", fps=src.camera.fps,
                          focal_px=src.camera.focal_px)
    rows: list[BenchRow] = []
    for seg_name, model_name in _pairs(host):
        rows += _pair_rows(f"{seg_name} x {model_name}", host.get("segmenter", seg_name).cls,
                           host.get("model", model_name).cls, frames, mem, folder, src,
                           model_name in _KALMAN)
    return rows


def _grid(host: PluginHost, src: SyntheticSource) -> list[BenchRow]:
    config = parse_config({"name": "bench", "sequences": [{"name": "s", "synthetic":
                                                           src.get_params()}],
                           "segmenters": ["color"], "models": host.names("model")}, host)
    job = jobs_of(config)[0]
    once = _best(lambda: run_job(job), 1)
    per_model = 0.0
    for m in job.models:
        single = replace(job, models=(m,))
        per_model += _best(lambda: run_job(single), 1)  # noqa: B023 - called at once
    return [BenchRow("3 segment once vs per model", f"color x {len(job.models)} models",
                     once / per_model, "x", "< 1", once < per_model)]


def _arima(host: PluginHost, src: SyntheticSource) -> list[BenchRow]:
    cls: Any = host.get("model", "arima").cls
    gt = src.ground_truth()
    rng = np.random.default_rng(0)
    sizes = np.round(gt.size_px + rng.normal(0, 1.0, len(gt)))
    out = {}
    for label, params in (("incremental", {}), ("refit", {"refit_every": 1,
                                                          "warm_start": False})):
        model = cls(src.camera, **params)
        ttc, cost = [], []
        for s in sizes:
            t0 = time.perf_counter()
            ttc.append(model.update(Measurement(size=float(s))).ttc_frames)
            cost.append(time.perf_counter() - t0)
        cols = {"ttc_frames_pred": np.array(ttc), "ttc_frames_true": gt.ttc_frames}
        # mean cost per frame: the refits of the incremental model are part of it
        out[label] = (float(np.mean(cost[30:])), float(np.nanmedian(cell_frame_errors(
            cols)[30:])))
    speed = out["refit"][0] / out["incremental"][0]
    diff = abs(out["incremental"][1] - out["refit"][1]) / out["refit"][1]
    return [BenchRow("4 ARIMA refit / incremental cost", "per frame", speed, "x", ">= 20",
                     speed >= 20),
            BenchRow("4 ARIMA incremental cost", "per frame", out["incremental"][0] * 1e3,
                     "ms", "< 10", out["incremental"][0] < 0.010),
            BenchRow("4 ARIMA RTE difference", "incremental vs refit", diff, "relative",
                     "< 0.05", diff < 0.05)]


def _runs(config_path: Path, root: Path, workers: int) -> list[BenchRow]:
    """Whole runs as a user starts them: one fresh ``ttcbench run`` process each."""
    def timed(out: str, *args: str) -> float:
        cmd = [sys.executable, "-m", "ttcbench", "run", str(config_path), "--out",
               str(root / out), "--no-plots", "--quiet", *args]
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True, timeout=3600)
        return time.perf_counter() - t0

    one = timed("w1", "--workers", "1", "--no-cache")
    two = timed("w2", "--workers", str(workers), "--no-cache")
    rows = [BenchRow(f"5 process pool {workers} workers vs 1",
                     f"speed-up ({one:.1f} s / {two:.1f} s)", one / two, "x", ">= 1.7",
                     one / two >= 1.7)]
    cold = timed("cache", "--workers", str(workers))
    cached = timed("cache", "--workers", str(workers))
    resumed = timed("cache", "--workers", str(workers), "--resume")
    rows += [BenchRow("6 cached-measurement rerun vs cold",
                      f"time ({cached:.1f} s / {cold:.1f} s)", cached / cold, "x"),
             BenchRow("6 --resume rerun vs cold", f"time ({resumed:.1f} s / {cold:.1f} s)",
                      resumed / cold, "x", "<= 0.1", resumed / cold <= 0.1)]
    # last: a local Dask cluster keeps the machine busy for a while after it closes
    if importlib.util.find_spec("distributed") is None:  # pragma: no cover - optional extra
        return rows
    on_dask = timed("dask", "--workers", str(workers), "--no-cache", "--executor", "dask")
    rows.insert(1, BenchRow("5 Dask local cluster vs process pool",
                            f"time ({on_dask:.1f} s / {two:.1f} s)", on_dask / two, "x"))
    return rows


def _paper_config(frames: int) -> dict[str, Any]:
    sphere = {**_SCENE, "obstacle": {"shape": "sphere", "color": "green", "radius_m": 0.10,
                                     "distance_m": 2.8}}
    return {
        "name": "bench",
        "sequences": [{"name": "cylinder", "synthetic": {**_SCENE, "frames": frames, "seed": 1}},
                      {"name": "sphere", "synthetic": {**sphere, "frames": frames, "seed": 2}}],
        "segmenters": ["color", "contour"],
        "models": ["scalar-kalman", "cv-kalman", "inverse-kalman", "arima", "sysid"]}


def run_bench(host: PluginHost, out: Path, *, frames: int = 210, workers: int = 2,
              report: Callable[[BenchRow], None] | None = None) -> list[BenchRow]:
    """Measure every figure of the module docstring and write ``out/bench.csv``."""
    cv2.setNumThreads(1)  # one core, as on a robot's budget
    src = SyntheticSource(**{**_SCENE, "frames": frames, "seed": 1})
    decoded = [f for f in src.frames() if f is not None]
    rows: list[BenchRow] = []

    def add(new: Sequence[BenchRow]) -> None:
        rows.extend(new)
        for r in new:
            if report is not None:
                report(r)

    with tempfile.TemporaryDirectory() as tmp:
        jpeg_dir = Path(tmp) / "jpeg"
        jpeg_dir.mkdir()
        for k, frame in enumerate(decoded):
            cv2.imwrite(str(jpeg_dir / f"f{k:04d}.jpg"), frame, [cv2.IMWRITE_JPEG_QUALITY, 90])
        add(_per_pair(host, decoded, jpeg_dir, src))
        add(_grid(host, src))
        if "arima" in host.names("model"):
            add(_arima(host, src))
        config_path = Path(tmp) / "bench.yaml"
        config = _paper_config(frames)
        config["models"] = [m for m in config["models"] if m in host.names("model")]
        config_path.write_text(yaml.safe_dump(config, sort_keys=False))
        add(_runs(config_path, Path(tmp) / "runs", workers))
    write_csv(out / "bench.csv", ("item", "case", "value", "unit", "target", "ok"),
              ([r.item, r.case, r.value, r.unit, r.target,
                "" if r.ok is None else ("yes" if r.ok else "no")] for r in rows))
    return rows


def format_row(row: BenchRow) -> str:
    """One line of the printed table."""
    value = f"{row.value:10.3f}" if math.isfinite(row.value) else f"{'-':>10}"
    verdict = "" if row.ok is None else ("ok" if row.ok else "MISSED")
    return (f"{row.item:<40} {row.case:<34} {value} {row.unit:<8} {row.target:<8} "
            f"{verdict}")
