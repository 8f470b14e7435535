"""``ttcbench synth``: write synthetic sequences as ``frame_NNN.png`` + ``gt.csv``, or a video.

The output folder also gets ``camera.yaml`` (``fx``, ``fps``, image size, target colour and
ROI, the scene), so a ``folder`` source with ``camera_file: camera.yaml`` and
``ground_truth: gt.csv`` reads the sequence back identically (:mod:`ttcbench._sources.export`).
``--video`` writes one sequence as an MPEG-4 video instead (OpenCV's ``mp4v``: lossy, as a
camera's stream is), for ``ttcbench watch`` and the ``video`` source; a video has no camera
file, so the command prints the flags that give ``watch`` the camera and the target.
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

__all__ = ["synth", "synth_video", "write_sequence", "write_video"]


def write_sequence(source: SyntheticSource, out: Path) -> Path:
    """Write one synthetic source's frames, ground truth and camera file into ``out``."""
    return write_folder(source, out, {"scene": source.get_params()})


def write_video(source: SyntheticSource, path: Path) -> str:
    """Write ``source`` as an ``mp4v`` video at ``path``; the ``watch`` flags it needs.

    Written under a temporary name and renamed: an interrupted write leaves no video.
    """
    import cv2

    cam, target = source.camera, source.target
    size = (int(source.params.width), int(source.params.height))
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.stem}.partial{path.suffix or '.mp4'}")
    out = cv2.VideoWriter(str(tmp), cv2.VideoWriter.fourcc(*"mp4v"), cam.fps, size)
    if not out.isOpened():
        raise ConfigError(f"cannot write the video '{path}' (OpenCV's mp4v writer)")
    try:
        for frame in source.frames():
            if frame is not None:
                out.write(frame)
    finally:
        out.release()
    tmp.replace(path)
    flags = [f"--focal-px {cam.focal_px:g}", f"--fps {cam.fps:g}"]
    if isinstance(target.color, str):
        flags.append(f"--color {target.color}")
    if target.roi is not None:
        flags.append("--roi " + ",".join(str(v) for v in target.roi))
    return " ".join(flags)


def _sequences(path: Path, only: str | None) -> list[tuple[str, SyntheticSource]]:
    data = read_yaml(path)
    if isinstance(data, dict) and "sequences" in data:
        config = load_config(path, load_plugins())
        seqs = [(s.name, s.source) for s in config.sequences
                if isinstance(s.source, SyntheticSource) and (only is None or s.name == only)]
        if not seqs:
            what = f"sequence '{only}'" if only else "synthetic sequences"
            raise ConfigError(f"{path}: no {what} to write")
        return seqs
    scene = validate_params(SceneParams, data, where=str(path))
    return [("scene", SyntheticSource(**scene.model_dump()))]


def synth(path: Path, out: Path, only: str | None = None) -> list[Path]:
    """Write the synthetic sequences of a run config, or the scene of a scene YAML."""
    seqs = _sequences(path, only)
    if len(seqs) == 1:
        return [write_sequence(seqs[0][1], out)]
    return [write_sequence(source, out / name) for name, source in seqs]


def synth_video(path: Path, video: Path, only: str | None = None) -> str:
    """Write one synthetic sequence of ``path`` as a video; the ``watch`` flags it needs."""
    seqs = _sequences(path, only)
    if len(seqs) != 1:
        names = ", ".join(name for name, _ in seqs)
        raise ConfigError(f"{path}: --video writes one sequence; choose it with --sequence "
                          f"({names})")
    return write_video(seqs[0][1], video)
