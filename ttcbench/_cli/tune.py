"""``ttcbench tune CONFIG``: the tuning protocol from the command line."""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path
from typing import Any

__all__ = ["add_tune_parser", "cmd_tune"]


def add_tune_parser(sub: Any) -> None:
    """The ``tune`` subcommand's arguments."""
    from ttcbench._cli.run import patterns

    tun = sub.add_parser("tune", help="tune every pair on the dev split, check it on test")
    tun.add_argument("config", help="YAML run configuration or a shipped suite")
    tun.add_argument("--trials", type=int, default=30,
                     help="trials per segmenter and per pair (30)")
    tun.add_argument("--out", type=Path, help="output folder (default: "
                     "./runs/tune-<name>-<date>-<time>); an interrupted tune resumes there")
    tun.add_argument("--seed", type=int, default=0, help="seed of the samplers (0)")
    tun.add_argument("--workers", type=int, default=None,
                     help="worker processes for a trial's sequences (default: the cores)")
    for flag, what in (("--segmenters", "segmenter labels"), ("--models", "model labels")):
        tun.add_argument(flag, type=patterns, action="append", default=[], metavar="PATTERN",
                         help=f"only the {what} that match")
    tun.add_argument("--set", action="append", default=[], metavar="KEY.PATH=VALUE",
                     dest="overrides", help="override a config value (YAML)")


def cmd_tune(args: argparse.Namespace) -> int:
    """Tune; print the default-vs-tuned table."""
    from ttcbench._api.host import load_plugins
    from ttcbench._cli.run import default_out
    from ttcbench._run.executors import default_workers
    from ttcbench._run.resolve import load_config
    from ttcbench._run.select import Selection
    from ttcbench._run.suites import config_path
    from ttcbench._tune.progress import TrialBar
    from ttcbench._tune.tune import tune
    from ttcbench.errors import ConfigError

    if args.trials < 1:
        raise ConfigError(f"'--trials' must be >= 1 (got {args.trials})")
    workers = args.workers if args.workers is not None else default_workers()
    if workers < 0:
        raise ConfigError(f"'--workers' must be >= 0 (got {workers})")
    host = load_plugins(strict=args.strict_plugins or None)
    flat = [tuple(p for items in lists for p in items)
            for lists in (args.segmenters, args.models)]
    config = load_config(config_path(args.config), host, overrides=args.overrides,
                         selection=Selection((), flat[0], flat[1]))
    out = args.out or default_out(f"tune-{config.name}")
    n = args.trials * (len(config.segmenters) * (1 + len(config.models)))
    command = shlex.join(["ttcbench", *args.argv])
    with TrialBar(n) as bar:
        try:
            result = tune(config, out, trials=args.trials, seed=args.seed, workers=workers,
                          command=command, on_trial=bar.advance)
        except KeyboardInterrupt:
            print(f"\nttcbench: interrupted; the studies are kept in {out / 'study.db'}. "
                  f"Resume with the same command and --out {out}", file=sys.stderr)
            return 130
    print((out / "tune.md").read_text(encoding="utf-8"), end="")
    print(f"wrote {out}/ in {result.seconds:.0f} s (tuned.yaml, tune.md, tune.csv, study.db)")
    return 0
