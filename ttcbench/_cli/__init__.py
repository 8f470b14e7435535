"""The ``ttcbench`` command line.

Commands: ``run``, ``tune``, ``calibrate``, ``report``, ``leaderboard``, ``compare``,
``plugins``, ``synth``, ``bench``, ``data``. Exit status: 0 success, 2 bad input (config,
data, plugin), 130 interrupted; ``compare --fail-on-regression`` exits 1 on a significant
regression. Errors print one line without a traceback unless ``--debug`` is given.
"""

from __future__ import annotations

import argparse
import errno
import sys
import traceback
from collections.abc import Sequence
from pathlib import Path
from typing import Any

__all__ = ["main"]


def _parser() -> argparse.ArgumentParser:
    from ttcbench import __version__
    from ttcbench._cli.run import add_run_parser
    from ttcbench._cli.tune import add_tune_parser
    from ttcbench._cli.watch import add_watch_parser
    from ttcbench._data.cli import add_data_parser

    # accepted before or after the command; SUPPRESS keeps a subcommand from resetting them
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                        help="show tracebacks on errors")
    common.add_argument("--strict-plugins", action="store_true", default=argparse.SUPPRESS,
                        help="fail if any plugin cannot be loaded "
                             "(env: TTCBENCH_STRICT_PLUGINS=1)")
    p = argparse.ArgumentParser(
        prog="ttcbench", parents=[common],
        description="Benchmark time-to-contact estimators for a mobile robot's single camera.")
    p.add_argument("--version", action="version", version=f"ttcbench {__version__}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    parser = sub.add_parser

    def add_parser(name: str, **kw: Any) -> argparse.ArgumentParser:
        return parser(name, parents=[common], **kw)

    sub.add_parser = add_parser  # type: ignore[method-assign]
    add_run_parser(sub, _timeout)
    add_tune_parser(sub)
    add_watch_parser(sub)
    sub.add_parser("suites", help="list the suites shipped with ttcbench (ttcbench run NAME)")
    rep = sub.add_parser("report", help="rebuild leaderboard and plots from predictions.csv")
    rep.add_argument("dir", type=Path, help="a run's output folder")
    rep.add_argument("--plots", choices=("all", "summary", "none"),
                     help="which plots (default: the run's output.plots)")
    board = sub.add_parser("leaderboard", help="merge runs made on the same suite into one board")
    board.add_argument("runs", type=Path, nargs="+", metavar="RUN_DIR", help="run folders")
    board.add_argument("--out", type=Path, required=True, help="folder of the merged board")
    comp = sub.add_parser("compare", help="what improved and regressed from RUN_A to RUN_B")
    comp.add_argument("run_a", type=Path, metavar="RUN_A", help="the reference run folder")
    comp.add_argument("run_b", type=Path, metavar="RUN_B", help="the run compared with it")
    comp.add_argument("--pair", action="append", default=[], metavar="A_LABEL=B_LABEL",
                      help="compare A's pair with a different pair of B ('color/imm=color/"
                      "my-model', or model labels alone: 'imm=my-model'); repeatable")
    comp.add_argument("--fail-on-regression", metavar="METRIC", action="append", default=[],
                      help="exit 1 if METRIC got significantly worse in any cell (repeatable)")
    rec = sub.add_parser("recommend", help="the pair whose rank holds up over several suites")
    rec.add_argument("runs", type=Path, nargs="+", metavar="RUN_DIR", help="finished runs")
    rec.add_argument("--out", type=Path, help="also write this markdown file")
    cal = sub.add_parser("calibrate", help="interval scales from the dev cells of finished runs")
    cal.add_argument("runs", type=Path, nargs="+", metavar="RUN_DIR", help="finished runs")
    cal.add_argument("--out", type=Path, help="also write the pairs' scales here (a --params "
                     "file) and the tables beside it (the same name, .md)")
    plg = sub.add_parser("plugins", help="list installed segmenters, size models, sources, "
                         "policies; with a NAME, that plugin's parameters")
    plg.add_argument("name", nargs="?", help="a plugin's name: its parameters (type, default, "
                     "bounds, description)")
    ben = sub.add_parser("bench", help="measure speed ratios on this machine, write bench.csv")
    ben.add_argument("--out", type=Path, default=Path("."), help="folder for bench.csv")
    ben.add_argument("--config", type=Path, default=Path("configs/paper.yaml"),
                     help="run config whose grid is measured (configs/paper.yaml)")
    ben.add_argument("--frames", type=int, default=210, help="frames per sequence (210)")
    ben.add_argument("--workers", type=int, default=2, help="workers of the pool test (2)")
    ben.add_argument("--pool-config", type=Path, help="also time the pool on this config as "
                     "it is (e.g. configs/hard.yaml; target 1.85x)")
    add_data_parser(sub)
    syn = sub.add_parser("synth", help="write a synthetic sequence as PNG frames + gt.csv, "
                         "or as a video")
    syn.add_argument("scene", type=Path,
                     help="a run config (its synthetic sequences) or a scene YAML")
    where = syn.add_mutually_exclusive_group(required=True)
    where.add_argument("--out", type=Path, help="output folder")
    where.add_argument("--video", type=Path, metavar="OUT.mp4", help="one sequence as an "
                       "mp4v video (for ttcbench watch)")
    syn.add_argument("--sequence", help="only this sequence of a run config")
    return p


def _timeout(text: str) -> float | str:
    from ttcbench._run.schema import MAX_CELL_TIMEOUT_S

    if text in ("auto", "none"):
        return text
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be seconds > 0, 'auto' or 'none' (got {text!r})")
    if value > MAX_CELL_TIMEOUT_S:
        raise argparse.ArgumentTypeError(f"must be at most {MAX_CELL_TIMEOUT_S:g} seconds (a "
                                         f"day), 'auto' or 'none' (got {text!r})")
    return value


def _cmd_plugins(strict: bool, name: str | None = None) -> int:
    from ttcbench._api.host import KINDS, load_plugins

    host = load_plugins(strict=strict or None)
    if name is not None:
        return _plugin_parameters(host, name)
    for kind, base in KINDS.items():
        print(f"{base.kind_title}:")
        infos = [host.plugins[kind][n] for n in host.names(kind)]
        width = max((len(i.name) for i in infos), default=0)
        for i in infos:
            print(f"  {i.name:<{width}}  {i.distribution} {i.version}  {i.description}")
        if not infos:
            print("  (none)")
    if host.failures:
        print("Load failures:")
        for f in host.failures:
            print(f"  {f}")
    return 0


def _plugin_parameters(host: Any, name: str) -> int:
    """One plugin (of every kind that has that name): where it comes from and its parameters."""
    import textwrap

    from rich import box
    from rich.console import Console
    from rich.table import Table

    from ttcbench._api.describe import parameters
    from ttcbench._api.host import KINDS
    from ttcbench._api.suggest import did_you_mean
    from ttcbench.errors import ConfigError

    found = [host.plugins[kind][name] for kind in KINDS if name in host.plugins[kind]]
    if not found:
        every = sorted({n for kind in KINDS for n in host.plugins[kind]})
        raise ConfigError(f"no installed plugin '{name}'{did_you_mean(name, every)} (all: "
                          "ttcbench plugins)")
    console = Console(width=100, highlight=False)
    for info in found:
        print(textwrap.fill(f"{info.name}: a {info.kind} from {info.distribution} "
                            f"{info.version}. {info.description}", 100))
        rows = parameters(info.cls.Params)
        if not rows:
            print("  no parameters\n")
            continue
        table = Table(box=box.SIMPLE_HEAD, pad_edge=False, show_edge=False)
        for col in ("parameter", "type", "default", "bounds", "description"):
            table.add_column(col, overflow="fold")
        for p in rows:
            table.add_row(p.name, p.type, p.default, p.bounds, p.description)
        console.print(table)
    return 0


def _cmd_watch(args: argparse.Namespace) -> int:
    from ttcbench._cli.watch import cmd_watch

    return cmd_watch(args)


def _cmd_suites() -> int:
    import shutil
    import textwrap

    from ttcbench._run.suites import suites

    found = suites()
    width = max((len(n) for n in found), default=0)
    room = max(min(shutil.get_terminal_size((100, 24)).columns, 100) - width - 4, 30)
    for name, (_, text) in found.items():
        # wrapped at word boundaries (it was cut mid-word); no description is said so, never
        # replaced by the file's path on this machine
        lines = textwrap.wrap(text, room) or ["(no description)"]
        print(f"  {name:<{width}}  {lines[0]}")
        for line in lines[1:]:
            print(f"  {'':<{width}}  {line}")
    if not found:
        print("  (none: this installation carries no configs/)")
    return 0


def _cmd_report(args: argparse.Namespace) -> int:
    from ttcbench._cli.run import policies_failed
    from ttcbench._finished.rebuild import rebuild
    from ttcbench._report.terminal import summary_table, terminal_width

    board = rebuild(args.dir, plots=args.plots)
    print(summary_table(board, board.ranked_by, width=terminal_width(), limit=20), end="")
    return 1 if policies_failed(board, args.dir) else 0


def _cmd_leaderboard(args: argparse.Namespace) -> int:
    from ttcbench._finished.merge import merge_runs
    from ttcbench._report.terminal import summary_table, terminal_width

    board = merge_runs(args.runs, args.out)
    print(summary_table(board, board.ranked_by, width=terminal_width(), limit=20), end="")
    print(f"wrote {args.out}/ (leaderboard, per-sequence, warnings, run.json, plots)")
    return 0


def _cmd_compare(args: argparse.Namespace) -> int:
    from ttcbench._api.suggest import did_you_mean
    from ttcbench._finished.compare import compare_runs, format_changes
    from ttcbench._score.metrics import metric_names
    from ttcbench.errors import ConfigError

    for name in args.fail_on_regression:
        if name not in metric_names():
            raise ConfigError(f"--fail-on-regression: unknown metric '{name}'"
                              f"{did_you_mean(name, metric_names())}")
    changes = compare_runs(args.run_a, args.run_b, args.pair)
    compared = list(dict.fromkeys(c.metric for c in changes))
    unchecked = [m for m in args.fail_on_regression if m not in compared]
    if unchecked:  # a gate that checks nothing must not pass
        raise ConfigError(f"--fail-on-regression {', '.join(unchecked)}: not among the "
                          f"compared metrics ({', '.join(compared)})")
    print(format_changes(changes, args.run_a, args.run_b), end="")
    gate = [c for c in changes if c.verdict == "regressed" and c.metric in
            args.fail_on_regression]
    if gate:
        pairs = list(dict.fromkeys(c.label for c in gate))
        print(f"ttcbench: regressed on {', '.join(dict.fromkeys(c.metric for c in gate))}: "
              f"{len(pairs)} pair(s) ({', '.join(pairs[:5])}{', ...' if len(pairs) > 5 else ''})",
              file=sys.stderr)
    return 1 if gate else 0


def _cmd_recommend(args: argparse.Namespace) -> int:
    from ttcbench._files import atomic_write_text
    from ttcbench._finished.recommend import recommend, recommendation_markdown, suite_board

    boards = [suite_board(run) for run in args.runs]
    text = recommendation_markdown(boards, recommend(boards))
    if args.out is not None:
        atomic_write_text(args.out, text)
    print(text, end="")
    return 0


def _cmd_synth(args: argparse.Namespace) -> int:
    from ttcbench._synth import synth, synth_video

    if args.video is not None:
        flags = synth_video(args.scene, args.video, args.sequence)
        print(f"wrote {args.video}; watch it with: ttcbench watch {args.video} {flags} "
              "--pair SEG/MODEL")
        return 0
    for path in synth(args.scene, args.out, args.sequence):
        print(f"wrote {path}")
    return 0


def _cmd_bench(args: argparse.Namespace) -> int:
    from ttcbench._api.host import load_plugins
    from ttcbench._run.executors import default_workers
    from ttcbench._speed import format_row, run_bench
    from ttcbench.errors import ConfigError

    if args.frames < 40 or args.workers < 1:
        raise ConfigError(f"'--frames' must be >= 40 and '--workers' >= 1 "
                          f"(got {args.frames}, {args.workers})")
    print(f"ttcbench bench: {default_workers()} cores, {args.frames} frames of 640x480, "
          f"ratios from one run")
    rows = run_bench(load_plugins(), args.out, config=args.config, frames=args.frames,
                     workers=args.workers, pool_config=args.pool_config,
                     report=lambda r: print(format_row(r), flush=True))
    missed = [r for r in rows if r.ok is False]
    print(f"wrote {args.out / 'bench.csv'}; {len(missed)} of "
          f"{sum(r.ok is not None for r in rows)} targets missed")
    return 0


def _cmd_calibrate(args: argparse.Namespace) -> int:
    import shlex

    from ttcbench._files import atomic_write_text
    from ttcbench._finished.calibrate import calibrate, calibration_markdown, calibration_yaml

    pairs, models = calibrate(args.runs)
    command = shlex.join(["ttcbench", *args.argv])
    text = calibration_markdown(pairs, models)
    print(text, end="")
    if args.out is not None:
        atomic_write_text(args.out, calibration_yaml(pairs, args.runs, command))
        md = args.out.with_suffix(".md")
        atomic_write_text(md, f"Written by `{command}` from the dev cells of "
                          f"{len(args.runs)} run(s).\n\n{text}")
        print(f"wrote {args.out} and {md}")
    return 0


def _cmd_tune(args: argparse.Namespace) -> int:
    from ttcbench._cli.tune import cmd_tune

    return cmd_tune(args)


def _cmd_data(args: argparse.Namespace) -> int:
    from ttcbench._data.cli import cmd_data

    return cmd_data(args)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``ttcbench`` command."""
    from ttcbench._cli.run import cmd_run

    if sys.stdout is None:  # started with its output closed (`ttcbench plugins >&-`)
        import os

        sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - for the life of the process
        print("ttcbench: note: standard output is closed; what it would show is lost (the "
              "files a command writes are not)", file=sys.stderr)
    args = _parser().parse_args(argv)
    args.argv = list(sys.argv[1:] if argv is None else argv)
    # the shared options default to SUPPRESS, so that a subcommand cannot reset them
    args.debug = getattr(args, "debug", False)
    args.strict_plugins = getattr(args, "strict_plugins", False)
    commands = {"plugins": lambda: _cmd_plugins(args.strict_plugins, args.name),
                "run": lambda: cmd_run(args),
                "suites": lambda: _cmd_suites(),
                "report": lambda: _cmd_report(args), "bench": lambda: _cmd_bench(args),
                "synth": lambda: _cmd_synth(args), "data": lambda: _cmd_data(args),
                "leaderboard": lambda: _cmd_leaderboard(args),
                "compare": lambda: _cmd_compare(args),
                "recommend": lambda: _cmd_recommend(args),
                "tune": lambda: _cmd_tune(args),
                "calibrate": lambda: _cmd_calibrate(args),
                "watch": lambda: _cmd_watch(args)}
    try:
        code = commands[args.command]()
        sys.stdout.flush()  # a closed pipe shows here, not at interpreter exit
        return code
    except KeyboardInterrupt:
        print("ttcbench: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # the reader went away (`ttcbench plugins | head -1`): stop quietly, as cat does
        import os

        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except OSError as exc:
        if exc.errno not in (errno.ENOSPC, errno.EDQUOT, errno.EROFS):
            return _internal(args, exc)
        # the disk is full (or read-only): the finished cells are on disk, --resume goes on
        where = f" writing '{exc.filename}'" if exc.filename else ""
        print(f"ttcbench: error: {exc.strerror or exc}{where}; free space and rerun with "
              "--resume to continue from the finished cells", file=sys.stderr)
        return 2
    except Exception as exc:
        return _internal(args, exc)


def _internal(args: argparse.Namespace, exc: BaseException) -> int:
    """A TTCBenchError's one line and exit code; anything else an internal error (exit 1)."""
    from ttcbench.errors import TTCBenchError

    if args.debug:
        traceback.print_exc()
    if isinstance(exc, TTCBenchError):
        print(f"ttcbench: error: {exc}", file=sys.stderr)
        return exc.exit_code
    if not args.debug:
        print(f"ttcbench: internal error: {type(exc).__name__}: {exc} "
              "(rerun with --debug for the traceback)", file=sys.stderr)
    return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
