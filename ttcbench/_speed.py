"""``ttcbench bench``: speed ratios measured in one run on this machine.

Absolute times move on shared machines, so every figure is a ratio of two timings taken in the
same run (or a rate next to its target). The grid (sequences, segmenters, models and their
parameters) is read from a run config, by default ``configs/paper.yaml``; its first synthetic
sequence, rendered to ``--frames`` frames, is the sequence of items 1-3:

1. framework overhead: per-frame cost through the runner's pipeline vs calling the same
   segmenter and model directly on the same decoded frames (target <= 1.15x);
2. frames per second of each segmenter x model on one core, with JPEG decode (target >= 30)
   and without (target: the plugins' ``bench_fps_target``, where they promise one);
3. segment-once vs segment-per-model time of the first segmenter with every model;
4. the items the plugin distributions contribute (hook ``ttcbench_bench_items``, see
   :mod:`ttcbench.bench`);
5. process pool with 2 workers vs 1, plots included (target >= 1.6x on 2 cores; with
   ``--pool-config``, also on a bigger grid such as ``configs/hard.yaml``: >= 1.85x), the
   plots' wall time after the cells (target <= 2 s), Dask local cluster vs pool;
6. rerun with cached measurements and ``--resume`` vs a cold run, plots included (target
   <= 0.1x);
7. processes left behind by all those runs, alive 5 s after their run ended (target 0);
8. live latency: each segmenter x model of the grid through :class:`ttcbench.Pipeline` (what
   ``ttcbench watch`` and a robot run), frame by frame on one core, at 640x480 and 1242x375
   (the KITTI frame): p50 and p99 ms a frame, and the real-time factor at 30 fps (frames
   processed per second / 30; target p99 <= 66.7 ms, 15 fps, for every pair).

Items 5-7 time whole ``ttcbench run`` processes of the config, as a user starts them.
"""

from __future__ import annotations

import contextlib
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
from ttcbench._api.interfaces import Segmenter, SizeModel, Source
from ttcbench._api.values import Camera, Measurement, Target
from ttcbench._files import write_csv
from ttcbench._record import read_record
from ttcbench._run.jobs import jobs_of, run_job
from ttcbench._run.pipeline import run_model, segment_sequence
from ttcbench._run.resolve import PluginSpec, RunConfig, load_config, read_yaml
from ttcbench._sources import FolderSource, SyntheticSource
from ttcbench.bench import BenchContext, BenchRow
from ttcbench.errors import ConfigError

__all__ = ["format_row", "latency_markdown", "run_bench"]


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


def _direct(seg_spec: PluginSpec[Segmenter], model_spec: PluginSpec[SizeModel],
            frames: list[NDArray[np.uint8]], target: Target, camera: Camera) -> None:
    seg, model = seg_spec.build(target=target), model_spec.build(camera)
    for frame in frames:
        det = seg.segment(frame)
        model.update(None if det is None else Measurement(size=det.size,
                                                          touches_border=det.touches_border))


def _pipeline(seg_spec: PluginSpec[Segmenter], model_spec: PluginSpec[SizeModel],
              source: Source, target: Target, camera: Camera, horizon: int) -> None:
    series = segment_sequence(source, [seg_spec.build(target=target)])[0]
    run_model(series, model_spec.build(camera), horizon)


def _fps_target(seg: PluginSpec[Segmenter], model: PluginSpec[SizeModel]) -> float | None:
    promised = [t for t in (seg.cls.bench_fps_target, model.cls.bench_fps_target)
                if t is not None]
    return min(promised) if promised else None


def _pair_rows(seg: PluginSpec[Segmenter], model: PluginSpec[SizeModel], ctx: BenchContext,
               folder: Source) -> list[BenchRow]:
    camera, target, n = ctx.camera, ctx.target, len(ctx.frames)
    mem = _Frames(ctx.frames, camera)
    case = f"{seg.label} x {model.label}"
    direct = _best(lambda: _direct(seg, model, ctx.frames, target, camera))
    framework = _best(lambda: _pipeline(seg, model, mem, target, camera, 300))
    decode = _best(lambda: _pipeline(seg, model, folder, target, camera, 300), 2)
    fps, goal = n / framework, _fps_target(seg, model)
    return [
        BenchRow("1 framework overhead", case, framework / direct, "x", "<= 1.15",
                 framework / direct <= 1.15),
        BenchRow("2 fps without decode", case, fps, "fps", f">= {goal:g}" if goal else "",
                 (fps >= goal) if goal else None),
        BenchRow("2 fps with JPEG decode", case, n / decode, "fps", ">= 30", n / decode >= 30),
    ]


def _grid(config: RunConfig) -> list[BenchRow]:
    job = replace(jobs_of(config)[0], segmenters=tuple(config.segmenters[:1]))
    once = _best(lambda: run_job(job), 1)
    per_model = 0.0
    for m in job.models:
        single = replace(job, models=(m,))
        per_model += _best(lambda: run_job(single), 1)  # noqa: B023 - called at once
    return [BenchRow("3 segment once vs per model",
                     f"{job.segmenters[0].label} x {len(job.models)} models",
                     once / per_model, "x", "< 1", once < per_model)]


def _plugin_items(host: PluginHost, ctx: BenchContext) -> list[BenchRow]:
    rows: list[BenchRow] = []
    for dist, item in host.bench_items:
        try:
            rows += [r for r in item(ctx) if isinstance(r, BenchRow)]
        except BaseException as exc:  # a third-party item may raise anything
            if isinstance(exc, KeyboardInterrupt):  # the user's, not the plugin's
                raise
            name = getattr(item, "__name__", "item")
            rows.append(BenchRow(f"4 {dist}: {name}", f"failed: {type(exc).__name__}: {exc}",
                                 math.nan, "", "runs", False))
    return rows


@dataclass
class _Runner:
    """Fresh ``ttcbench run`` processes, each in a session of its own.

    Counts the processes each leaves behind.
    """

    config: Path
    left_behind: int = 0

    def __call__(self, out: Path, *args: str) -> tuple[float, dict[str, float]]:
        """Wall time of one run and the timings of its ``run.json``."""
        cmd = [sys.executable, "-m", "ttcbench", "run", str(self.config), "--out", str(out),
               "--quiet", *args]
        t0 = time.perf_counter()
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                start_new_session=True)
        _, err = proc.communicate(timeout=7200)
        wall = time.perf_counter() - t0
        if proc.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} failed: {err.decode()[-500:]}")
        self.left_behind += left_behind(proc.pid)
        return wall, read_record(out / "run.json").timings_s


def _alive_in_session(session: int) -> int:
    """Live processes of session ``session`` (Linux's /proc; 0 elsewhere)."""
    n = 0
    for stat in Path("/proc").glob("[0-9]*/stat"):
        with contextlib.suppress(OSError, IndexError, ValueError):
            fields = stat.read_text().rsplit(")", 1)[1].split()
            n += int(fields[3]) == session and fields[0] != "Z"
    return n


#: how long a run's helpers may take to exit after it (multiprocessing's resource tracker of a
#: Dask run goes within 2 s of its parent): alive after this, a process is left behind
EXIT_GRACE_S = 5.0


def left_behind(session: int, grace_s: float = EXIT_GRACE_S) -> int:
    """The processes of ``session`` still alive ``grace_s`` after its leader ended."""
    deadline = time.monotonic() + grace_s
    while (alive := _alive_in_session(session)) and time.monotonic() < deadline:
        time.sleep(0.1)
    return alive


def _pool(run: _Runner, root: Path, workers: int, goal: float,
          plots_goal: float | None = 2.0) -> tuple[list[BenchRow], float]:
    """The pool against one worker, plots included, as a user runs the config."""
    one, _ = run(root / "w1", "--workers", "1", "--no-cache")
    two, timings = run(root / "w2", "--workers", str(workers), "--no-cache")
    plots_s = timings.get("total", math.nan) - timings.get("cells_wall", math.nan)
    name = run.config.stem
    return [BenchRow(f"5 process pool {workers} workers vs 1", f"{name}, with plots "
                     f"({one:.1f} s / {two:.1f} s)", one / two, "x", f">= {goal:g}",
                     one / two >= goal),
            BenchRow("5 plots after the cells", f"{name}, {workers} workers", plots_s, "s",
                     f"<= {plots_goal:g}" if plots_goal else "",
                     plots_s <= plots_goal if plots_goal else None)], two


def _runs(config_path: Path, root: Path, workers: int,
          pool_config: Path | None = None) -> list[BenchRow]:
    """Whole runs as a user starts them: one fresh ``ttcbench run`` process each."""
    run = _Runner(config_path)
    rows, two = _pool(run, root / "pool", workers, 1.6)
    if pool_config is not None:  # a bigger grid: the pool should come close to N x
        big = _Runner(pool_config)
        rows += _pool(big, root / "big", workers, 1.85, plots_goal=None)[0]
        run.left_behind += big.left_behind
    cold, _ = run(root / "cache", "--workers", str(workers))
    cached, _ = run(root / "cache", "--workers", str(workers))
    resumed, _ = run(root / "cache", "--workers", str(workers), "--resume")
    rows += [BenchRow("6 cached-measurement rerun vs cold",
                      f"time ({cached:.1f} s / {cold:.1f} s)", cached / cold, "x"),
             BenchRow("6 --resume rerun vs cold", f"with plots ({resumed:.1f} s / "
                      f"{cold:.1f} s)", resumed / cold, "x", "<= 0.1", resumed / cold <= 0.1)]
    # last: a local Dask cluster keeps the machine busy for a while after it closes
    if importlib.util.find_spec("distributed") is not None:
        on_dask, _ = run(root / "dask", "--workers", str(workers), "--no-cache",
                         "--executor", "dask")
        rows.insert(2, BenchRow("5 Dask local cluster vs process pool",
                                f"time ({on_dask:.1f} s / {two:.1f} s)", on_dask / two, "x"))
    rows.append(BenchRow("7 processes left behind", "after every run above", run.left_behind,
                         "", "0", run.left_behind == 0))
    return rows


def _bench_config(path: Path, frames: int, host: PluginHost) -> tuple[RunConfig, Path]:
    """The config with every sequence cut to ``frames``, and its first synthetic sequence."""
    config = load_config(path, host)
    synthetic = [s for s in config.sequences if isinstance(s.source, SyntheticSource)]
    if not synthetic:
        raise ConfigError(f"{path}: ttcbench bench needs a synthetic sequence in the config")
    data = read_yaml(path)
    for seq in data["sequences"]:
        if isinstance(seq, dict) and isinstance(seq.get("synthetic"), dict):
            seq["synthetic"]["frames"] = frames
    data.pop("output", None)
    out = Path(tempfile.mkdtemp(prefix="ttcbench-bench-")) / path.name
    out.write_text(yaml.safe_dump(data, sort_keys=False))
    return load_config(out, host), out


def run_bench(host: PluginHost, out: Path, *, config: Path, frames: int = 210,
              workers: int = 2, report: Callable[[BenchRow], None] | None = None,
              pool_config: Path | None = None) -> list[BenchRow]:
    """Measure every figure of the module docstring and write ``out/bench.csv``."""
    cv2.setNumThreads(1)  # one core, as on a robot's budget
    grid, grid_path = _bench_config(config, frames, host)
    seq = next(s for s in grid.sequences if isinstance(s.source, SyntheticSource))
    truth = seq.source.ground_truth()
    assert truth is not None  # synthetic sequences always have ground truth
    ctx = BenchContext([f for f in seq.source.frames() if f is not None], seq.source.camera,
                       seq.target, truth)
    rows: list[BenchRow] = []

    def add(new: Sequence[BenchRow]) -> None:
        rows.extend(new)
        for r in new:
            if report is not None:
                report(r)

    with tempfile.TemporaryDirectory() as tmp:
        jpeg_dir = Path(tmp) / "jpeg"
        jpeg_dir.mkdir()
        for k, frame in enumerate(ctx.frames):
            cv2.imwrite(str(jpeg_dir / f"f{k:04d}.jpg"), frame, [cv2.IMWRITE_JPEG_QUALITY, 90])
        folder = FolderSource(base_dir=jpeg_dir, path=".", pattern="*.jpg", fps=ctx.camera.fps,
                              focal_px=ctx.camera.focal_px)
        for s in grid.segmenters:
            for m in grid.models:
                add(_pair_rows(s, m, ctx, folder))
        add(_grid(replace(grid, sequences=[seq])))
        add(_plugin_items(host, ctx))
        add(_runs(grid_path, Path(tmp) / "runs", workers, pool_config))
        assert isinstance(seq.source, SyntheticSource)
        add(_latency(grid, seq.source))
    write_csv(out / "bench.csv", ("item", "case", "value", "unit", "target", "ok"),
              ([r.item, r.case, r.value, r.unit, r.target,
                "" if r.ok is None else ("yes" if r.ok else "no")] for r in rows))
    from ttcbench._files import atomic_write_text

    atomic_write_text(out / "latency.md", latency_markdown(rows))
    return rows


def latency_markdown(rows: Sequence[BenchRow]) -> str:
    """Item 8 as a table: one row per pair and frame size (``latency.md`` beside bench.csv)."""
    cases: dict[str, dict[str, float]] = {}
    for r in rows:
        if r.item.startswith("8 live "):
            cases.setdefault(r.case, {})[r.item.removeprefix("8 live ")] = r.value
    lines = ["| pair | frame | detected | p50 (ms) | p99 (ms) | segmenter p50 (ms) | "
             "model p50 (ms) | real-time factor at 30 fps |",
             "|---|---|---|---|---|---|---|---|"]
    for case, v in cases.items():
        pair, _, size = case.partition(" @ ")
        stages = " | ".join(f"{v[k]:.2f}" if k in v else "-"
                            for k in ("segmenter p50", "model p50"))
        lines.append(f"| {pair.replace(' x ', ' / ')} | {size} | {v['detected']:.0%} | "
                     f"{v['latency p50']:.2f} | {v['latency p99']:.2f} | {stages} | "
                     f"{v['real-time factor']:.1f} |")
    return ("One core, frame by frame through `ttcbench.Pipeline` (the path of `ttcbench "
            "watch`), " f"{LATENCY_FRAMES} frames of the bench's scene rendered at each size "
            "(`ttcbench bench`, item 8); the frames are decoded before the clock starts, the "
            "warning rule (no policy) costs microseconds.\n\n" + "\n".join(lines) + "\n")


#: the frame sizes of item 8: a VGA camera and the KITTI frame
LATENCY_SIZES = ((640, 480), (1242, 375))
#: frames stepped per pair and size in item 8
LATENCY_FRAMES = 60


def _latency(grid: RunConfig, source: SyntheticSource) -> list[BenchRow]:
    """Item 8: the live path's per-frame latency, per pair, at each of :data:`LATENCY_SIZES`."""
    from ttcbench._use.pipeline import Pipeline

    rows: list[BenchRow] = []
    for width, height in LATENCY_SIZES:
        # the same scene at this size, the focal length scaled with the width
        scene = source.get_params()
        sized = SyntheticSource(**{**scene, "width": width, "height": height,
                                   "focal_px": scene["focal_px"] * width / scene["width"],
                                   "frames": LATENCY_FRAMES})
        frames = [f for f in sized.frames() if f is not None]
        for seg in grid.segmenters:
            for model in grid.models:
                pipe = Pipeline(seg.build(target=sized.target), model.build(sized.camera),
                                camera=sized.camera)
                steps = [pipe.step(f) for f in frames]
                ms = [f.latency_s * 1e3 for f in steps]
                p50, p99 = np.percentile(ms, [50, 99])
                by_stage = {stage: float(np.median([f.stages_s[stage] * 1e3 for f in steps]))
                            for stage in ("segmenter", "model")}
                case = f"{seg.label} x {model.label} @ {width}x{height}"
                # a pair that finds nothing is fast for nothing: its detections are beside it
                found = sum(f.detected for f in steps) / len(steps)
                rows += [BenchRow("8 live detected", case, found, "ratio", "", None),
                         BenchRow("8 live latency p50", case, float(p50), "ms", "", None),
                         *(BenchRow(f"8 live {stage} p50", case, value, "ms", "", None)
                           for stage, value in by_stage.items()),
                         BenchRow("8 live latency p99", case, float(p99), "ms", "<= 66.7",
                                  bool(p99 <= 66.7)),
                         BenchRow("8 live real-time factor", case,
                                  1e3 / float(np.mean(ms)) / 30.0, "x", "", None)]
    return rows


def format_row(row: BenchRow) -> str:
    """One line of the printed table."""
    value = f"{row.value:10.3f}" if math.isfinite(row.value) else f"{'-':>10}"
    verdict = "" if row.ok is None else ("ok" if row.ok else "MISSED")
    return (f"{row.item:<40} {row.case:<34} {value} {row.unit:<8} {row.target:<8} "
            f"{verdict}")
