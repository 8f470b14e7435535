"""``ttcbench watch SOURCE``: its options, and the command."""

from __future__ import annotations

import argparse
import contextlib
import sys
from pathlib import Path
from typing import Any

__all__ = ["add_watch_parser", "cmd_watch"]


def add_watch_parser(sub: Any) -> None:
    """The ``watch`` subcommand's arguments."""
    w = sub.add_parser("watch", help="run a pair on a camera, a video or a folder of frames; "
                       "one line per warning change")
    w.add_argument("source", help="a camera index (0), a video file, a folder of images, or "
                   "with --source-plugin a source's path (a KITTI drive, a bag)")
    pair = w.add_mutually_exclusive_group(required=True)
    pair.add_argument("--pair", metavar="SEG/MODEL", help="the pair, e.g. color/imm")
    pair.add_argument("--from-run", type=Path, metavar="RUN_DIR",
                      help="the pair ranked --rank on a finished run's board, as it ran")
    w.add_argument("--rank", type=int, default=1, help="with --from-run (default 1)")
    w.add_argument("--focal-px", type=float, help="focal length in pixels (a camera, a "
                   "video without a camera file)")
    w.add_argument("--fps", type=float, help="frame rate (default: the stream's)")
    w.add_argument("--color", help="the obstacle's colour (a preset: red, green, ...)")
    w.add_argument("--roi", help="the obstacle's box in the first frame: x,y,w,h")
    w.add_argument("--source-plugin", metavar="NAME", help="read SOURCE with this source "
                   "plugin (ttcbench plugins lists them)")
    w.add_argument("--param", action="append", default=[], metavar="KEY=VALUE",
                   help="a parameter of the source plugin (YAML value), repeatable")
    w.add_argument("--jsonl", metavar="FILE", help="every frame's forecast as a JSON line "
                   "('-': stdout, instead of the change lines)")
    w.add_argument("--record", type=Path, metavar="OUT.mp4",
                   help="an annotated video: the box, S', the TTC, the warning")
    w.add_argument("--show", action="store_true", help="the annotated frames in a window "
                   "(needs a display and opencv-python; q or Esc ends the watch)")
    pace = w.add_mutually_exclusive_group()
    pace.add_argument("--realtime", action="store_true", help="a recorded stream at its own "
                      "frame rate")
    pace.add_argument("--fast", action="store_true", help="as fast as possible (default)")


def cmd_watch(args: argparse.Namespace) -> int:
    """Watch a stream; exit 0, or 2 on bad input (the stream's own failure is one line)."""
    from ttcbench._api.values import Target
    from ttcbench._data.cli import parse_params
    from ttcbench._use.pipeline import Pipeline
    from ttcbench._use.watch import check_window, open_stream, watch
    from ttcbench.errors import ConfigError

    roi = None
    if args.roi:
        try:
            x, y, wd, ht = (int(v) for v in args.roi.split(","))
        except ValueError:
            raise ConfigError(f"--roi '{args.roi}': expected x,y,w,h in pixels") from None
        roi = (x, y, wd, ht)
    if args.show:
        check_window()
    stream = open_stream(args.source, focal_px=args.focal_px, fps=args.fps,
                         target=Target(color=args.color, roi=roi),
                         plugin=args.source_plugin, params=parse_params(args.param))
    kwargs = {"camera": stream.camera, "target": stream.target}
    pipe = Pipeline.from_run(args.from_run, args.rank, **kwargs) if args.from_run else \
        Pipeline.from_spec(args.pair, **kwargs)
    label = f"{pipe.segmenter.name}/{pipe.model.name}"
    to_stdout = args.jsonl == "-"
    with contextlib.ExitStack() as stack:
        jsonl = sys.stdout if to_stdout else (
            stack.enter_context(open(args.jsonl, "w", encoding="utf-8")) if args.jsonl
            else None)
        say = (lambda line: print(line, file=sys.stderr)) if to_stdout else print
        try:
            summary = watch(stream, pipe, say=say, jsonl=jsonl, record=args.record,
                            realtime=args.realtime, label=label, show=args.show)
        except Exception as exc:  # the stream (or a plugin) failed mid-way: what is written stays
            from ttcbench.errors import TTCBenchError

            if isinstance(exc, TTCBenchError):
                raise
            print(f"ttcbench: watch: {stream.name} stopped: {type(exc).__name__}: "
                  f"{str(exc)[:200]}", file=sys.stderr)
            return 1
    if summary.stopped:
        print(f"ttcbench: watch: {summary.stopped}", file=sys.stderr)
    print(f"ttcbench: watch: {label} on {stream.name}: {summary.line(stream.camera.fps)}",
          file=sys.stderr)
    return 1 if summary.stopped else 0
