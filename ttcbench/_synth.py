"""``ttcbench synth``: write synthetic sequences as ``frame_NNN.png`` + ``gt.csv``.

The output folder also gets ``camera.yaml`` (``fx``, ``fps``, image size, target colour and
ROI, the scene), so a ``folder`` source with ``camera_file: camera.yaml`` and
``ground_truth: gt.csv`` reads the sequence back identically (:mod:`ttcbench._sources.export`).
"""

from __future__ import annotations

from pathlib import Path

from ttcbench._api.host import load_plugins
from ttcbench._api.params import validate_params
from ttcbench._run.resolve import load_config, read_yaml
from ttcbench._sources.export import write_folder
from ttcbench._sources.scene import SceneParams
from ttcbench._sources.synthetic import SyntheticSource
from ttcbench.errors import ConfigError

__all__ = ["synth", "write_sequence"]


def write_sequence(source: SyntheticSource, out: Path) -> Path:
    """Write one synthetic source's frames, ground truth and camera file into ``out``."""
    return write_folder(source, out, {"scene": source.get_params()})


def synth(path: Path, out: Path, only: str | None = None) -> list[Path]:
    """Write the synthetic sequences of a run config, or the scene of a scene YAML."""
    data = read_yaml(path)
    if isinstance(data, dict) and "sequences" in data:
        config = load_config(path, load_plugins())
        seqs = [s for s in config.sequences if isinstance(s.source, SyntheticSource)
                and (only is None or s.name == only)]
        if not seqs:
            what = f"sequence '{only}'" if only else "synthetic sequences"
            raise ConfigError(f"{path}: no {what} to write")
        if len(seqs) == 1:
            return [write_sequence(seqs[0].source, out)]  # type: ignore[arg-type]
        return [write_sequence(s.source, out / s.name) for s in seqs]  # type: ignore[arg-type]
    scene = validate_params(SceneParams, data, where=str(path))
    return [write_sequence(SyntheticSource(**scene.model_dump()), out)]
