"""The plugin interfaces: :class:`Segmenter`, :class:`SizeModel`, :class:`Source`, :class:`Policy`.

A plugin class sets ``name`` (short, lower-case, hyphenated), declares its options as a nested
``Params`` class (see :class:`ttcbench.Params`) and implements the abstract methods. Instances are
built from plain keyword parameters, validated on construction, and must pickle (parallel
executors send them to worker processes).
"""

from __future__ import annotations

import abc
import re
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Annotated, Any, ClassVar, Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from ttcbench._api.params import Params, validate_params
from ttcbench._api.values import (
    Camera,
    Detection,
    Estimate,
    GroundTruth,
    Measurement,
    Target,
    usable_size,
)

__all__ = ["NAME_PATTERN", "PLUGIN_KINDS", "Plugin", "Policy", "Segmenter", "SizeModel",
           "SizeModelParams", "Source"]

NAME_PATTERN = re.compile(r"^[a-z][a-z0-9]*(-[a-z0-9]+)*$")


class Plugin:
    """Behaviour shared by every plugin class: name, typed parameters, introspection.

    A plugin kind is a direct subclass that sets ``kind`` (its name in messages and configs)
    and ``kind_title`` (its heading in ``ttcbench plugins``); its hook is named after the title
    (``Size models`` -> ``ttcbench_size_models``), see :func:`hook_name`.
    """

    name: ClassVar[str] = ""
    Params: ClassVar[type[Params]] = Params
    kind: ClassVar[str] = "plugin"
    kind_title: ClassVar[str] = "Plugins"
    #: frames per second this plugin promises on one core (640x480, no decode), or None;
    #: ``ttcbench bench`` checks it for every pair the plugin is part of
    bench_fps_target: ClassVar[float | None] = None

    @classmethod
    def hook_name(cls) -> str:
        """The pluggy hook that registers plugins of this kind."""
        return "ttcbench_" + cls.kind_title.lower().replace(" ", "_")

    def __init__(self, **params: Any) -> None:
        self.params = validate_params(self.Params, params, where=f"{self.kind} '{self.name}'")

    @classmethod
    def description(cls) -> str:
        """Return the first line of the class docstring."""
        doc = (cls.__doc__ or "").strip()
        return doc.splitlines()[0].strip() if doc else ""

    def get_params(self) -> dict[str, Any]:
        """Return the validated parameters as plain values (JSON-friendly)."""
        return self.params.model_dump(mode="json")

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.get_params().items())
        return f"{type(self).__name__}({args})"


class Segmenter(Plugin, abc.ABC):
    """Find the obstacle in one frame and measure its apparent size.

    Built from its parameters and the sequence's :class:`~ttcbench.Target`. It may keep state
    between frames (tracking); :meth:`reset` clears it before a new sequence. Before each
    :meth:`segment` call the runner sets ``frame_index`` to the frame's position in the
    sequence (frames that cannot be read are skipped, so calls may jump); it is -1 outside a
    run.
    """

    frame_index: int = -1

    kind: ClassVar[str] = "segmenter"
    kind_title: ClassVar[str] = "Segmenters"

    def __init__(self, target: Target | None = None, **params: Any) -> None:
        super().__init__(**params)
        self.target = target if target is not None else Target()
        self.reset()

    def reset(self) -> None:
        """Forget any state kept from earlier frames."""

    def extent(self) -> Literal["height", "width"]:
        """The obstacle's extent that ``Detection.size`` measures: ``height`` or ``width``.

        Where the ground truth has the obstacle's box, the runner scores the size against
        the same extent of that box. Default: the ``dimension`` parameter when the segmenter
        has one, else ``height``.
        """
        return "width" if getattr(self.params, "dimension", "height") == "width" else "height"

    @abc.abstractmethod
    def segment(self, frame: NDArray[np.uint8]) -> Detection | None:
        """Return the obstacle's detection in a BGR uint8 frame, or None if not found."""


#: one factor of ``interval_scale_by_ttc``
ScaleFactor = Annotated[float, Field(gt=0, le=1000)]
#: ``interval_scale_by_ttc``: the factors of the forecast-time bins (ttcbench.calibration)
ByTtc = tuple[ScaleFactor, ScaleFactor, ScaleFactor, ScaleFactor]


class SizeModelParams(Params):
    """Options every size model has (a model's own ``Params`` derive from this)."""

    border: Literal["skip", "use"] = Field(
        "skip", description="border-cut detections: skip (predict only) or use")
    interval_level: float = Field(
        0.9, ge=0.5, le=0.999, description="nominal coverage of the predictive intervals")
    interval_scale: float = Field(
        1.0, gt=0, le=1000, description="calibration: factor on the spread of the model's "
        "belief on the expansion rate 1/TTC, which its TTC intervals are read as; chosen on "
        "dev data by split-conformal calibration (ttcbench tune), applied by the runner")
    interval_scale_by_ttc: ByTtc = Field(
        (1.0, 1.0, 1.0, 1.0), description="calibration by forecast time: factors on "
        "interval_scale for frames whose TTC forecast is in [0, 1), [1, 3), [3, 6) s and "
        "beyond (or none); chosen with interval_scale, per bin (ttcbench.calibration)")


class SizeModel(Plugin, abc.ABC):
    """Filter the apparent size over time and forecast the contact.

    Built from its parameters and the :class:`~ttcbench.Camera`. Online: :meth:`update` sees one
    frame at a time, never a future one. Parameters derive from :class:`SizeModelParams`.
    """

    kind: ClassVar[str] = "model"
    kind_title: ClassVar[str] = "Size models"
    Params: ClassVar[type[Params]] = SizeModelParams
    params: SizeModelParams

    def __init__(self, camera: Camera, **params: Any) -> None:
        super().__init__(**params)
        self.camera = camera
        self.reset()

    @abc.abstractmethod
    def reset(self) -> None:
        """Return to the state before the first frame."""

    def usable(self, z: Measurement | None) -> float | None:
        """The measured size S' (px) if this model should use it, else None.

        None for a missing, non-finite or absurd size, and for a border-cut region unless the
        ``border`` option says ``use`` (see :func:`ttcbench.usable_size`).
        """
        use = isinstance(self.params, SizeModelParams) and self.params.border == "use"
        return usable_size(z, skip_border=not use)

    @abc.abstractmethod
    def update(self, z: Measurement | None) -> Estimate:
        """Advance one frame with measurement ``z`` (None = nothing detected: predict only)."""

    @abc.abstractmethod
    def forecast(self, steps: int) -> NDArray[np.float64]:
        """Forecast the apparent size S' (px) for the next ``steps`` frames.

        Contact is where the inverse size 1/S' reaches 0; past it a model may return ``inf`` or
        negative sizes (its 1/S' crossing zero). Before any data the path is all nan.
        """


class Source(Plugin, abc.ABC):
    """A sequence of frames with its camera, target description and optional ground truth.

    Relative paths in the parameters are resolved against ``base_dir`` (the config's folder).
    The constructor checks the input (files exist, counts match) so that errors come before
    any work; frames are streamed by :meth:`frames`, never all held in memory.
    """

    kind: ClassVar[str] = "source"
    kind_title: ClassVar[str] = "Sources"
    #: the parameter holding what the source reads (a folder, a file), which
    #: ``ttcbench data prepare NAME PATH`` fills; None for a source that reads nothing
    path_param: ClassVar[str | None] = None

    def __init__(self, base_dir: Path | str = ".", **params: Any) -> None:
        super().__init__(**params)
        self.base_dir = Path(base_dir)

    def resolve(self, path: str | Path) -> Path:
        """``path`` with ``~`` expanded, relative to ``base_dir`` (the config's folder).

        An absolute path is kept as it is.
        """
        p = Path(path).expanduser()
        return p if p.is_absolute() else self.base_dir / p

    @property
    @abc.abstractmethod
    def camera(self) -> Camera:
        """The sequence's camera (focal length in px, fps, image size)."""

    @property
    def target(self) -> Target:
        """The target the sequence describes (the synthetic scene's colour, for instance)."""
        return Target()

    @abc.abstractmethod
    def __len__(self) -> int:
        """Number of frames."""

    @abc.abstractmethod
    def frames(self) -> Iterator[NDArray[np.uint8] | None]:
        """Yield each frame as a BGR uint8 array, or None for a frame that cannot be read."""

    def ground_truth(self) -> GroundTruth | None:
        """Per-frame ground truth, or None when the sequence has none."""
        return None

    def notes(self) -> list[str]:
        """What a run should tell the user about the data (gaps, dropped images, bad scans).

        Called after :meth:`ground_truth`; each note is one line, without the sequence name.
        """
        return []

    def missing_frames(self) -> int:
        """How many of the frames :meth:`frames` yields as None are gaps the source knows of.

        A recording with no image at a frame of its grid (told in :meth:`notes`); the runner
        reports only the other unreadable frames, so a gap is not counted twice.
        """
        return 0

    def fingerprint(self) -> dict[str, Any]:
        """Describe the sequence's content for cache keys (parameters plus file facts)."""
        return {"source": self.name, "params": self.get_params()}

    @staticmethod
    def file_facts(paths: Iterable[Path]) -> list[tuple[str, int, int]]:
        """(name, size, mtime in ns) of each existing file: what a fingerprint adds for files."""
        out = []
        for path in paths:
            try:
                st = path.stat()
            except OSError:
                continue
            out.append((path.name, st.st_size, st.st_mtime_ns))
        return out


class Policy(Plugin, abc.ABC):
    """Decide, frame by frame, whether the robot warns of a coming collision.

    Built from its parameters and the sequence's frame rate ``fps`` (frames per second; TTCs
    are in frames). :meth:`decide` sees each frame's :class:`~ttcbench.Estimate` in order,
    never a future one, as the size model produced it (with its intervals, ``size_accel``
    and the declared ``extra`` columns; ``contact_in`` is the runner's forecast contact within
    the horizon, inf when none); :meth:`reset` comes before a new sequence. Policies run on
    the stored estimates when the tables are written, so a new policy needs no new model runs.
    """

    kind: ClassVar[str] = "policy"
    kind_title: ClassVar[str] = "Policies"

    def __init__(self, fps: float = 30.0, **params: Any) -> None:
        super().__init__(**params)
        if not (isinstance(fps, (int, float)) and fps > 0):
            raise ValueError(f"'fps' must be > 0 (got {fps!r})")
        self.fps = float(fps)
        self.reset()

    def reset(self) -> None:
        """Forget any state kept from earlier frames."""

    @abc.abstractmethod
    def decide(self, est: Estimate) -> bool:
        """Whether to warn on this frame (an all-nan estimate: the model has none yet)."""


#: every plugin kind, in the order ``ttcbench plugins`` lists them
PLUGIN_KINDS: tuple[type[Plugin], ...] = (Segmenter, SizeModel, Source, Policy)
