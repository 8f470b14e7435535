"""``ttcbench run``: its options, the output folder it picks, its summary on the terminal."""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path
from typing import Any

from ttcbench._run.outdir import default_out

__all__ = ["add_run_parser", "cmd_run", "default_out", "patterns"]


def patterns(text: str) -> list[str]:
    """``a,b*`` as a list of shell patterns (an argparse ``type``)."""
    items = [p.strip() for p in text.split(",") if p.strip()]
    if not items:
        raise argparse.ArgumentTypeError("expected one or more comma-separated patterns")
    return items


def add_run_parser(sub: Any, timeout: Any) -> None:
    """The ``run`` subcommand's arguments."""
    run = sub.add_parser("run", help="run a benchmark config (a YAML file or a shipped suite)")
    run.add_argument("config", help="YAML run configuration, or the name of a shipped suite "
                     "(ttcbench suites)")
    run.add_argument("--out", type=Path, help="output folder (default: the config's "
                     "output.dir, else ./runs/<name>-<date>-<time>)")
    sel = run.add_argument_group("choosing what runs (shell patterns, comma-separated or "
                                 "repeated)")
    for flag, what in (("--sequences", "sequence names"),
                       ("--segmenters", "segmenter labels"), ("--models", "model labels")):
        sel.add_argument(flag, type=patterns, action="append", default=[], metavar="PATTERN",
                         help=f"only the {what} that match")
    for kind in ("models", "segmenters"):
        sel.add_argument(f"--add-{kind}", action="append", default=[],
                         metavar="NAME[:KEY=VALUE,...]", dest=f"add_{kind}",
                         help=f"add an installed plugin to the config's {kind} (repeatable), "
                         "e.g. my-model or imm:label=imm-fast,p_switch=0.1")
    sel.add_argument("--set", action="append", default=[], metavar="KEY.PATH=VALUE",
                     dest="overrides", help="override a config value (YAML), e.g. "
                     "metrics.rank_by=rte_median or sequences.red-cylinder.synthetic.frames=60")
    run.add_argument("--params", type=Path, metavar="TUNED_YAML",
                     help="parameters chosen by 'ttcbench tune' (its tuned.yaml), by segmenter "
                     "and by pair")
    run.add_argument("--columns", type=patterns, metavar="METRIC,...",
                     help="metrics of the terminal summary (default: the key ones)")
    run.add_argument("--quiet", action="store_true", help="no progress or leaderboard output")
    run.add_argument("--workers", type=int, default=None,
                     help="worker processes (default: the number of cores); 0 = in this "
                     "process, for a debugger (a plugin stuck in native code can then outlast "
                     "the time limit)")
    run.add_argument("--no-plots", action="store_true", help="do not write plots")
    run.add_argument("--resume", action="store_true",
                     help="reuse the finished cells of an earlier, interrupted run in --out")
    run.add_argument("--cache-dir", type=Path,
                     help="measurement cache shared between runs (default: OUT/cache)")
    run.add_argument("--no-cache", action="store_true", help="segment again, cache nothing")
    run.add_argument("--executor", choices=("process", "dask"), default="process",
                     help="process pool (default) or a Dask cluster")
    run.add_argument("--dask-address", metavar="tcp://HOST:PORT",
                     help="Dask scheduler (default: a local cluster of --workers workers)")
    run.add_argument("--cell-timeout", type=timeout, metavar="SECONDS",
                     help="limit of one plugin's time on one sequence: seconds, 'auto' "
                          "(60 s + 1 s per frame) or 'none' (default: the config's "
                          "run.cell_timeout_s, auto)")


def _flat(lists: list[list[str]]) -> tuple[str, ...]:
    return tuple(p for items in lists for p in items)


def _options(args: argparse.Namespace) -> Any:
    from ttcbench._run.executors import default_workers
    from ttcbench._run.options import ExecOptions
    from ttcbench.errors import ConfigError

    workers = args.workers if args.workers is not None else default_workers()
    if workers < 0:
        raise ConfigError(f"'--workers' must be >= 0 (got {workers})")
    if args.dask_address and args.executor != "dask":
        raise ConfigError("'--dask-address' needs '--executor dask'")
    return ExecOptions(workers=workers, executor=args.executor, dask_address=args.dask_address,
                       plots=not args.no_plots, resume=args.resume,
                       cache_dir=args.cache_dir, use_cache=not args.no_cache)


def cmd_run(args: argparse.Namespace) -> int:
    """Run a config; print its summary; exit 1 if cells failed."""
    from ttcbench._api.host import load_plugins
    from ttcbench._report.terminal import check_columns
    from ttcbench._run.progress import Progress
    from ttcbench._run.resolve import load_config
    from ttcbench._run.runner import run
    from ttcbench._run.select import Selection, parse_addition
    from ttcbench._run.suites import config_path
    from ttcbench.errors import ConfigError

    if args.columns and check_columns(args.columns):
        raise ConfigError(f"--columns: unknown metric(s) {', '.join(check_columns(args.columns))}")
    options = _options(args)
    host = load_plugins(strict=args.strict_plugins or None)
    added = {kind: [parse_addition(text, f"--add-{kind}") for text in getattr(args, f"add_{kind}")]
             for kind in ("models", "segmenters")}
    config = load_config(config_path(args.config), host, overrides=args.overrides,
                         selection=Selection(
                             _flat(args.sequences), _flat(args.segmenters), _flat(args.models),
                             added_segmenters=len(added["segmenters"]),
                             added_models=len(added["models"])),
                         cell_timeout_s=args.cell_timeout, additions=added)
    if args.params is not None:
        from ttcbench._run.tuned import apply_tuned

        config = apply_tuned(config, args.params)
    if args.resume and args.out is None and not config.output.dir:
        raise ConfigError("--resume needs --out: the folder of the run to resume")
    out = args.out or (_config_relative(config.path, config.output.dir)
                       if config.output.dir else default_out(config.name))
    if out.exists() and not out.is_dir():
        raise ConfigError(f"--out '{out}' exists and is not a directory")
    total = len(config.sequences) * len(config.segmenters) * len(config.models)
    bar = Progress(total, frames={s.name: len(s.source) for s in config.sequences}
                   ) if not args.quiet else None
    try:
        result = run(config, out, options, versions=host.versions(),
                     progress=bar.advance if bar else None,
                     on_frames=bar.frames if bar else None,
                     on_step=bar.step if bar else None)
    except KeyboardInterrupt:
        print(f"\nttcbench: interrupted; finished cells are kept in {out / 'cells'}. Resume "
              f"with: {_resume_command(args.argv, out)}", file=sys.stderr)
        return 130
    finally:
        if bar is not None:
            bar.close()
    if not args.quiet:
        _summary(result, out, args)
    for note in result.notes:
        print(f"ttcbench: note: {note}", file=sys.stderr)
    if result.failures:
        names = ", ".join("/".join(f.key) for f in result.failures[:10])
        more = f" and {len(result.failures) - 10} more" if len(result.failures) > 10 else ""
        print(f"ttcbench: {len(result.failures)} cell(s) failed: {names}{more}; "
              f"tracebacks in {out / 'errors.log'}", file=sys.stderr)
    return 1 if policies_failed(result.leaderboard, out) or result.failures else 0


def policies_failed(board: Any, out: Path) -> bool:
    """Say which policies failed (a CI gate must not pass them); whether any did."""
    failed = board.failed_policies
    if failed:
        print(f"ttcbench: {len(failed)} policy(ies) failed: {', '.join(failed)}; the status "
              f"column of {out / 'warnings.csv'} says why", file=sys.stderr)
    return bool(failed)


def _summary(result: Any, out: Path, args: argparse.Namespace) -> None:
    from ttcbench._report.terminal import summary_table, terminal_width

    board = result.leaderboard
    print(summary_table(board, board.ranked_by, columns=args.columns, width=terminal_width(),
                        limit=20, color=sys.stdout.isatty()), end="")
    # short: the folder's files are listed in docs/outputs.md, not on every run (145 chars)
    print(f"wrote {out}/ in {result.timings['total']:.1f} s: open {out / 'report.html'}")


def _config_relative(config: Path | None, path: str) -> Path:
    """``output.dir`` resolves from the config's folder, as every path in a config does."""
    p = Path(path).expanduser()
    return p if p.is_absolute() or config is None else config.parent / p


def _resume_command(argv: list[str], out: Path) -> str:
    """The command line that was run, with ``--out`` made explicit and ``--resume`` added."""
    words = list(argv)
    if "--out" not in words and not any(w.startswith("--out=") for w in words):
        words += ["--out", str(out)]
    if "--resume" not in words:
        words.append("--resume")
    return shlex.join(["ttcbench", *words])
