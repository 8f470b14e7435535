"""``ttcbench data list | fetch | path | prepare``."""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import Any

from ttcbench._yaml import load_yaml
from ttcbench.errors import ConfigError, DataError

__all__ = ["add_data_parser", "cmd_data", "parse_params"]


def add_data_parser(sub: Any) -> None:
    """Add ``data`` and its subcommands to the top-level subparsers ``sub``."""
    data = sub.add_parser("data", help="public datasets: list, fetch, path, prepare")
    dsub = data.add_subparsers(dest="data_command", required=True, metavar="ACTION")
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--cache-dir", type=Path, help="dataset cache (default: "
                        "$TTCBENCH_DATA_CACHE, else ~/.cache/ttcbench/data)")
    common.add_argument("--registry", type=Path, action="append", default=[],
                        help="an extra registry YAML (repeatable; env: TTCBENCH_REGISTRY)")
    dsub.add_parser("list", parents=[common], help="the registered datasets and their status")
    fetch = dsub.add_parser("fetch", parents=[common], help="download and unpack datasets")
    fetch.add_argument("names", nargs="+", metavar="NAME")
    path = dsub.add_parser("path", parents=[common], help="print fetched datasets' folders "
                           "(exit 2 if one is not fetched)")
    path.add_argument("names", nargs="+", metavar="NAME")
    prep = dsub.add_parser("prepare", help="write a source as frame_NNN.png + gt.csv + "
                           "camera.yaml (e.g. prepare kitti DRIVE_DIR --out DIR)")
    prep.add_argument("source", help="source plugin: kitti, rosbag, video, ...")
    prep.add_argument("path", help="what the source reads (a drive folder, a bag, a video)")
    prep.add_argument("--out", type=Path, required=True, help="new output folder")
    prep.add_argument("--param", action="append", default=[], metavar="KEY=VALUE",
                      help="another source parameter (YAML value), e.g. topic=/cam/image_raw")


def _registry(args: argparse.Namespace) -> Any:
    from ttcbench._data.registry import load_registry

    return load_registry(args.registry)


def _dataset(args: argparse.Namespace, name: str) -> Any:
    from ttcbench._api.suggest import did_you_mean

    reg = _registry(args)
    if name not in reg:
        raise DataError(f"unknown dataset '{name}'{did_you_mean(name, reg)}; "
                        "'ttcbench data list' shows the registered ones")
    return reg[name]


def _list(args: argparse.Namespace) -> int:
    from ttcbench._data.fetch import clean_stale_partials, disk_bytes, fetched_path
    from ttcbench._data.registry import cache_dir

    cache, reg = cache_dir(args.cache_dir), _registry(args)
    clean_stale_partials(cache)
    width = max((len(n) for n in reg), default=0)
    print(f"{'dataset':<{width}}  {'on disk':>8}  {'licence':<24}  description")
    for name, ds in reg.items():
        status = f"{disk_bytes(cache / name) / 1e6:.0f} MB" if fetched_path(ds, cache) else "-"
        print(f"{name:<{width}}  {status:>8}  {ds.licence or '?':<24}  {ds.description}")
    print(f"cache: {cache} ('-': not fetched; 'ttcbench data fetch NAME')")
    return 0


def _fetch(args: argparse.Namespace) -> int:
    from ttcbench._data.fetch import fetch
    from ttcbench._data.registry import cache_dir

    cache = cache_dir(args.cache_dir)
    for ds in [_dataset(args, n) for n in args.names]:
        path, downloaded = fetch(ds, cache)
        print(f"{ds.name}: {'fetched into' if downloaded else 'in the cache:'} {path}")
    return 0


def _path(args: argparse.Namespace) -> int:
    from ttcbench._data.fetch import fetched_path
    from ttcbench._data.registry import cache_dir

    for ds in [_dataset(args, n) for n in args.names]:
        path = fetched_path(ds, cache_dir(args.cache_dir))
        if path is None:
            raise DataError(f"dataset '{ds.name}' is not fetched; run: ttcbench data fetch "
                            f"{ds.name}")
        print(path)
    return 0


def parse_params(pairs: list[str]) -> dict[str, Any]:
    """``KEY=VALUE`` pairs (YAML values) as a mapping; one line naming a bad one."""
    out = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep or not key:
            raise ConfigError(f"'--param' must be KEY=VALUE (got {pair!r})")
        out[key] = load_yaml(value, f"--param {key}", ConfigError) if value else None
    return out


def _prepare(args: argparse.Namespace) -> int:
    from ttcbench._api.host import load_plugins
    from ttcbench._run.resolve import plugin_spec
    from ttcbench._sources.export import write_folder
    from ttcbench.errors import PluginError

    host = load_plugins(strict=args.strict_plugins or None)
    try:
        cls = host.get("source", args.source).cls
    except PluginError as exc:
        raise ConfigError(f"ttcbench data prepare: {exc}") from None
    key = getattr(cls, "path_param", None)
    if key is None:
        raise ConfigError(f"source '{args.source}' reads no path; it cannot be prepared")
    params = {key: os.path.abspath(args.path), **parse_params(args.param)}
    source = plugin_spec(host, "source", args.source, params, "data prepare").build()
    shown = {**params, key: Path(args.path).name}  # no machine path in a shareable folder
    out = write_folder(source, args.out, {"prepared_from": {"source": args.source, **shown}})
    for note in source.notes():
        print(f"ttcbench: note: {note}")
    written = ["camera.yaml", *(["gt.csv"] if (out / "gt.csv").is_file() else [])]
    print(f"wrote {out} ({len(source)} frames, {', '.join(written)})")
    return 0


def cmd_data(args: argparse.Namespace) -> int:
    """Run ``ttcbench data ACTION``."""
    actions = {"list": _list, "fetch": _fetch, "path": _path, "prepare": _prepare}
    return actions[args.data_command](args)
