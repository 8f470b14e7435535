"""The dataset registry: the built-in ``registry.yaml`` plus the user's registry files.

Extra registries (same format) come from ``--registry FILE`` and ``$TTCBENCH_REGISTRY`` (paths
separated by ``os.pathsep``); a later entry of the same name replaces an earlier one.
"""

from __future__ import annotations

import os
from importlib import resources
from pathlib import Path, PurePosixPath
from typing import Literal

import pydantic
from pydantic import BaseModel, ConfigDict, Field, field_validator

from ttcbench._api.params import format_validation_error
from ttcbench._paths import cache_dir
from ttcbench._yaml import load_yaml
from ttcbench.errors import ConfigError, DataError
from ttcbench.inputs import read_text

__all__ = ["RESERVED", "DataFile", "Dataset", "cache_dir", "load_registry"]

#: the largest registry file read (a registry lists datasets: a few kilobytes each)
MAX_REGISTRY_BYTES = 4 * 1024 * 1024
#: names of the cache's own entries (downloads, checksum pins, derived speed profiles)
RESERVED = frozenset({"downloads", "pins.json", "profiles"})


class DataFile(BaseModel):
    """One file of a dataset."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    url: str = Field(pattern=r"^https?://\S+$", description="where it is published")
    sha256: str | None = Field(None, pattern=r"^[0-9a-f]{64}$", description="its SHA-256")
    unpack: Literal["zip", "tar", "none"] = "none"

    @property
    def filename(self) -> str:
        """The last part of the URL."""
        return _last_part(self.url)

    @field_validator("url")
    @classmethod
    def _names_a_file(cls, url: str) -> str:
        # the last part names the file in the cache's downloads folder: '..' or '.' there
        # would be the folder itself or its parent
        name = _last_part(url)
        if name in ("", ".", "..") or "\\" in name:
            raise ValueError(f"must end with a file name (it ends with '{name}')")
        return url


def _last_part(url: str) -> str:
    return url.split("?", 1)[0].split("#", 1)[0].rstrip("/").rsplit("/", 1)[-1]


class Dataset(BaseModel):
    """A named dataset: files to fetch, the folder a config reads and its source kind."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,79}$")
    description: str = ""
    licence: str = ""
    source: str | None = None
    path: str = Field(".", min_length=1, description="the folder a config reads, inside the "
                      "dataset's folder (relative, no '..')")
    files: tuple[DataFile, ...] = Field(min_length=1)

    @field_validator("path")
    @classmethod
    def _inside(cls, path: str) -> str:
        parts = PurePosixPath(path).parts
        if path.startswith(("/", "\\")) or ".." in parts or ":" in path:
            raise ValueError("must be a folder inside the dataset's own (relative, no '..')")
        return path


def _read(text: str, where: str) -> dict[str, Dataset]:
    doc = load_yaml(text, where, ConfigError) or {}
    if not isinstance(doc, dict):
        raise ConfigError(f"{where}: a registry is a mapping of dataset names to entries")
    out = {}
    for name, entry in doc.items():
        if not isinstance(entry, dict):
            raise ConfigError(f"{where}: '{name}' must be a mapping with 'files'")
        if "name" in entry and entry["name"] != name:  # the key names the cache's folder
            raise ConfigError(f"{where}: dataset '{name}': 'name: {entry['name']}' differs "
                              "from its key, which is its name; remove 'name'")
        try:
            out[str(name)] = Dataset.model_validate({"name": str(name), **entry})
        except pydantic.ValidationError as exc:
            raise ConfigError(f"{where}: dataset '{name}': "
                              f"{format_validation_error(exc, Dataset)}") from None
    return out


def load_registry(extra: list[Path] | None = None) -> dict[str, Dataset]:
    """Every known dataset by name."""
    text = resources.files("ttcbench._data").joinpath("registry.yaml").read_text()
    out = _read(text, "the built-in registry")
    env = [Path(p) for p in os.environ.get("TTCBENCH_REGISTRY", "").split(os.pathsep) if p]
    builtin = set(out)
    for path in [*env, *(extra or [])]:
        try:  # bounded: a registry that is /dev/zero or a FIFO is one line, not a hang
            text = read_text(path, "registry", max_bytes=MAX_REGISTRY_BYTES)
        except DataError as exc:
            raise ConfigError(str(exc)) from None
        mine = _read(text, str(path))
        taken = sorted(set(mine) & RESERVED)
        if taken:
            raise ConfigError(f"registry '{path}': '{taken[0]}' names a folder of the cache "
                              "itself; give the dataset another name")
        clash = sorted(set(mine) & builtin)
        if clash:  # the same name is the same cache folder: one would overwrite the other
            raise ConfigError(f"registry '{path}': '{clash[0]}' is a built-in dataset; "
                              "give yours another name")
        out.update(mine)
    return out
